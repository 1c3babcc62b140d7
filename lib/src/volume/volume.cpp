// The intersection-volume query (volume.hpp): closedness checks, the ROI,
// the GPU stage (volume_pass.cpp) at growing resolution until the bracket
// is narrow enough, and the gradient's samples turned into per-vertex
// gradients and wrenches.
#include "volume/volume.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "mesh_checks.hpp"
#include "message.hpp"
#include "option_checks.hpp"

namespace abcd {

void VolumeOptions::validate() const
{
    detail::check_options(*this, "volume option");
    // A bound that depends on another option, which a row cannot state.
    if (max_resolution < resolution)
        throw InputError("volume option max_resolution=" + std::to_string(max_resolution) + " is outside " +
                         std::to_string(resolution) + "..4096 (resolution..4096)");
}

Wrench wrench_of(const std::vector<glm::dvec3>& gradient, const std::vector<glm::dvec3>& positions,
                 const glm::dvec3& about)
{
    if (gradient.size() != positions.size())
        throw InputError("wrench_of: " + std::to_string(gradient.size()) + " gradients for " +
                         std::to_string(positions.size()) + " positions");
    Wrench w;
    for (std::size_t i = 0; i < gradient.size(); ++i) {
        w.force -= gradient[i];
        w.torque -= glm::cross(positions[i] - about, gradient[i]);
    }
    return w;
}

}  // namespace abcd

namespace abcd::detail {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// FNV-1a over the index array: the closedness check depends on the indices
// alone, so a mesh that only moves or deforms is checked once.
std::uint64_t fingerprint(std::span<const glm::uvec3> triangles)
{
    std::uint64_t h = 1469598103934665603ull ^ triangles.size();
    for (const glm::uvec3& t : triangles)
        for (int k = 0; k < 3; ++k) h = (h ^ t[k]) * 1099511628211ull;
    return h;
}

double signed_volume(const PosedMesh& mesh)
{
    double volume = 0.0;
    for (const glm::uvec3& t : mesh.triangles.span())
        volume += glm::dot(mesh.world[t.x], glm::cross(mesh.world[t.y], mesh.world[t.z])) / 6.0;
    return volume;
}

// Adds one view's gradient samples to the objects' gradients: each a pixel
// centre where a triangle of one object crosses the ray inside the other,
// worth the pixel's area, signed by the triangle's facing along the view,
// and shared among its corners by the centre's barycentric weights.
void add_samples(const ViewVolume& v, int axis, const VolumeObject (&objects)[2],
                 std::vector<glm::dvec3> (&gradient)[2])
{
    const View& view = v.view;
    const double area = view.pixel * view.pixel;
    for (const glm::uvec2& s : v.samples) {
        const int o = (s.y & kObjectBit) ? 1 : 0;
        const glm::uvec3 t = objects[o].triangles[s.y & ~kObjectBit];
        glm::dvec2 p[3];
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 local = objects[o].world[t[k]] - view.origin;
            p[k] = glm::dvec2(glm::dot(local, view.basis.u), glm::dot(local, view.basis.v)) / view.pixel;
        }
        const glm::dvec2 centre(double(s.x % std::uint32_t(view.width)) + 0.5,
                                double(s.x / std::uint32_t(view.width)) + 0.5);
        const auto cross = [](glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; };
        const double doubled = cross(p[1] - p[0], p[2] - p[0]);
        if (doubled == 0.0) continue;
        double weight[3];
        double total = 0.0;
        for (int k = 0; k < 3; ++k) {
            weight[k] = std::max(0.0, cross(p[(k + 1) % 3] - centre, p[(k + 2) % 3] - centre) / doubled);
            total += weight[k];
        }
        if (!(total > 0.0)) continue;
        const double signed_area = doubled > 0.0 ? area : -area;
        for (int k = 0; k < 3; ++k) gradient[o][t[k]][axis] += signed_area * weight[k] / total;
    }
}

}  // namespace

