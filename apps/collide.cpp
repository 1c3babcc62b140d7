// collide: which triangles of two meshes intersect (design.md's contract).
//   collide A B [--resolution N] [--eps E] [--mode fast|conservative] [--json]
//   collide --self A [...]: pairs ia < ib of A's triangles that share no vertex
// Exit status: 0 when it ran (collision or not), 2 for bad input or usage,
// 1 when the machine cannot run it (no EGL display, no OpenGL 4.5).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"

namespace {

constexpr int kUsage = 2;
constexpr int kCannotRun = 1;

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

nlohmann::json stats_json(const abcd::Stats& s)
{
    return {
        {"views", s.views}, {"resolution", s.resolution}, {"width", s.width}, {"height", s.height}, {"axis", s.axis}, {"samples", s.samples},
        {"passes", s.passes}, {"triangles_rendered", s.triangles_rendered}, {"fragments", s.fragments},
        {"fragments_captured", s.fragments_captured}, {"max_depth_complexity", s.max_depth_complexity},
        {"overflowed_pixels", s.overflowed_pixels}, {"complete", s.complete()}, {"pcs", s.pcs},
        {"pcs_unique", s.pcs_unique}, {"collisions", s.collisions}, {"feedback_regrows", s.feedback_regrows},
        {"eps", s.eps}, {"pixel_size", s.pixel_size}, {"broadphase_ms", s.broadphase_ms},
        {"gpu_surface_ms", s.gpu_surface_ms}, {"gpu_pcs_ms", s.gpu_pcs_ms}, {"gpu_wall_ms", s.gpu_wall_ms},
        {"narrowphase_ms", s.narrowphase_ms}, {"total_ms", s.total_ms},
    };
}

void print_summary(const std::string& name_a, const abcd::Mesh& a, const std::string& name_b,
                   const abcd::Mesh& b, const abcd::Result& result, const abcd::Context& context)
{
    const abcd::Stats& s = result.stats;
    std::printf("%s (%zu triangles) against %s (%zu triangles) on %s\n", name_a.c_str(), a.triangles.size(),
                name_b.c_str(), b.triangles.size(), context.renderer().c_str());
    if (s.views == 0) {
        std::printf("the bounding boxes do not overlap, or no triangle reaches into their overlap: no collision\n");
        return;
    }
    static const char* axes[] = {"x", "y", "z"};
    std::printf("%d view%s, A-buffer %dx%d along %s, %d pass%s of %d samples, %llu fragments (deepest pixel %u)%s\n",
                s.views, s.views == 1 ? "" : "s", s.width, s.height, axes[s.axis], s.passes, s.passes == 1 ? "" : "es", s.samples,
                static_cast<unsigned long long>(s.fragments), s.max_depth_complexity,
                s.complete() ? "" : ", SOME PIXELS OVERFLOWED");
    std::printf("%llu PCSs, %llu distinct, %llu colliding triangle pairs\n",
                static_cast<unsigned long long>(s.pcs), static_cast<unsigned long long>(s.pcs_unique),
                static_cast<unsigned long long>(s.collisions));
    std::printf("time: broad phase %.2f ms, GPU surface %.2f ms, GPU PCS %.2f ms, narrow phase %.2f ms, "
                "total %.2f ms\n",
                s.broadphase_ms, s.gpu_surface_ms, s.gpu_pcs_ms, s.narrowphase_ms, s.total_ms);
    const std::size_t shown = std::min<std::size_t>(result.pairs.size(), 8);
    for (std::size_t k = 0; k < shown; ++k)
        std::printf("  triangle %u x triangle %u\n", result.pairs[k].a, result.pairs[k].b);
    if (shown < result.pairs.size()) std::printf("  ... and %zu more (--json lists all)\n", result.pairs.size() - shown);
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"collide: the colliding triangle pairs of two meshes, by A-buffer collision detection"};
    std::string path_a, path_b, mode = "fast", translate, rotate, axis = "auto";
    abcd::Options options;
    double eps = -1.0;
    bool json = false;
    int repeat = 1;
    bool self = false;
    app.add_option("A", path_a, "first mesh file (any format assimp reads)")->required();
    app.add_option("B", path_b, "second mesh file (not with --self)");
    app.add_flag("--self", self, "self-collision of A: pairs ia < ib of triangles that share no vertex");
    app.add_option("--resolution", options.resolution,
                   "A-buffer cell side in pixels; 0: chosen per ROI from its triangles' size")
        ->capture_default_str()->check(CLI::Range(0, 4096));
    app.add_option("--eps", eps, "depth threshold in world units (default: one pixel)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--mode", mode, "fast (pixel centres, the paper's) or conservative (every pixel touched: misses nothing)")
        ->capture_default_str()
        ->check(CLI::IsMember({"fast", "conservative"}));
    app.add_option("--axis", axis, "view axis: auto, x, y or z")->capture_default_str()
        ->check(CLI::IsMember({"auto", "x", "y", "z"}));
    app.add_option("--views", options.views, "1: one view (along --axis); 3: along x, y and z")
        ->capture_default_str()->check(CLI::IsMember({1, 3}));
    app.add_option("--max-passes", options.max_passes, "bound on stencil-routing passes")
        ->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--translate-b", translate, "move B by X,Y,Z (after --rotate-b)");
    app.add_option("--rotate-b", rotate, "rotate B by DEG about the axis X,Y,Z through the origin");
    app.add_option("--repeat", repeat,
                   "run the query N times and report the last: the first pays for llvmpipe's shader compilation")
        ->capture_default_str()->check(CLI::Range(1, 100000));
    app.add_flag("--json", json, "print one JSON object: pairs, segments, stats");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }

    options.mode = mode == "conservative" ? abcd::Mode::Conservative : abcd::Mode::Fast;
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
    if (eps >= 0.0) options.eps = eps;
    options.axis = axis == "x" ? abcd::Axis::X : axis == "y" ? abcd::Axis::Y : axis == "z" ? abcd::Axis::Z
                                                                                          : abcd::Axis::Auto;
    abcd::Pose pose_b(1.0);
    try {
        if (!translate.empty()) {
            const auto t = numbers(translate, 3, "--translate-b");
            pose_b = glm::translate(glm::dmat4(1.0), glm::dvec3(t[0], t[1], t[2]));
        }
        if (!rotate.empty()) {
            const auto r = numbers(rotate, 4, "--rotate-b");
            const glm::dvec3 around(r[1], r[2], r[3]);
            if (glm::length(around) == 0.0) throw CLI::ValidationError("--rotate-b", "the axis is zero");
            pose_b = pose_b * glm::rotate(glm::dmat4(1.0), glm::radians(r[0]), glm::normalize(around));
        }
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }

    abcd::Mesh a, b;
    try {
        options.validate();
        a = abcd::load_mesh(path_a);
        if (!self) b = abcd::load_mesh(path_b);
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
            out["stats"] = stats_json(result.stats);
            out["stats"]["renderer"] = context.renderer();
            out["stats"]["platform"] = context.platform();
            std::cout << out.dump() << '\n';
        } else {
            print_summary(path_a, a, self ? path_a + " (itself)" : path_b, self ? a : b, result, context);
        }
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kCannotRun;
    }
    return 0;
}
