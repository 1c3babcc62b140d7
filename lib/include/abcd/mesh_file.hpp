// Mesh files: abcd::load_mesh reads what assimp reads. Part of abcd::io
// (docs/meshes.md); the core library takes meshes as arrays (abcd/mesh.hpp).
#pragma once

#include "abcd/export.hpp"

#include <cstddef>
#include <filesystem>

#include "abcd/mesh.hpp"

namespace abcd {

/// What `load_mesh` had to change or leave out; nothing is dropped silently.
struct LoadReport {
    std::size_t meshes = 0;                ///< meshes in the file, concatenated in file order
    std::size_t polygons_split = 0;        ///< faces with more than 3 corners, split into triangles
    std::size_t points_and_lines = 0;      ///< point and line primitives, which hold no surface
    std::size_t degenerate_triangles = 0;  ///< zero-area triangles, kept with their index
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

}  // namespace abcd
