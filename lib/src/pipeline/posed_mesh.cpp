#include "pipeline/posed_mesh.hpp"

#include <cmath>

#include "abcd/error.hpp"
#include "message.hpp"

namespace abcd::detail {

void check_pose(const Pose& pose, const std::string& name)
{
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(pose[c][r])) throw InputError("pose of " + name + " is not finite");
    if (pose[0][3] != 0.0 || pose[1][3] != 0.0 || pose[2][3] != 0.0 || pose[3][3] != 1.0)
        throw InputError("pose of " + name + " is not affine (projective last row)");
}

std::vector<glm::dvec3> to_world(const PositionArray& positions, const Pose& pose, const std::string& name)
{
    std::vector<glm::dvec3> world(positions.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
        world[i] = glm::dvec3(pose * glm::dvec4(positions[i], 1.0));
        const glm::dvec3& p = world[i];
        // A finite pose can still overflow a position, and past the range the
        // ROI's extents, squared in the narrow phase, leave doubles.
        if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate))
            throw InputError(name + ": vertex " + std::to_string(i) + " is at (" + number(p.x) + ", " + number(p.y) +
                             ", " + number(p.z) + ") after its pose; abcd accepts coordinates within +-1e18");
    }
    return world;
}

PackedTriangles::PackedTriangles(const TriangleArray& triangles) : view_(triangles.packed())
{
    if (!view_.empty() || triangles.size() == 0) return;
    copy_.resize(triangles.size());
    for (std::size_t i = 0; i < copy_.size(); ++i) copy_[i] = triangles[i];
    view_ = copy_;
}

PosedMesh::PosedMesh(const MeshArrays& mesh, const Pose& pose, const std::string& name)
    : world(to_world(mesh.positions, pose, name)), triangles(mesh.triangles), box(bounds(world))
{}

}  // namespace abcd::detail
