// Queries of two posed meshes, or one against itself, and the options they
// take; the stages are the pipeline's (pipeline.cpp).
#include "abcd/detector.hpp"

#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include "abcd/error.hpp"
#include "context_binding.hpp"
#include "gl_state.hpp"
#include "pipeline.hpp"

namespace abcd {

void Options::validate() const
{
    if (resolution < 0 || resolution > 4096)
        throw InputError("option resolution=" + std::to_string(resolution) + " is outside 0..4096");
    if (resolution == 0 && !(std::isfinite(edge_pixels) && edge_pixels > 0.0))
        throw InputError("option edge_pixels=" + detail::number(edge_pixels) + " must be positive");
    if (resolution == 0 && pixel_budget < 256)
        throw InputError("option pixel_budget=" + std::to_string(pixel_budget) + " must be at least 256 (16 x 16)");
    if (eps && !(std::isfinite(*eps) && *eps >= 0.0))
        throw InputError("option eps=" + detail::number(*eps) + " must be finite and not negative");
    if (max_passes < 1) throw InputError("option max_passes=" + std::to_string(max_passes) + " must be at least 1");
    if (max_queries < 1 || max_queries > 10000000)
        throw InputError("option max_queries=" + std::to_string(max_queries) + " is outside 1..10000000");
    if (max_memory_mib < 1)
        throw InputError("option max_memory_mib=" + std::to_string(max_memory_mib) + " must be at least 1");
    if (axis != Axis::Auto && axis != Axis::X && axis != Axis::Y && axis != Axis::Z && axis != Axis::Skew)
        throw InputError("option axis has an unknown value");
    if (mode != Mode::Fast && mode != Mode::Conservative) throw InputError("option mode has an unknown value");
    if (abuffer != ABufferKind::Stencil && abuffer != ABufferKind::Lists)
        throw InputError("option abuffer has an unknown value");
    if (reduction != Reduction::TransformFeedback && reduction != Reduction::Compute)
        throw InputError("option reduction has an unknown value");
    if (views != 1 && views != 3) throw InputError("option views=" + std::to_string(views) + " must be 1 or 3");
    if (pixel_size && !(std::isfinite(*pixel_size) && *pixel_size > 0.0))
        throw InputError("option pixel_size=" + detail::number(*pixel_size) + " must be finite and positive");
    if (abuffer_side < 16 || abuffer_side > 4096)
        throw InputError("option abuffer_side=" + std::to_string(abuffer_side) + " is outside 16..4096");
}

struct Detector::Impl {
    detail::ContextBinding context;
    detail::Pipeline pipeline;

    explicit Impl(detail::ContextBinding binding) : context(std::move(binding)) {}
};

Detector::Detector(const Context& context)
{
    detail::ContextBinding binding(context, "Detector");
    const detail::GlStateGuard gl_state;
    impl_ = std::make_unique<Impl>(std::move(binding));
}
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;
Detector::~Detector()
{
    // Destroyed after its context, or on another thread: the GL objects are
    // the context's to free (or already gone), not the current one's.
    if (impl_ && !impl_->context.current()) {
        const detail::OrphanedObjects orphaned;
        impl_.reset();
    }
}

int Detector::samples() const { return impl_->pipeline.samples(); }

Result Detector::collide(const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b,
                         const Options& options)
{
    const auto start = std::chrono::steady_clock::now();
    impl_->context.require_current("Detector::collide");
    const detail::GlStateGuard gl_state;
    options.validate();
    validate(a, "a");
    validate(b, "b");
    detail::check_pose(pose_a, "mesh a");
    detail::check_pose(pose_b, "mesh b");
    const auto world_a = detail::to_world(a.positions, pose_a, "mesh a");
    const auto world_b = detail::to_world(b.positions, pose_b, "mesh b");
    const detail::PackedTriangles triangles_a(a.triangles), triangles_b(b.triangles);
    const detail::Task task{triangles_a.span(), world_a, triangles_b.span(), world_b, false};
    Result result = std::move(impl_->pipeline.run({&task, 1}, options).results.front());
    result.stats.bytes_copied = (world_a.size() + world_b.size()) * sizeof(glm::dvec3) +
                                triangles_a.bytes_copied() + triangles_b.bytes_copied();
    result.stats.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

Result Detector::collide_self(const MeshArrays& mesh, const Pose& pose, const Options& options)
{
    const auto start = std::chrono::steady_clock::now();
    impl_->context.require_current("Detector::collide_self");
    const detail::GlStateGuard gl_state;
    options.validate();
    validate(mesh, "mesh");
    detail::check_pose(pose, "mesh");
    const auto world = detail::to_world(mesh.positions, pose, "mesh");
    const detail::PackedTriangles triangles(mesh.triangles);
    const detail::Task task{triangles.span(), world, triangles.span(), world, true};
    Result result = std::move(impl_->pipeline.run({&task, 1}, options).results.front());
    result.stats.bytes_copied = world.size() * sizeof(glm::dvec3) + triangles.bytes_copied();
    result.stats.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

} // namespace abcd
