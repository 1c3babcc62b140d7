#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "abcd/mesh_file.hpp"
#include "abcd/version.hpp"

namespace collide {

nlohmann::json stats_json(const abcd::Stats& s, const abcd::Options& o)
{
    nlohmann::json out = {{"abuffer", abcd::name(o.abuffer)}, {"reduction", abcd::name(o.reduction)}};
    abcd::for_each_field(s, [&](const char* name, auto value) { out[name] = value; });
    return out;
}

nlohmann::json options_json(const abcd::Options& o) { return table_json(o); }

nlohmann::json provenance_json(const abcd::Context& context)
{
    return {{"version", ABCD_VERSION_STRING},
            {"library_version", abcd::version()},
            {"renderer", context.renderer()},
            {"gl_version", context.version()},
            {"platform", context.platform()}};
}

nlohmann::json input_json(const std::string& path, const abcd::Mesh& mesh)
{
    return {{"path", path}, {"vertices", mesh.positions.size()}, {"triangles", mesh.triangles.size()}};
}

nlohmann::json pose_json(const abcd::Pose& pose)
{
    nlohmann::json out = nlohmann::json::array();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) out.push_back(pose[col][row]);  // glm is column-major
    return out;
}

nlohmann::json result_json(const abcd::Context& context, const abcd::Options& options, nlohmann::json inputs, bool self,
                           const abcd::Pose& pose_a, const abcd::Pose& pose_b, const abcd::Result& result)
{
    nlohmann::json out = provenance_json(context);
    out["mode"] = abcd::name(options.mode);
    out["options"] = options_json(options);
    out["inputs"] = std::move(inputs);
    out["self"] = self;
    out["pose_a"] = pose_json(pose_a);
    out["pose_b"] = pose_json(pose_b);
    out["pairs"] = nlohmann::json::array();
    out["segments"] = nlohmann::json::array();
    for (std::size_t k = 0; k < result.pairs.size(); ++k) {
        const auto& s = result.segments[k];
        out["pairs"].push_back({result.pairs[k].a, result.pairs[k].b});
        out["segments"].push_back({{s.a.x, s.a.y, s.a.z}, {s.b.x, s.b.y, s.b.z}});
    }
    if (options.normals) {
        out["normals"] = nlohmann::json::array();  // normals[k]: pairs[k]'s two planes
        for (const auto& n : result.normals) out["normals"].push_back({{n.a.x, n.a.y, n.a.z}, {n.b.x, n.b.y, n.b.z}});
    }
    out["stats"] = stats_json(result.stats, options);
    out["stats"]["renderer"] = context.renderer();
    out["stats"]["platform"] = context.platform();
    return out;
}

namespace {
nlohmann::json vec_json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

nlohmann::json rows_json(const std::vector<glm::dvec3>& rows)
{
    nlohmann::json out = nlohmann::json::array();
    for (const glm::dvec3& v : rows) out.push_back(vec_json(v));
    return out;
}

nlohmann::json wrench_json(const abcd::Wrench& w)
{
    return {{"force", vec_json(w.force)}, {"torque", vec_json(w.torque)}};
}

// (upper - lower) / volume; infinite where the estimate is 0 and the bracket is not.
double relative_width(const abcd::VolumeResult& v)
{
    const double width = v.upper - v.lower;
    return v.volume > 0.0 ? width / v.volume : width > 0.0 ? INFINITY : 0.0;
}
}  // namespace

nlohmann::json volume_options_json(const abcd::VolumeOptions& o) { return table_json(o); }

nlohmann::json volume_json(const abcd::VolumeResult& v, const abcd::VolumeOptions& o)
{
    nlohmann::json stats;
    abcd::for_each_field(v.stats, [&](const char* name, auto value) { stats[name] = value; });
    const double width = relative_width(v);
    return {{"volume", v.volume},
            {"lower", v.lower},
            {"upper", v.upper},
            // JSON has no infinity: null where the estimate is 0 and the bracket is not.
            {"relative_width", std::isfinite(width) ? nlohmann::json(width) : nlohmann::json()},
            {"options", volume_options_json(o)},
            {"stats", std::move(stats)},
            {"roi",
             v.roi ? nlohmann::json{{"min", vec_json(v.roi->min)}, {"max", vec_json(v.roi->max)}} : nlohmann::json()},
            {"wrench_a", wrench_json(v.wrench_a)},
            {"wrench_b", wrench_json(v.wrench_b)},
            {"gradient_a", rows_json(v.gradient_a)},
            {"gradient_b", rows_json(v.gradient_b)}};
}

