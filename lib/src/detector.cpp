// Queries of two posed meshes, or one against itself, and the options they
// take; the stages are the pipeline's (pipeline.cpp).
#include "abcd/detector.hpp"

#include <chrono>
#include <string>
#include <utility>

#include "abcd/error.hpp"
#include "gl/context_binding.hpp"
#include "gl/gl_state.hpp"
#include "pipeline/pipeline.hpp"
#include "volume/volume.hpp"

namespace abcd {

namespace {

// What a query of two posed meshes checks before any work, by the names
// its errors give them.
void check_pair(const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b)
{
    validate(a, "a");
    validate(b, "b");
    detail::check_pose(pose_a, "mesh a");
    detail::check_pose(pose_b, "mesh b");
}

}  // namespace

struct Detector::Impl {
    detail::ContextBinding context;
    detail::Pipeline pipeline;
    // Built on the first volume query: pair queries never pay for it.
    std::unique_ptr<detail::VolumePass> volume;
    detail::ClosedMeshes closed;

    explicit Impl(detail::ContextBinding binding) : context(std::move(binding)) {}
};

Detector::Detector(const Context& context)
{
    detail::ContextBinding binding(context, "Detector");
    const detail::CallerStateGuard caller_state(binding);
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
    const detail::CallerStateGuard caller_state(impl_->context);
    options.validate();
    check_pair(a, pose_a, b, pose_b);
    const detail::PosedMesh posed_a(a, pose_a, "mesh a"), posed_b(b, pose_b, "mesh b");
    detail::Query query = detail::Query::between(posed_a, posed_b);
    query.bytes_copied = posed_a.bytes_copied() + posed_b.bytes_copied();
    return std::move(impl_->pipeline.run({&query, 1}, options, {start}).results.front());
}

Result Detector::collide_self(const MeshArrays& mesh, const Pose& pose, const Options& options)
{
    const auto start = std::chrono::steady_clock::now();
    impl_->context.require_current("Detector::collide_self");
    const detail::CallerStateGuard caller_state(impl_->context);
    options.validate();
    validate(mesh, "mesh");
    detail::check_pose(pose, "mesh");
    const detail::PosedMesh posed(mesh, pose, "mesh");
    detail::Query query = detail::Query::self_of(posed);
    query.bytes_copied = posed.bytes_copied();
    return std::move(impl_->pipeline.run({&query, 1}, options, {start}).results.front());
}

VolumeResult Detector::intersection_volume(const MeshArrays& a, const Pose& pose_a, const MeshArrays& b,
                                           const Pose& pose_b, const VolumeOptions& options)
{
    const auto start = std::chrono::steady_clock::now();
    impl_->context.require_current("Detector::intersection_volume");
    const detail::CallerStateGuard caller_state(impl_->context);
    options.validate();
    check_pair(a, pose_a, b, pose_b);
    const detail::PosedMesh posed_a(a, pose_a, "mesh a"), posed_b(b, pose_b, "mesh b");
    if (!impl_->volume) impl_->volume = std::make_unique<detail::VolumePass>();
    return detail::intersection_volume(*impl_->volume, {posed_a, pose_a, "a"}, {posed_b, pose_b, "b"}, options,
                                       impl_->closed, start);
}

}  // namespace abcd
