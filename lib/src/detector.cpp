// The pipeline for two posed meshes, or one against itself: broad phase,
// surface buffering, PCS reduction, narrow phase, each stage in its own file.
#include "abcd/detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "abuffer.hpp"
#include "broadphase.hpp"
#include "gl.hpp"
#include "narrowphase.hpp"
#include "pcs.hpp"

namespace abcd {

void Options::validate() const
{
    if (resolution < 0 || resolution > 4096)
        throw Error("option resolution=" + std::to_string(resolution) + " is outside 0..4096");
    if (resolution == 0 && !(std::isfinite(edge_pixels) && edge_pixels > 0.0))
        throw Error("option edge_pixels=" + std::to_string(edge_pixels) + " must be positive");
    if (resolution == 0 && pixel_budget < 256)
        throw Error("option pixel_budget=" + std::to_string(pixel_budget) + " must be at least 256 (16 x 16)");
    if (eps && !(std::isfinite(*eps) && *eps >= 0.0))
        throw Error("option eps=" + std::to_string(*eps) + " must be finite and not negative");
    if (max_passes < 1) throw Error("option max_passes=" + std::to_string(max_passes) + " must be at least 1");
    if (max_memory_mib < 1)
        throw Error("option max_memory_mib=" + std::to_string(max_memory_mib) + " must be at least 1");
    if (axis != Axis::Auto && axis != Axis::X && axis != Axis::Y && axis != Axis::Z)
        throw Error("option axis has an unknown value");
    if (mode != Mode::Fast && mode != Mode::Conservative) throw Error("option mode has an unknown value");
    if (views != 1 && views != 3) throw Error("option views=" + std::to_string(views) + " must be 1 or 3");
}

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void check_pose(const Pose& pose, const char* name)
{
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(pose[c][r]))
                throw Error(std::string("pose of mesh ") + name + " is not finite");
    if (pose[0][3] != 0.0 || pose[1][3] != 0.0 || pose[2][3] != 0.0 || pose[3][3] != 1.0)
        throw Error(std::string("pose of mesh ") + name + " is not affine (projective last row)");
}

// The pass bound, lowered so that the layers fit max_memory_mib.
int passes_within(const Options& options, const detail::View& view, int samples)
{
    const double layer = double(view.width) * view.height * samples * detail::kSampleBytes;
    const int fit = static_cast<int>(double(options.max_memory_mib) * 1024 * 1024 / layer);
    return std::max(1, std::min(options.max_passes, fit));
}

// Resolution 0: the cell side at which the median longest edge of the
// triangles touching `roi` spans options.edge_pixels pixels, within the budget.
int resolution_for(const Options& options, const detail::Aabb& roi, MeshView a,
                   std::span<const glm::dvec3> world_a, MeshView b, std::span<const glm::dvec3> world_b)
{
    std::vector<double> edges;
    auto collect = [&](MeshView mesh, std::span<const glm::dvec3> world) {
        for (const auto& t : mesh.triangles) {
            const glm::dvec3 &p = world[t[0]], &q = world[t[1]], &r = world[t[2]];
            const glm::dvec3 lo = glm::min(p, glm::min(q, r)), hi = glm::max(p, glm::max(q, r));
            if (detail::overlap(roi, {lo, hi}))
                edges.push_back(std::max({glm::length(q - p), glm::length(r - q), glm::length(p - r)}));
        }
    };
    collect(a, world_a);
    collect(b, world_b);
    const int most = static_cast<int>(std::sqrt(static_cast<double>(options.pixel_budget)));
    if (edges.empty()) return most;
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    const double median = edges[edges.size() / 2];
    const glm::dvec3 extent = roi.extent();
    const double longest = std::max({extent.x, extent.y, extent.z});
    if (median <= 0.0) return most;
    return std::clamp(static_cast<int>(std::ceil(options.edge_pixels * longest / median)), 16, std::min(most, 4096));
}

std::vector<glm::dvec3> to_world(MeshView mesh, const Pose& pose)
{
    std::vector<glm::dvec3> world(mesh.positions.size());
    for (std::size_t i = 0; i < world.size(); ++i)
        world[i] = glm::dvec3(pose * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
    return world;
}

} // namespace

struct Detector::Impl {
    detail::ABuffer abuffer;
    detail::PcsReducer reducer;
    detail::Query timestamps[3];
    std::vector<detail::SurfaceVertex> vertices;
    std::vector<glm::uvec2> pcs;

    Impl()
    {
        for (auto& query : timestamps) query = detail::make_query(GL_TIMESTAMP);
    }

    /// The pipeline for a against b, or for a against itself when `self`.
    Result run(MeshView a, std::span<const glm::dvec3> world_a, MeshView b, std::span<const glm::dvec3> world_b,
               bool self, const Options& options, Clock::time_point start);
};

Detector::Detector(const Context&) : impl_(std::make_unique<Impl>()) {}
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;
Detector::~Detector() = default;

int Detector::samples() const { return impl_->abuffer.samples(); }

Result Detector::collide(MeshView a, const Pose& pose_a, MeshView b, const Pose& pose_b,
                         const Options& options)
{
    const auto start = Clock::now();
    options.validate();
    validate(a, "a");
    validate(b, "b");
    check_pose(pose_a, "a");
    check_pose(pose_b, "b");
    const auto world_a = to_world(a, pose_a);
    const auto world_b = to_world(b, pose_b);
    return impl_->run(a, world_a, b, world_b, false, options, start);
}

