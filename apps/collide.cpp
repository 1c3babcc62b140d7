// collide: which triangles of two meshes intersect (design.md's contract).
//   collide A B [--resolution N] [--eps E] [--mode fast|conservative] [--json]
//   collide --self A [...]: pairs ia < ib of A's triangles that share no vertex
//   collide --scene FILE [--frames N] [...]: a scene (docs/scenes.md) frame by
//     frame, as a table like the paper's Table 1 or one JSON object a frame
// Exit status: 0 when it ran (collision or not), 2 for bad input or usage,
// 1 when the machine cannot run it (no EGL display, no OpenGL 4.5).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"

namespace {

constexpr int kUsage = 2;
constexpr int kCannotRun = 1;
constexpr int kInterrupted = 130;  // the shell's 128 + SIGINT
constexpr int kMaxFrames = 1000000;

// An abcd::Error from a query: the input's fault (2) or the machine's (1).
int error_status(const abcd::Error& e)
{
    return dynamic_cast<const abcd::InputError*>(&e) != nullptr ? kUsage : kCannotRun;
}

std::string plain(double x)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", x);
    return text;
}

// CLI11's numeric ranges let NaN through and print DBL_MAX in full: this
// check parses the text itself and states its bounds in plain numbers.
// `above`: lo itself is refused.
CLI::Validator number_in(double lo, double hi, bool whole, bool above = false)
{
    const std::string bounds =
        above ? "above " + plain(lo) + " and at most " + plain(hi) : "from " + plain(lo) + " to " + plain(hi);
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(value) || (whole && value != std::floor(value)))
                return "'" + text + "' is not " + (whole ? "a whole number" : "a finite number");
            if (value < lo || (above && value == lo) || value > hi) return "'" + text + "' is not " + bounds;
            return {};
        },
        (whole ? "INT " : "NUMBER ") + bounds);
}

volatile std::sig_atomic_t interrupted = 0;

// "x,y,z" (or "deg,x,y,z") into numbers; throws CLI::ValidationError.
std::vector<double> numbers(const std::string& text, std::size_t count, const char* option)
{
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        std::size_t used = 0;
        double value = 0.0;
        try {
            value = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != item.size() || item.empty() || !std::isfinite(value))
            throw CLI::ValidationError(option, "'" + text + "' is not " + std::to_string(count) +
                                                   " comma-separated numbers");
        values.push_back(value);
    }
    if (values.size() != count)
        throw CLI::ValidationError(option, "'" + text + "' is not " + std::to_string(count) +
                                               " comma-separated numbers");
    return values;
}

const char* abuffer_name(abcd::ABufferKind kind);
const char* reduction_name(abcd::Reduction r);

// Stats as JSON, with the A-buffer and reduction that produced them.
nlohmann::json stats_json(const abcd::Stats& s, const abcd::Options& o)
{
    return {
        {"abuffer", abuffer_name(o.abuffer)}, {"reduction", reduction_name(o.reduction)},
        {"views", s.views}, {"abuffers", s.abuffers}, {"resolution", s.resolution}, {"width", s.width}, {"height", s.height}, {"axis", s.axis}, {"samples", s.samples},
        {"passes", s.passes}, {"triangles_rendered", s.triangles_rendered}, {"fragments", s.fragments},
        {"fragments_captured", s.fragments_captured}, {"max_depth_complexity", s.max_depth_complexity},
        {"overflowed_pixels", s.overflowed_pixels}, {"cells_skipped", s.cells_skipped},
        {"pcs_dropped", s.pcs_dropped}, {"queries_skipped", s.queries_skipped}, {"complete", s.complete()}, {"pcs", s.pcs},
        {"pcs_unique", s.pcs_unique}, {"collisions", s.collisions}, {"feedback_regrows", s.feedback_regrows},
        {"eps", s.eps}, {"pixel_size", s.pixel_size}, {"broadphase_ms", s.broadphase_ms},
        {"gpu_surface_ms", s.gpu_surface_ms}, {"gpu_pcs_ms", s.gpu_pcs_ms}, {"gpu_wall_ms", s.gpu_wall_ms},
        {"narrowphase_ms", s.narrowphase_ms}, {"total_ms", s.total_ms},
    };
}

// What a bound cost, for a Stats that is not complete().
std::string losses(const abcd::Stats& s)
{
    std::string out;
    auto add = [&](std::uint64_t n, const char* what) {
        if (n == 0) return;
        if (!out.empty()) out += ", ";
        out += std::to_string(n) + " " + what;
    };
    add(s.overflowed_pixels, "pixels lost fragments (max_passes or max_memory_mib)");
    add(s.cells_skipped, "cells not rendered (max_memory_mib)");
    add(s.pcs_dropped, "PCSs dropped (max_memory_mib)");
    add(s.queries_skipped, "queries not run (max_queries)");
    return out;
}

