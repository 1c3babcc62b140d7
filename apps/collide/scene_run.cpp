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

// The run's set-up in one place, since every frame's step and line read it.
struct SceneRun {
    const std::string& path;
    abcd::Scene& scene;
    const abcd::Context& context;
    abcd::World& world;
    const abcd::Options& options;
    const std::string& picture_dir;
    const abcd::PictureOptions& view;
    const std::optional<abcd::VolumeOptions>& volume;
    std::vector<std::string> names;  // the objects' at frame 0, for the JSON lines' object pairs
    std::string renderer;
    nlohmann::json provenance;  // what produced the rows, in every JSON line so that each stands alone
};

// What produced the rows, as each JSON line repeats it.
nlohmann::json run_json(const SceneRun& run, std::size_t triangles, int count)
{
    nlohmann::json out = provenance_json(run.context);
    out["mode"] = abcd::name(run.options.mode);
    out["options"] = options_json(run.options);
    if (run.volume) out["volume_options"] = volume_options_json(*run.volume);
    out["scene"] = {{"path", run.path},
                    {"name", run.scene.name()},
                    {"objects", run.scene.size()},
                    {"triangles_at_frame_0", triangles},
                    {"frames", count}};
    return out;
}

// The table's heading says what ran, on what, with which options, for a reader who has only the table.
void print_header(const SceneRun& run, std::size_t triangles, int count)
{
    std::printf("scene %s (%s): %zu objects, %zu triangles at frame 0, %d frames of %.2f ms\n",
                run.scene.name().c_str(), run.path.c_str(), run.scene.size(), triangles, count,
                run.scene.dt() * 1000.0);
    if (!run.scene.description().empty()) std::printf("%s\n", run.scene.description().c_str());
    std::printf("renderer: %s (%s)\n", run.renderer.c_str(), run.context.platform().c_str());
    std::printf("options: %s\n\n", describe(run.options).c_str());
    if (run.volume)
        std::printf("volume: %s, summed over each frame's colliding object pairs\n\n", describe(*run.volume).c_str());
    std::printf("| frame |   PCSs | collisions |  GPU ms | CPU ms | total ms | box pairs | colliding objects |%s\n",
                run.volume ? "     volume |      lower |      upper | volume ms |" : "");
    std::printf("|------:|-------:|-----------:|--------:|-------:|---------:|----------:|------------------:|%s\n",
                run.volume ? "-----------:|-----------:|-----------:|----------:|" : "");
}

// Frame f's query, and its picture; 0, or the exit status for what failed:
// the scene (2) or the query (error_status). The time to bring the world to
// the frame goes to scene_ms.
int run_frame(const SceneRun& run, int f, abcd::Frame& frame, std::vector<abcd::ObjectVolume>& volumes,
              double& scene_ms)
{
    using Clock = std::chrono::steady_clock;
    try {
        const auto start = Clock::now();
        run.scene.apply(f, run.world);
        scene_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: scene '%s', frame %d: %s\n", run.path.c_str(), f, e.what());
        return kUsage;
    }
    try {
        frame = run.world.collide(run.options);
        if (run.volume) volumes = run.world.intersection_volumes(frame, *run.volume);
        if (!run.picture_dir.empty()) write_frame_picture(run.picture_dir, f, run.view, run.world, frame);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: scene '%s', frame %d: %s\n", run.path.c_str(), f, e.what());
        return error_status(e);
    }
    return 0;
}

// GPU and CPU as the paper's Table 1 splits them.
double gpu_ms(const abcd::Stats& s) { return s.gpu_surface_ms + s.gpu_pcs_ms; }
double cpu_ms(const abcd::Stats& s) { return s.broadphase_ms + s.narrowphase_ms; }

// --json: a line a frame, each standing alone, so that a reader can stop at any frame.
nlohmann::json frame_json(const SceneRun& run, int f, const abcd::Frame& frame,
                          const std::vector<abcd::ObjectVolume>& volumes, double scene_ms)
{
    const abcd::Stats& s = frame.stats;
    nlohmann::json out;
    out["frame"] = f;
    out["time"] = f * run.scene.dt();
    out["box_pairs"] = frame.box_pairs;
    out["pcs"] = s.pcs;
    out["collisions"] = s.collisions;
    out["object_pairs"] = nlohmann::json::array();
    for (const auto& c : frame.collisions) {
        out["object_pairs"].push_back({{"a", c.a},
                                       {"b", c.b},
                                       {"names", {run.names[c.a], run.names[c.b]}},
                                       {"collisions", c.result.pairs.size()}});
        for (const abcd::ObjectVolume& v : volumes)
            if (v.a == c.a && v.b == c.b) out["object_pairs"].back()["volume"] = volume_json(v.result, *run.volume);
    }
    out["gpu_ms"] = gpu_ms(s);
    out["cpu_ms"] = cpu_ms(s);
    out["total_ms"] = s.total_ms;
    out["scene_ms"] = scene_ms;
    out["stats"] = stats_json(s, run.options);
    out["stats"]["renderer"] = run.renderer;
    out["stats"]["platform"] = run.context.platform();
    out["run"] = run.provenance;
    return out;
}

