// abcd: collision queries between two posed meshes.
#pragma once
#include "abcd/export.hpp"

#include <memory>

#include "abcd/context.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/options.hpp"
#include "abcd/pose.hpp"
#include "abcd/result.hpp"
#include "abcd/volume.hpp"

namespace abcd {

/// Runs the pipeline (broad phase, A-buffer, PCS reduction, narrow phase) on
/// a context. Keeps its GL objects between calls and grows them on demand.
/// Thread safety: a Detector belongs to its Context, which must be current on
/// the calling thread for the constructor and every query; a query where it
/// is not, or after the Context was destroyed, throws abcd::Error (nothing is
/// computed). One thread at a time per Detector; detectors on different
/// contexts run on different threads at once (one context per thread).
class ABCD_API Detector {
public:
    /// Checks the GL limits the PCS reduction needs. The A-buffer of the kind
    /// a query asks for (Options::abuffer) is built on the first such query,
    /// its shaders compiled then. Throws abcd::Error if a shader fails (the
    /// log names the file) or a limit is not met; from a query, where the
    /// GL lacks what its A-buffer kind needs.
    explicit Detector(const Context& context);
    Detector(Detector&&) noexcept;
    Detector& operator=(Detector&&) noexcept;
    ~Detector();

    /// Colliding triangle pairs of `a` posed by `pose_a` against `b` posed by
    /// `pose_b`. Throws abcd::Error for an invalid mesh or option (nothing is
    /// computed then). Pairs in the result intersect exactly; pairs may be
    /// missed where the A-buffer does not see them (resolution, view axis).
    /// The meshes are a Mesh, a MeshView or caller memory of any layout
    /// (MeshArrays: floats or doubles, 16- or 32-bit indices, strides),
    /// read in place; MeshArrays says what a query copies.
    Result collide(const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b,
                   const Options& options = {});

    /// Self-collision: the intersecting pairs (a < b) of triangles of `mesh`
    /// that share no vertex index. Triangles that share a vertex (or an edge)
    /// touch by construction and are left out, as every self-collision method
    /// must: weld the mesh (load_mesh does) so that neighbours share indices.
    /// The ROI is the mesh's whole box; the same options and stats apply.
    Result collide_self(const MeshArrays& mesh, const Pose& pose, const Options& options = {});

    /// The volume of `a` posed by `pose_a` intersected with `b` posed by
    /// `pose_b`, a bracket [lower, upper] that holds the exact volume, and
    /// the volume's gradient at every vertex of both (docs/volume.md). Both
    /// meshes must be closed and consistently oriented: validate_closed()'s
    /// abcd::InputError otherwise, naming the mesh and an edge. Three axis
    /// views of the ROI in conservative fragment lists, built on the first
    /// call.
    VolumeResult intersection_volume(const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b,
                                     const VolumeOptions& options = {});

    /// K: fragments per pixel per pass (GL_MAX_INTEGER_SAMPLES, at most 8).
    int samples() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace abcd
