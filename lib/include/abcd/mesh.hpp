// abcd: triangle meshes (positions + indices), owned or viewed, and loading.
#pragma once
#include "abcd/export.hpp"

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace abcd {

/// The accepted range of world coordinates: every vertex, after its pose,
/// lies within +-kMaxCoordinate on each axis, or the query is refused
/// (abcd::Error naming the object and the vertex). Within it every step is
/// finite: the narrow phase's products of coordinate differences stay far
/// inside doubles, and the GPU works in pixels of each ROI, whatever its size
/// (docs/robustness.md).
inline constexpr double kMaxCoordinate = 1e18;

/// A triangle mesh the caller owns: the detector reads it, never keeps it.
/// Triangle i is `triangles[i]`; pairs in results name triangles by this index.
struct MeshView {
    std::span<const glm::vec3> positions;
    std::span<const glm::uvec3> triangles;
};

/// A triangle mesh that owns its arrays (what `load_mesh` returns).
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::uvec3> triangles;

    MeshView view() const { return {positions, triangles}; }
    operator MeshView() const { return view(); }
};

/// Checks what the pipeline relies on and throws abcd::Error naming `name`
/// and the first offending element otherwise: at least one triangle, every
/// index below positions.size(), every position finite, and at least one
/// triangle of non-zero area. Degenerate triangles among good ones are kept
/// (they keep their index and simply never collide as a surface).
ABCD_API void validate(MeshView mesh, std::string_view name);

/// What `load_mesh` had to change or leave out; nothing is dropped silently.
struct LoadReport {
    std::size_t meshes = 0;               ///< meshes in the file, concatenated in file order
    std::size_t polygons_split = 0;       ///< faces with more than 3 corners, split into triangles
    std::size_t points_and_lines = 0;     ///< point and line primitives, which hold no surface
    std::size_t degenerate_triangles = 0; ///< zero-area triangles, kept with their index
};

/// Loads every triangle of a mesh file that assimp reads (OBJ, PLY, STL, OFF,
/// ...). Face order is kept: for a file of triangles only, triangle i is the
/// i-th face of the file (several meshes: concatenated in file order); a
/// polygon becomes consecutive triangles in its place. Vertices at identical
/// positions (bit for bit, with +0 == -0) are merged so that adjacency
/// (self-collision) is visible; positions are numbered in order of first use
/// and vertices of no triangle are left out. Each mesh is placed by the global
/// transform of the first scene node that references it (identity for OBJ,
/// PLY, STL, OFF). Throws abcd::Error for an unreadable or malformed file, or
/// one that holds no triangle; the result passes `validate`. `report` is
/// written only on success. See docs/meshes.md.
ABCD_API Mesh load_mesh(const std::filesystem::path& path, LoadReport* report = nullptr);

} // namespace abcd