// The table grows as the frames end: a slow scene shows its progress in the table itself.
void print_row(const SceneRun& run, int f, const abcd::Frame& frame, const std::vector<abcd::ObjectVolume>& volumes)
{
    const abcd::Stats& s = frame.stats;
    std::printf("| %5d | %6llu | %10llu | %7.2f | %6.2f | %8.2f | %9zu | %17zu |", f,
                static_cast<unsigned long long>(s.pcs), static_cast<unsigned long long>(s.collisions), gpu_ms(s),
                cpu_ms(s), s.total_ms, frame.box_pairs, frame.collisions.size());
    if (run.volume) {
        // The pairs' brackets add up to a bracket of the sum.
        double volume = 0.0, lower = 0.0, upper = 0.0, ms = 0.0;
        for (const abcd::ObjectVolume& v : volumes)
            volume += v.result.volume, lower += v.result.lower, upper += v.result.upper, ms += v.result.stats.total_ms;
        std::printf(" %10.4g | %10.4g | %10.4g | %9.2f |", volume, lower, upper, ms);
    }
    std::printf("\n");
    std::fflush(stdout);  // a row a frame, also through a pipe
}

// The summary line after the table covers the frames done, also when Ctrl-C ends the run early.
struct Tally {
    struct Range {
        double lo = INFINITY, hi = -INFINITY, sum = 0.0;
        void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v), sum += v; }
    } total, pcs, collisions;
    int measured = 0, incomplete = 0, first_gpu = -1;

    void add(int f, int count, const abcd::Stats& s)
    {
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
    }

    void print(int done) const
    {
        const std::string left_out = first_gpu < 0 || done == 1
                                         ? std::string()
                                         : " over all frames but " + std::to_string(first_gpu) +
                                               ", the first to use the GPU (it compiles shaders)";
        std::printf("\n%d frame%s: %.0f to %.0f PCSs, %.0f to %.0f colliding triangle pairs; total %.2f to %.2f ms "
                    "(mean %.2f)%s\n",
                    done, done == 1 ? "" : "s", pcs.lo, pcs.hi, collisions.lo, collisions.hi, total.lo, total.hi,
                    total.sum / measured, left_out.c_str());
        if (incomplete > 0)
            std::printf("%d frames reached a bound (passes, memory or queries; --json says which): pairs may be "
                        "missed there\n",
                        incomplete);
    }
};
}  // namespace

// Timed as the paper's Table 1: GPU (surface buffering and PCS reduction)
// and CPU (broad and narrow phase).
int run_scene(const std::string& path, int frames, const abcd::Options& options, bool json,
              const std::string& picture_dir, const abcd::PictureOptions& view,
              const std::optional<abcd::VolumeOptions>& volume)
{
    std::optional<abcd::Scene> scene;
    try {
        scene = abcd::Scene::load(path);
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
        return error_status(e);
    }
    SceneRun run{path, *scene, *context, *world, options, picture_dir, view, volume, {}, context->renderer(), {}};
    std::size_t triangles = 0;
    for (const auto& object : scene->frame(0)) {
        run.names.push_back(object.name);
        triangles += object.mesh.triangles.size();
    }
    run.provenance = run_json(run, triangles, count);
    if (!json) print_header(run, triangles, count);
    Tally tally;
    // Ctrl-C ends the run after the frame in progress, with the summary of
    // the frames done; a terminal sees which frame it is at.
    std::signal(SIGINT, [](int) { interrupted = 1; });
    const bool progress = isatty(STDERR_FILENO) != 0;
    int done = 0;
    for (int f = 0; f < count && !interrupted; ++f, ++done) {
        if (progress) std::fprintf(stderr, "\rframe %d of %d ", f + 1, count);
        abcd::Frame frame;
        std::vector<abcd::ObjectVolume> volumes;
        double scene_ms = 0.0;
        if (const int status = run_frame(run, f, frame, volumes, scene_ms); status != 0) return status;
        tally.add(f, count, frame.stats);
        if (json)
            std::cout << frame_json(run, f, frame, volumes, scene_ms).dump() << std::endl;
        else
            print_row(run, f, frame, volumes);
        if (!std::cout || std::ferror(stdout)) {
            std::signal(SIGINT, SIG_DFL);
            return check_stdout();
        }
    }
    std::signal(SIGINT, SIG_DFL);
    if (progress) std::fprintf(stderr, "\r\033[K");
    if (interrupted) std::fprintf(stderr, "collide: interrupted after %d of %d frames\n", done, count);
    if (done == 0) return kInterrupted;
    if (!json) tally.print(done);
    return interrupted ? kInterrupted : 0;
}

}  // namespace collide