VolumeResult intersection_volume(VolumePass& pass, const VolumeMesh& mesh_a, const VolumeMesh& mesh_b,
                                 const VolumeOptions& options, ClosedMeshes& closed, Clock::time_point start)
{
    VolumeResult result;
    VolumeStats& stats = result.stats;
    for (const VolumeMesh* mesh : {&mesh_a, &mesh_b}) {
        const std::uint64_t key = fingerprint(mesh->posed.triangles.span());
        if (std::find(closed.checked.begin(), closed.checked.end(), key) == closed.checked.end()) {
            check_closed(MeshArrays(PositionArray(mesh->posed.world), TriangleArray(mesh->posed.triangles.span())),
                         mesh->name);
            closed.checked.push_back(key);
            if (closed.checked.size() > ClosedMeshes::kMost) closed.checked.erase(closed.checked.begin());
        }
        check_encloses(signed_volume(mesh->posed), mesh->name);
    }
    const PosedMesh &a = mesh_a.posed, &b = mesh_b.posed;
    const Pose &pose_a = mesh_a.pose, &pose_b = mesh_b.pose;
    if (options.gradient) {
        result.gradient_a.assign(a.world.size(), glm::dvec3(0.0));
        result.gradient_b.assign(b.world.size(), glm::dvec3(0.0));
    }
    const auto finish = [&] {
        const glm::dvec3 about_a = options.about_a.value_or(glm::dvec3(pose_a[3]));
        const glm::dvec3 about_b = options.about_b.value_or(glm::dvec3(pose_b[3]));
        if (options.gradient) {
            result.wrench_a = wrench_of(result.gradient_a, a.world, about_a);
            result.wrench_b = wrench_of(result.gradient_b, b.world, about_b);
        }
        stats.total_ms = ms_since(start);
        return result;
    };

    const std::optional<Aabb> roi = overlap(a.box, b.box);
    if (!roi) {
        stats.setup_ms = ms_since(start);
        return finish();
    }
    result.roi = BoundingBox{roi->lo, roi->hi};
    const glm::dvec3 extent = roi->extent();
    // Touching boxes: the intersection lies in a plane, a line or a point.
    if (!(extent.x > 0.0 && extent.y > 0.0 && extent.z > 0.0)) {
        stats.setup_ms = ms_since(start);
        return finish();
    }
    stats.setup_ms = ms_since(start);

    const VolumeObject objects[2] = {{a.world, a.triangles.span()}, {b.world, b.triangles.span()}};
    const double roi_volume = extent.x * extent.y * extent.z;
    const double max_bytes = double(options.max_memory_mib) * 1024.0 * 1024.0;
    VolumeReport report;
    for (int resolution = options.resolution;; resolution = std::min(2 * resolution, options.max_resolution)) {
        const auto gpu_start = Clock::now();
        report = pass.run(objects[0], a.box, objects[1], b.box, *roi, resolution, options.gradient, max_bytes);
        stats.gpu_wall_ms += ms_since(gpu_start);
        ++stats.rounds;
        stats.resolution = resolution;
        double lower = 0.0, upper = roi_volume, estimate = 0.0;
        for (const ViewVolume& v : report.views) {
            lower = std::max(lower, v.lower);
            upper = std::min(upper, v.upper);
            estimate += v.estimate / double(report.views.size());
        }
        if (lower > upper) {
            // Every view's bracket holds the volume, so they must meet.
            log(LogLevel::Warning, "internal error: the views' volume brackets do not meet (" + number(lower) + " > " +
                                       number(upper) + "): their union is given");
            lower = upper = estimate;
            for (const ViewVolume& v : report.views) {
                lower = std::min(lower, v.lower);
                upper = std::max(upper, v.upper);
            }
        }
        result.lower = lower;
        result.upper = upper;
        result.volume = std::clamp(estimate, lower, upper);
        const double width = upper - lower;
        stats.precision_met = options.precision == 0.0 || width <= options.precision * result.volume || width == 0.0;
        if (stats.precision_met || resolution >= options.max_resolution) break;
    }
    stats.views = static_cast<int>(report.views.size());
    stats.triangles_rendered = report.triangles;
    stats.fragments = report.fragments;
    stats.max_depth_complexity = report.max_depth_complexity;
    stats.deep_pixels = report.deep_pixels;
    stats.lost_pixels = report.lost_pixels;
    stats.unsettled_pixels = report.unsettled_pixels;
    stats.covered_pixels = report.covered_pixels;
    if (stats.lost_pixels > 0)
        log(LogLevel::Warning, std::to_string(stats.lost_pixels) +
                                   " pixels lost fragments to max_memory_mib: the volume's bracket is widened there");

    if (options.gradient) {
        const auto gradient_start = Clock::now();
        std::vector<glm::dvec3> gradient[2] = {std::move(result.gradient_a), std::move(result.gradient_b)};
        for (const ViewVolume& v : report.views) {
            stats.boundary_samples += v.samples.size();
            add_samples(v, v.axis, objects, gradient);
        }
        result.gradient_a = std::move(gradient[0]);
        result.gradient_b = std::move(gradient[1]);
        stats.gradient_ms = ms_since(gradient_start);
    }
    return finish();
}

}  // namespace abcd::detail