const char* abuffer_name(abcd::ABufferKind kind) { return kind == abcd::ABufferKind::Lists ? "lists" : "stencil"; }
const char* reduction_name(abcd::Reduction r) { return r == abcd::Reduction::Compute ? "compute" : "feedback"; }

void print_summary(const std::string& name_a, const abcd::Mesh& a, const std::string& name_b,
                   const abcd::Mesh& b, const abcd::Result& result, const abcd::Context& context,
                   const abcd::Options& options)
{
    const abcd::Stats& s = result.stats;
    std::printf("%s (%zu triangles) against %s (%zu triangles) on %s\n", name_a.c_str(), a.triangles.size(),
                name_b.c_str(), b.triangles.size(), context.renderer().c_str());
    if (s.views == 0) {
        std::printf("the bounding boxes do not overlap, or no triangle reaches into their overlap: no collision\n");
        return;
    }
    // Stats::axis: 0, 1, 2 along x, y, z; 3 a skew view.
    static const char* axes[] = {"x", "y", "z", "skew"};
    char passes[96];
    if (options.abuffer == abcd::ABufferKind::Lists)
        std::snprintf(passes, sizeof passes, "fragment lists, %d pass%s", s.passes, s.passes == 1 ? "" : "es");
    else
        std::snprintf(passes, sizeof passes, "stencil routing, %d pass%s of %d samples", s.passes,
                      s.passes == 1 ? "" : "es", s.samples);
    std::printf("%d view%s, A-buffer %dx%d along %s, %s, %llu fragments (deepest pixel %u)\n", s.views,
                s.views == 1 ? "" : "s", s.width, s.height, axes[s.axis], passes,
                static_cast<unsigned long long>(s.fragments), s.max_depth_complexity);
    if (!s.complete()) std::printf("INCOMPLETE: %s; pairs may be missed\n", losses(s).c_str());
    std::printf("%llu PCSs, %llu distinct, %llu colliding triangle pairs\n",
                static_cast<unsigned long long>(s.pcs), static_cast<unsigned long long>(s.pcs_unique),
                static_cast<unsigned long long>(s.collisions));
    std::printf("time: broad phase %.2f ms, GPU surface %.2f ms, GPU PCS (%s) %.2f ms, narrow phase %.2f ms, "
                "total %.2f ms\n",
                s.broadphase_ms, s.gpu_surface_ms, reduction_name(options.reduction), s.gpu_pcs_ms, s.narrowphase_ms,
                s.total_ms);
    if (options.mode == abcd::Mode::Fast)
        std::printf("fast mode finds the pairs that pixel centres see; --mode conservative finds every one\n");
    const std::size_t shown = std::min<std::size_t>(result.pairs.size(), 8);
    for (std::size_t k = 0; k < shown; ++k)
        std::printf("  triangle %u x triangle %u\n", result.pairs[k].a, result.pairs[k].b);
    if (shown < result.pairs.size()) std::printf("  ... and %zu more (--json lists all)\n", result.pairs.size() - shown);
}

std::string describe(const abcd::Options& o)
{
    char eps[64];
    if (o.eps) std::snprintf(eps, sizeof eps, "%g", *o.eps);
    else std::snprintf(eps, sizeof eps, "%s", o.mode == abcd::Mode::Conservative ? "1e-4 of the ROI" : "one pixel");
    static const char* axes[] = {"auto", "x", "y", "z", "skew"};  // in the order of abcd::Axis
    const std::string views = o.views == 3 ? (o.axis == abcd::Axis::Skew ? "3 skew views" : "3 views")
                                           : std::string("1 view along ") + axes[static_cast<int>(o.axis)];
    return std::string("mode ") + (o.mode == abcd::Mode::Conservative ? "conservative" : "fast") + ", resolution " +
           (o.resolution == 0 ? "chosen per ROI" : std::to_string(o.resolution)) + ", eps " + eps + ", " + views +
           ", A-buffer " + abuffer_name(o.abuffer) + ", reduction " + reduction_name(o.reduction) +
           (o.abuffer == abcd::ABufferKind::Stencil ? ", at most " + std::to_string(o.max_passes) + " passes" : "");
}

