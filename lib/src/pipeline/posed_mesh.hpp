// A mesh as the stages read it: its positions posed into the world, in
// doubles, its triangles as packed 32-bit indices, and its world box.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/mesh.hpp"
#include "abcd/pose.hpp"
#include "pipeline/broadphase.hpp"

namespace abcd::detail {

/// Throws abcd::InputError unless `pose` is finite and affine.
void check_pose(const Pose& pose, const std::string& name);

/// The mesh's positions posed, in doubles. Throws abcd::InputError naming
/// `name` and the vertex if one lies outside +-kMaxCoordinate.
std::vector<glm::dvec3> to_world(const PositionArray& positions, const Pose& pose, const std::string& name);

/// A mesh's triangles as packed 32-bit indices: the caller's array itself
/// when it is stored so, else one copy.
class PackedTriangles {
public:
    explicit PackedTriangles(const TriangleArray& triangles);
    std::span<const glm::uvec3> span() const { return view_; }
    std::size_t bytes_copied() const { return copy_.size() * sizeof(glm::uvec3); }

private:
    std::vector<glm::uvec3> copy_;
    std::span<const glm::uvec3> view_;
};

/// One mesh posed for one query or World frame. The narrow phase needs the
/// posed positions, so they are made once here and read by every stage.
struct PosedMesh {
    std::vector<glm::dvec3> world;
    PackedTriangles triangles;
    Aabb box;

    /// `name` is what error messages call the mesh ("mesh a", "object 3").
    PosedMesh(const MeshArrays& mesh, const Pose& pose, const std::string& name);

    /// Stats::bytes_copied: what was made from the caller's arrays.
    std::uint64_t bytes_copied() const { return world.size() * sizeof(glm::dvec3) + triangles.bytes_copied(); }
};

}  // namespace abcd::detail
