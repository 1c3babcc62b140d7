// abcd: what a query found, handed as lines and triangles to the caller's
// own renderer (as Bullet's btIDebugDraw): the colliding triangles, their
// intersection segments and normals, the region of interest and the views
// the A-buffer rendered it in.
#pragma once
#include "abcd/export.hpp"

#include <glm/vec3.hpp>

#include "abcd/mesh.hpp"
#include "abcd/pose.hpp"
#include "abcd/result.hpp"

namespace abcd {

/// Receives what debug_draw draws, in world coordinates. Colours are RGB in
/// [0, 1] (abcd::palette's, where picture.hpp is included).
class ABCD_API DebugDraw {
public:
    virtual ~DebugDraw() = default;
    virtual void line(const glm::dvec3& from, const glm::dvec3& to, const glm::vec3& colour) = 0;
    virtual void triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::vec3& colour) = 0;
};

/// What debug_draw hands out. Defaults: the colliding triangles, the
/// segments and the ROI; normals and cells on request.
struct DebugDrawOptions {
    bool triangles = true;  ///< each colliding triangle once, filled, in its mesh's highlight colour
    bool segments = true;   ///< each pair's intersection segment, a line (a point: a line of length 0)
    /// Each pair's two unit normals (Result::normals, from Options::normals;
    /// else computed from the triangles), a line from the triangle's centroid.
    bool normals = false;
    double normal_length = 0.0;  ///< world units; 0: a tenth of the ROI's diagonal
    bool roi = true;             ///< the region of interest's 12 edges
    /// Each view's cell (Result::cells): the 12 edges of its view volume and
    /// its pixel grid on the near face, a line between every two pixel
    /// columns and rows, at most `max_grid_lines` a view (the grid is then
    /// drawn every k-th line).
    bool cells = false;
    int max_grid_lines = 256;
};

/// Draws `result`, a Detector::collide of `a` posed by `pose_a` and `b` by
/// `pose_b`, into `out`. Throws abcd::InputError where a pair names a
/// triangle the meshes lack (a result of other meshes) or a mesh is invalid.
ABCD_API void debug_draw(DebugDraw& out, const MeshArrays& a, const Pose& pose_a, const MeshArrays& b,
                         const Pose& pose_b, const Result& result, const DebugDrawOptions& options = {});

/// The same for a Detector::collide_self of `mesh`: both triangles of each
/// pair in A's highlight.
ABCD_API void debug_draw_self(DebugDraw& out, const MeshArrays& mesh, const Pose& pose, const Result& result,
                              const DebugDrawOptions& options = {});

}  // namespace abcd