// --scene: the scene's frames one after another in one World, timed as the
// paper's Table 1 (GPU: surface buffering and PCS reduction; CPU: broad and
// narrow phase). Scene errors are bad input (2); GL failures cannot run (1).
int run_scene(const std::string& path, int frames, const abcd::Options& options, bool json)
{
    using Clock = std::chrono::steady_clock;
    std::optional<abcd::Scene> scene;
    try {
        scene = abcd::Scene::load(path);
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

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"collide: the colliding triangle pairs of two meshes, by A-buffer collision detection"};
    std::string path_a, path_b, mode = "fast", translate, rotate, axis = "auto", scene;
    std::string abuffer = "lists", reduction = "compute";
    abcd::Options options;
    double eps = -1.0;
    bool json = false;
    int repeat = 1, frames = 0;
    bool self = false;
    app.add_option("A", path_a, "first mesh file (any format assimp reads)");
    app.add_option("B", path_b, "second mesh file (not with --self)");
    app.add_flag("--self", self, "self-collision of A: pairs ia < ib of triangles that share no vertex");
    app.add_option("--resolution", options.resolution,
                   "A-buffer cell side in pixels; 0: chosen per ROI from its triangles' size")
        ->capture_default_str()->check(number_in(0, 4096, true));
    double pixel_size = 0.0;
    app.add_option("--pixel-size", pixel_size,
                   "cell side from the ROI's extent instead: world units per pixel (overrides --resolution)")
        ->check(number_in(0, abcd::kMaxCoordinate, false, true));
    app.add_option("--abuffer-side", options.abuffer_side,
                   "largest side of the A-buffers that the cells of all ROIs are packed into")
        ->capture_default_str()->check(number_in(16, 4096, true));
    app.add_option("--eps", eps, "depth threshold in world units (default: one pixel)")
        ->check(number_in(0, abcd::kMaxCoordinate, false));
    app.add_option("--mode", mode, "fast (pixel centres, the paper's) or conservative (every pixel touched: misses nothing)")
        ->capture_default_str()
        ->check(CLI::IsMember({"fast", "conservative"}));
    app.add_option("--axis", axis,
                   "view axis: auto, x, y, z or skew (an oblique one that sees no axis-aligned face edge-on)")
        ->capture_default_str()->check(CLI::IsMember({"auto", "x", "y", "z", "skew"}));
    app.add_option("--views", options.views,
                   "1: one view (along --axis); 3: along x, y and z (--axis skew: a skew orthogonal triple)")
        ->capture_default_str()->check(number_in(1, 3, true))->check(CLI::IsMember({1, 3}));
    app.add_option("--abuffer", abuffer,
                   "lists (count, prefix sum, scatter: every fragment in two passes) or stencil (the paper's "
                   "stencil routing, K fragments a pixel a pass)")
        ->capture_default_str()
        ->check(CLI::IsMember({"lists", "stencil"}));
    app.add_option("--reduction", reduction,
                   "how PCSs are compacted on the GPU: compute (a compute shader) or feedback (the paper's "
                   "transform-feedback geometry shader)")
        ->capture_default_str()
        ->check(CLI::IsMember({"compute", "feedback"}));
    app.add_option("--max-passes", options.max_passes, "bound on stencil-routing passes")
        ->capture_default_str()->check(number_in(1, 1 << 20, true));
    app.add_option("--max-memory-mib", options.max_memory_mib,
                   "bound on a query's or frame's memory: A-buffer, PCSs, prepared triangles (what it costs is "
                   "reported)")
        ->capture_default_str()->check(number_in(1, 1 << 20, true));
    app.add_option("--max-queries", options.max_queries, "with --scene: bound on the queries a frame runs")
        ->capture_default_str()->check(number_in(1, 10000000, true));
    app.add_option("--translate-b", translate, "move B by X,Y,Z (after --rotate-b)");
    app.add_option("--rotate-b", rotate, "rotate B by DEG about the axis X,Y,Z through the origin");
    app.add_option("--repeat", repeat,
                   "run the query N times and report the last: the first pays for llvmpipe's shader compilation")
        ->capture_default_str()->check(number_in(1, 100000, true));
    app.add_option("--scene", scene, "a scene file (docs/scenes.md) instead of meshes: a table of its frames");
    app.add_option("--frames", frames, "with --scene: how many frames to run (default: the file's count)")
        ->check(number_in(1, kMaxFrames, true));
    app.add_flag("--json", json, "print one JSON object: pairs, segments, stats (--scene: one a frame, a line each)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }

    options.mode = mode == "conservative" ? abcd::Mode::Conservative : abcd::Mode::Fast;
    if (eps >= 0.0) options.eps = eps;
    options.abuffer = abuffer == "stencil" ? abcd::ABufferKind::Stencil : abcd::ABufferKind::Lists;
    options.reduction = reduction == "feedback" ? abcd::Reduction::TransformFeedback : abcd::Reduction::Compute;
    if (pixel_size > 0.0) options.pixel_size = pixel_size;
    options.axis = axis == "x" ? abcd::Axis::X : axis == "y" ? abcd::Axis::Y : axis == "z" ? abcd::Axis::Z
                   : axis == "skew" ? abcd::Axis::Skew : abcd::Axis::Auto;
    if (!scene.empty()) {
        const char* other = !path_a.empty() ? "mesh files" : self ? "--self" : !translate.empty() ? "--translate-b"
                            : !rotate.empty() ? "--rotate-b" : app.count("--repeat") ? "--repeat" : nullptr;
        if (other) {
            std::fprintf(stderr, "collide: --scene takes no %s (the scene file says what there is)\n", other);
            return kUsage;
        }
        try {
            options.validate();
        } catch (const abcd::Error& e) {
            std::fprintf(stderr, "collide: %s\n", e.what());
            return kUsage;
        }
        return run_scene(scene, frames, options, json);
    }
    if (frames > 0) {
        std::fprintf(stderr, "collide: --frames needs --scene\n");
        return kUsage;
    }
    if (path_a.empty()) {
        std::fprintf(stderr, "collide: A is required (or --scene FILE)\n");
        return kUsage;
    }
    if (self && !path_b.empty()) {
        std::fprintf(stderr, "collide: --self takes one mesh, not two\n");
        return kUsage;
    }
    if (!self && path_b.empty()) {
        std::fprintf(stderr, "collide: B is required (or --self for one mesh)\n");
        return kUsage;
    }
    if (self && (!translate.empty() || !rotate.empty())) {
        std::fprintf(stderr, "collide: --translate-b and --rotate-b need a mesh B, not --self\n");
        return kUsage;
    }
    abcd::Pose pose_b(1.0);
    try {
        if (!translate.empty()) {
            const auto t = numbers(translate, 3, "--translate-b");
            pose_b = glm::translate(glm::dmat4(1.0), glm::dvec3(t[0], t[1], t[2]));
        }
        if (!rotate.empty()) {
            const auto r = numbers(rotate, 4, "--rotate-b");
            glm::dvec3 around(r[1], r[2], r[3]);
            // Scaled first, so that an axis of huge components has a finite length.
            const double largest = std::max({std::abs(around.x), std::abs(around.y), std::abs(around.z)});
            if (largest == 0.0) throw CLI::ValidationError("--rotate-b", "the axis is zero");
            around /= largest;
            pose_b = pose_b * glm::rotate(glm::dmat4(1.0), glm::radians(r[0]), glm::normalize(around));
        }
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }

    // Degenerate triangles never collide: say how many there are (often most
    // of a file far from the origin, whose coordinates float rounds together).
    const auto load_mesh_warning = [](const std::string& path) {
        abcd::LoadReport report;
        abcd::Mesh mesh = abcd::load_mesh(path, &report);
        if (report.degenerate_triangles > 0)
            std::fprintf(stderr,
                         "collide: %s: %zu of %zu triangles are degenerate (zero area) as loaded and never collide; "
                         "the file has them, or float storage rounded coordinates far from the origin together\n",
                         path.c_str(), report.degenerate_triangles, mesh.triangles.size());
        return mesh;
    };
    abcd::Mesh a, b;
    try {
        options.validate();
        a = load_mesh_warning(path_a);
        if (!self) b = load_mesh_warning(path_b);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }

    try {
        abcd::Context context = abcd::Context::create();
        abcd::Detector detector(context);
        abcd::Result result;
        for (int run = 0; run < repeat; ++run)
            result = self ? detector.collide_self(a, abcd::Pose(1.0), options)
                          : detector.collide(a, abcd::Pose(1.0), b, pose_b, options);
        if (json) {
            nlohmann::json out;
            out["pairs"] = nlohmann::json::array();
            out["segments"] = nlohmann::json::array();
            for (std::size_t k = 0; k < result.pairs.size(); ++k) {
                const auto& s = result.segments[k];
                out["pairs"].push_back({result.pairs[k].a, result.pairs[k].b});
                out["segments"].push_back({{s.a.x, s.a.y, s.a.z}, {s.b.x, s.b.y, s.b.z}});
            }
            out["stats"] = stats_json(result.stats, options);
            out["stats"]["renderer"] = context.renderer();
            out["stats"]["platform"] = context.platform();
            std::cout << out.dump() << '\n';
        } else {
            print_summary(path_a, a, self ? path_a + " (itself)" : path_b, self ? a : b, result, context, options);
        }
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return error_status(e);
    }
    return 0;
}
