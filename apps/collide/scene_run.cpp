#include "scene_run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <unistd.h>

#include "abcd/context.hpp"
#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"
#include "cli.hpp"
#include "report.hpp"

namespace collide {

namespace {
volatile std::sig_atomic_t interrupted = 0;
}

// Timed as the paper's Table 1: GPU (surface buffering and PCS reduction)
// and CPU (broad and narrow phase).
int run_scene(const std::string& path, int frames, const abcd::Options& options, bool json,
              const std::string& picture_dir, const View& view)
{
    using Clock = std::chrono::steady_clock;
    std::optional<abcd::Scene> scene;
    try {
        scene = abcd::Scene::load(path);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }
    try {
        if (!picture_dir.empty()) make_picture_dir(picture_dir);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }
    const int count = frames > 0 ? frames : scene->frames();
    std::optional<abcd::Context> context;
    std::optional<abcd::World> world;
    try {
        context = abcd::Context::create();
        world.emplace(*context);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kCannotRun;
    }
    const std::string renderer = context->renderer();
    std::vector<std::string> names;
    std::size_t triangles = 0;
    for (const auto& object : scene->frame(0)) {
        names.push_back(object.name);
        triangles += object.mesh.triangles.size();
    }
    // What produced the rows, in every JSON line so that each stands alone.
    nlohmann::json run = provenance_json(*context);
    run["mode"] = mode_name(options.mode);
    run["options"] = options_json(options);
    run["scene"] = {{"path", path}, {"name", scene->name()}, {"objects", scene->size()},
                    {"triangles_at_frame_0", triangles}, {"frames", count}};
    if (!json) {
        std::printf("scene %s (%s): %zu objects, %zu triangles at frame 0, %d frames of %.2f ms\n",
                    scene->name().c_str(), path.c_str(), scene->size(), triangles, count, scene->dt() * 1000.0);
        if (!scene->description().empty()) std::printf("%s\n", scene->description().c_str());
        std::printf("renderer: %s (%s)\n", renderer.c_str(), context->platform().c_str());
        std::printf("options: %s\n\n", describe(options).c_str());
        std::printf("| frame |   PCSs | collisions |  GPU ms | CPU ms | total ms | box pairs | colliding objects |\n");
        std::printf("|------:|-------:|-----------:|--------:|-------:|---------:|----------:|------------------:|\n");
    }
    struct Range {
        double lo = INFINITY, hi = -INFINITY, sum = 0.0;
        void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v), sum += v; }
    } total, pcs, collisions;
    int measured = 0, incomplete = 0, first_gpu = -1;
    // Ctrl-C ends the run after the frame in progress, with the summary of
    // the frames done; a terminal sees which frame it is at.
    std::signal(SIGINT, [](int) { interrupted = 1; });
    const bool progress = isatty(STDERR_FILENO) != 0;
    int done = 0;
    for (int f = 0; f < count && !interrupted; ++f, ++done) {
        if (progress) std::fprintf(stderr, "\rframe %d of %d ", f + 1, count);
        abcd::Frame frame;
        double scene_ms = 0.0;
        try {
            const auto start = Clock::now();
            scene->apply(f, *world);
            scene_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        } catch (const abcd::Error& e) {
            std::fprintf(stderr, "collide: scene '%s', frame %d: %s\n", path.c_str(), f, e.what());
            return kUsage;
        }
        try {
            frame = world->collide(options);
            if (!picture_dir.empty()) write_frame_picture(picture_dir, f, view, scene->frame(f), frame);
        } catch (const abcd::Error& e) {
            std::fprintf(stderr, "collide: scene '%s', frame %d: %s\n", path.c_str(), f, e.what());
            return error_status(e);
        }
        const abcd::Stats& s = frame.stats;
        const double gpu = s.gpu_surface_ms + s.gpu_pcs_ms, cpu = s.broadphase_ms + s.narrowphase_ms;
        if (!s.complete()) ++incomplete;
        // The first frame with GPU work also pays for the driver compiling
        // its shaders (llvmpipe does so at the first draw): the summary's
        // times leave it out.
        const bool compiles = first_gpu < 0 && s.views > 0;
        if (compiles) first_gpu = f;
        if (!compiles || count == 1) {
            ++measured;
            total.add(s.total_ms);
        }
        pcs.add(static_cast<double>(s.pcs));
        collisions.add(static_cast<double>(s.collisions));
        if (json) {
            nlohmann::json out;
            out["frame"] = f;
            out["time"] = f * scene->dt();
            out["box_pairs"] = frame.box_pairs;
            out["pcs"] = s.pcs;
            out["collisions"] = s.collisions;
            out["object_pairs"] = nlohmann::json::array();
            for (const auto& c : frame.collisions)
                out["object_pairs"].push_back({{"a", c.a}, {"b", c.b}, {"names", {names[c.a], names[c.b]}},
                                               {"collisions", c.result.pairs.size()}});
            out["gpu_ms"] = gpu;
            out["cpu_ms"] = cpu;
            out["total_ms"] = s.total_ms;
            out["scene_ms"] = scene_ms;
            out["stats"] = stats_json(s, options);
            out["stats"]["renderer"] = renderer;
            out["stats"]["platform"] = context->platform();
            out["run"] = run;
            std::cout << out.dump() << std::endl;
        } else {
            std::printf("| %5d | %6llu | %10llu | %7.2f | %6.2f | %8.2f | %9zu | %17zu |\n", f,
                        static_cast<unsigned long long>(s.pcs), static_cast<unsigned long long>(s.collisions), gpu,
                        cpu, s.total_ms, frame.box_pairs, frame.collisions.size());
            std::fflush(stdout);  // a row a frame, also through a pipe
        }
    }
    std::signal(SIGINT, SIG_DFL);
    if (progress) std::fprintf(stderr, "\r\033[K");
    if (interrupted) std::fprintf(stderr, "collide: interrupted after %d of %d frames\n", done, count);
    if (done == 0) return kInterrupted;
    if (!json) {
        const std::string left_out =
            first_gpu < 0 || done == 1 ? std::string()
                                        : " over all frames but " + std::to_string(first_gpu) + ", the first to use the GPU (it compiles shaders)";
        std::printf("\n%d frame%s: %.0f to %.0f PCSs, %.0f to %.0f colliding triangle pairs; total %.2f to %.2f ms "
                    "(mean %.2f)%s\n",
                    done, done == 1 ? "" : "s", pcs.lo, pcs.hi, collisions.lo, collisions.hi, total.lo, total.hi, total.sum / measured,
                    left_out.c_str());
        if (incomplete > 0)
            std::printf("%d frames reached a bound (passes, memory or queries; --json says which): pairs may be "
                        "missed there\n",
                        incomplete);
    }
    return interrupted ? kInterrupted : 0;
}

} // namespace collide