Result Detector::collide_self(MeshView mesh, const Pose& pose, const Options& options)
{
    const auto start = Clock::now();
    options.validate();
    validate(mesh, "mesh");
    check_pose(pose, "mesh");
    const auto world = to_world(mesh, pose);
    return impl_->run(mesh, world, mesh, world, true, options, start);
}

Result Detector::Impl::run(MeshView a, std::span<const glm::dvec3> world_a, MeshView b,
                           std::span<const glm::dvec3> world_b, bool self, const Options& options,
                           Clock::time_point start)
{
    Result result;
    Stats& stats = result.stats;
    stats.samples = abuffer.samples();

    // Broad phase: the ROI is where the world boxes overlap (for
    // self-collision, the object's own box).
    const auto roi0 = detail::overlap(detail::bounds(world_a), detail::bounds(world_b));
    stats.broadphase_ms = ms_since(start);
    if (!roi0) {
        stats.total_ms = ms_since(start);
        return result;
    }
    const int resolution = options.resolution > 0
                               ? options.resolution
                               : resolution_for(options, *roi0, a, world_a, b, world_b);
    stats.resolution = resolution;
    const glm::dvec3 extent0 = roi0->extent();
    const double pixel0 = std::max({extent0.x, extent0.y, extent0.z}) / resolution;
    const bool conservative = options.mode == Mode::Conservative;
    const double eps = options.eps.value_or(conservative ? 1e-4 * pixel0 * resolution : pixel0);
    // Where two triangles meet lies in both boxes, so roi0 holds every
    // intersection; a pixel's margin keeps fragments whose interval reaches
    // just past its sides. Not eps: a large eps would coarsen the pixels.
    const detail::Aabb roi = roi0->grown(pixel0);
    stats.eps = eps;

    pcs.clear();
    const Axis one[] = {options.axis};
    const Axis three[] = {Axis::X, Axis::Y, Axis::Z};
    const std::span<const Axis> axes = options.views == 3 ? std::span<const Axis>(three) : std::span<const Axis>(one);
    for (const Axis axis : axes) {
        const auto view_start = Clock::now();
        const detail::View view = detail::make_view(roi, resolution, axis);
        vertices.clear();
        const std::size_t in_a = detail::append_surface(world_a, a.triangles, roi, view, 0, vertices);
        const std::size_t in_b =
            self ? in_a : detail::append_surface(world_b, b.triangles, roi, view, detail::kObjectBit, vertices);
        stats.broadphase_ms += ms_since(view_start);
        // No triangle of one mesh reaches into the ROI: nothing can collide.
        if (in_a == 0 || in_b == 0 || (self && in_a < 2)) break;
        if (stats.views++ == 0) {
            stats.triangles_rendered = self ? in_a : in_a + in_b;
            stats.width = view.width;
            stats.height = view.height;
            stats.axis = view.axis;
            stats.pixel_size = view.pixel;
        }

        // Surface buffering and PCS reduction on the GPU, timed by timestamps.
        const auto gpu_start = Clock::now();
        glQueryCounter(timestamps[0].id(), GL_TIMESTAMP);
        const auto surface =
            abuffer.render(view, vertices, options.slope_aware, passes_within(options, view, abuffer.samples()),
                           conservative);
        glQueryCounter(timestamps[1].id(), GL_TIMESTAMP);
        stats.passes += surface.passes;
        stats.fragments += surface.fragments;
        stats.fragments_captured += surface.captured;
        stats.max_depth_complexity = std::max(stats.max_depth_complexity, surface.max_count);
        stats.overflowed_pixels += surface.overflowed_pixels;
        if (surface.overflowed_pixels > 0)
            log(LogLevel::Warning, std::to_string(surface.overflowed_pixels) + " pixels hold more than " +
                                       std::to_string(abuffer.capacity()) +
                                       " fragments (max_passes or max_memory_mib reached): some PCSs may be missed");

        const auto reduction = reducer.reduce(abuffer, surface.max_count, static_cast<float>(eps), pcs,
                                              self ? a.triangles : std::span<const glm::uvec3>{});
        glQueryCounter(timestamps[2].id(), GL_TIMESTAMP);
        stats.pcs += reduction.pcs;
        stats.feedback_regrows += reduction.regrows;
        GLuint64 t[3] = {0, 0, 0};
        for (int i = 0; i < 3; ++i) glGetQueryObjectui64v(timestamps[i].id(), GL_QUERY_RESULT, &t[i]);
        stats.gpu_surface_ms += static_cast<double>(t[1] - t[0]) * 1e-6;
        stats.gpu_pcs_ms += static_cast<double>(t[2] - t[1]) * 1e-6;
        stats.gpu_wall_ms += ms_since(gpu_start);
    }

    const auto narrow_start = Clock::now();
    stats.pcs_unique = detail::narrow_phase(pcs, world_a, a.triangles, world_b, b.triangles, result);
    stats.collisions = result.pairs.size();
    stats.narrowphase_ms = ms_since(narrow_start);
    stats.total_ms = ms_since(start);
    return result;
}

} // namespace abcd
