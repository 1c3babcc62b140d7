// Checks of text mesh files for what assimp 5.2 misreads or repairs without
// an error (docs/meshes.md, "What abcd checks on top of assimp"). Each reads
// the file's text once, beside assimp's own parse.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "abcd/mesh.hpp"  // kMaxCoordinate
#include "abcd/mesh_file.hpp"

namespace abcd::detail {

/// OBJ: every `v` line's x, y, z (and w) read with strtod must be a number,
/// finite, within kMaxCoordinate (after the division by w) and equal, to
/// float precision, to what assimp's fast_atof makes of it (which reads a
/// number of more than 20 integer digits as 0). Returns "line N: ..." for the
/// first that is not.
std::optional<std::string> obj_problem(std::string_view text);

/// ASCII PLY (any other PLY: nothing): every element line must hold the
/// numbers its header declares, a list as many entries as its count says,
/// and there must be as many lines as the header declares.
std::optional<std::string> ply_problem(std::string_view text);

/// OFF: every corner of a face (a line after the header's vertex lines, with
/// 1..9 corners: assimp skips the others, which load_mesh notices by their
/// count) must be an index 0..vertices - 1 of the header's vertex count;
/// assimp reads a negative index as 0 and clamps a large one to the last
/// vertex. Follows assimp's OFF reader in finding the lines.
std::optional<std::string> off_problem(std::string_view text);

}  // namespace abcd::detail