void print_volume(const abcd::VolumeResult& v, const abcd::VolumeOptions& o)
{
    const abcd::VolumeStats& s = v.stats;
    if (!v.roi) {
        std::printf("intersection volume 0: the bounding boxes do not overlap\n");
        return;
    }
    const double width = relative_width(v);
    char relative[48];
    if (std::isfinite(width))
        std::snprintf(relative, sizeof relative, "relative width %.3g%%", 100.0 * width);
    else
        std::snprintf(relative, sizeof relative, "the estimate is 0");
    std::printf("intersection volume %.6g, bracket [%.6g, %.6g] (%s)\n", v.volume, v.lower, v.upper, relative);
    std::printf("volume: resolution %d, %d view%s, %d round%s", s.resolution, s.views, s.views == 1 ? "" : "s",
                s.rounds, s.rounds == 1 ? "" : "s");
    if (o.precision > 0.0)
        std::printf(", precision %.3g%% %s", 100.0 * o.precision,
                    s.precision_met
                        ? "met"
                        : ("not met by --volume-max-resolution " + std::to_string(o.max_resolution)).c_str());
    std::printf(", %llu fragments (deepest pixel %u)\n", static_cast<unsigned long long>(s.fragments),
                s.max_depth_complexity);
    if (s.deep_pixels + s.lost_pixels + s.unsettled_pixels > 0)
        std::printf("volume: %llu deep, %llu lost and %llu unsettled pixels count as possibly inside (in upper)\n",
                    static_cast<unsigned long long>(s.deep_pixels), static_cast<unsigned long long>(s.lost_pixels),
                    static_cast<unsigned long long>(s.unsettled_pixels));
    std::printf("volume time: setup %.2f ms, GPU %.2f ms, gradient %.2f ms, total %.2f ms\n", s.setup_ms, s.gpu_wall_ms,
                s.gradient_ms, s.total_ms);
}

void write_result_json(std::ostream& out, const abcd::Context& context, const abcd::Options& options,
                       nlohmann::json inputs, bool self, const abcd::Pose& pose_a, const abcd::Pose& pose_b,
                       const abcd::Result& result, const nlohmann::json& volume)
{
    // Everything but the per-pair arrays as result_json makes it; those are
    // written element by element, so that a query of millions of pairs
    // costs its own arrays and not a JSON tree of them.
    abcd::Result head;
    head.stats = result.stats;
    nlohmann::json rest = result_json(context, options, std::move(inputs), self, pose_a, pose_b, head);
    if (!volume.is_null()) rest["volume"] = volume;
    const auto vec = [](const glm::dvec3& v) { return nlohmann::json{v.x, v.y, v.z}.dump(); };
    const auto stream = [&](const std::string& key) {
        out << nlohmann::json(key).dump() << ":[";
        for (std::size_t k = 0; k < result.pairs.size(); ++k) {
            if (k > 0) out << ',';
            if (key == "pairs") {
                out << '[' << result.pairs[k].a << ',' << result.pairs[k].b << ']';
            } else if (key == "segments") {
                out << '[' << vec(result.segments[k].a) << ',' << vec(result.segments[k].b) << ']';
            } else {
                out << '[' << vec(result.normals[k].a) << ',' << vec(result.normals[k].b) << ']';
            }
        }
        out << ']';
    };
    // The keys in nlohmann's (sorted) order, the streamed ones among them.
    std::vector<std::string> streamed = {"pairs", "segments"};
    if (options.normals) streamed.push_back("normals");
    std::sort(streamed.begin(), streamed.end());
    bool first = true;
    auto next = streamed.begin();
    const auto separator = [&] {
        if (!first) out << ',';
        first = false;
    };
    out << '{';
    for (const auto& [key, value] : rest.items()) {
        if (std::find(streamed.begin(), streamed.end(), key) != streamed.end()) continue;
        for (; next != streamed.end() && *next < key; ++next) separator(), stream(*next);
        separator();
        out << nlohmann::json(key).dump() << ':' << value.dump();
    }
    for (; next != streamed.end(); ++next) separator(), stream(*next);
    out << "}\n";
}

// Degenerate triangles collide only as the segments or points they are: say
// how many there are (often most of a file far from the origin, whose
// coordinates float rounds together).
abcd::Mesh load_mesh_warning(const std::string& path)
{
    abcd::LoadReport report;
    abcd::Mesh mesh = abcd::load_mesh(path, &report);
    if (report.degenerate_triangles > 0)
        std::fprintf(stderr,
                     "collide: %s: %zu of %zu triangles are degenerate (zero area) as loaded: they collide only as the "
                     "segments or points they are, with no normal; the file has them, or float storage rounded "
                     "coordinates far from the origin together\n",
                     path.c_str(), report.degenerate_triangles, mesh.triangles.size());
    return mesh;
}

std::string describe(const abcd::Options& o)
{
    char eps[64];
    if (o.eps)
        std::snprintf(eps, sizeof eps, "%g", *o.eps);
    else
        std::snprintf(eps, sizeof eps, "%s", o.mode == abcd::Mode::Conservative ? "1e-4 of the ROI" : "one pixel");
    char pixel[64];
    if (o.pixel_size) std::snprintf(pixel, sizeof pixel, "pixel size %g", *o.pixel_size);
    const std::string cells = o.pixel_size        ? std::string(pixel)
                              : o.resolution == 0 ? std::string("resolution chosen per ROI")
                                                  : "resolution " + std::to_string(o.resolution);
    const std::string views = o.views == 3 ? (o.axis == abcd::Axis::Skew ? "3 skew views" : "3 views")
                                           : std::string("1 view along ") + abcd::name(o.axis);
    return std::string("mode ") + abcd::name(o.mode) + ", " + cells + ", eps " + eps + ", " + views + ", A-buffer " +
           abcd::name(o.abuffer) + ", reduction " + abcd::name(o.reduction) +
           (o.abuffer == abcd::ABufferKind::Stencil ? ", at most " + std::to_string(o.max_passes) + " passes" : "");
}

std::string describe(const abcd::VolumeOptions& o)
{
    char precision[96] = "";
    if (o.precision > 0.0)
        std::snprintf(precision, sizeof precision, ", raised to at most %d for a relative width of %g",
                      o.max_resolution, o.precision);
    return "resolution " + std::to_string(o.resolution) + precision + (o.gradient ? ", gradient" : ", no gradient");
}

void print_summary(const std::string& name_a, const abcd::Mesh& a, const std::string& name_b, const abcd::Mesh& b,
                   const abcd::Result& result, const abcd::Context& context, const abcd::Options& options)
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
    // The bounds that cost work (fast mode's own sampling has its line below).
    std::vector<std::string> bounds = s.incomplete_reasons();
    if (s.point_sampled) bounds.erase(bounds.begin());
    if (!bounds.empty()) {
        std::string text;
        for (const std::string& reason : bounds) text += (text.empty() ? "" : "; ") + reason;
        std::printf("INCOMPLETE: %s; pairs may be missed\n", text.c_str());
    }
    std::printf("%llu PCSs, %llu distinct, %llu colliding triangle pairs\n", static_cast<unsigned long long>(s.pcs),
                static_cast<unsigned long long>(s.pcs_unique), static_cast<unsigned long long>(s.collisions));
    std::printf("time: broad phase %.2f ms, GPU surface %.2f ms, GPU PCS (%s) %.2f ms, narrow phase %.2f ms, "
                "total %.2f ms\n",
                s.broadphase_ms, s.gpu_surface_ms, abcd::name(options.reduction), s.gpu_pcs_ms, s.narrowphase_ms,
                s.total_ms);
    if (options.mode == abcd::Mode::Fast)
        std::printf("fast mode may miss pairs: it finds those that pixel centres see; --mode conservative finds "
                    "every one\n");
    const std::size_t shown = std::min<std::size_t>(result.pairs.size(), 8);
    for (std::size_t k = 0; k < shown; ++k)
        std::printf("  triangle %u x triangle %u\n", result.pairs[k].a, result.pairs[k].b);
    if (shown < result.pairs.size())
        std::printf("  ... and %zu more (--json lists all)\n", result.pairs.size() - shown);
}

}  // namespace collide
