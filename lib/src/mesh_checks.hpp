// The halves of validate_closed() that the volume query runs apart: the
// index check once per index array (its result is cached), the signed
// volume's sign on every posed mesh (a mirroring pose turns it inside out).
#pragma once

#include <string_view>

#include "abcd/mesh.hpp"

namespace abcd::detail {

/// Throws abcd::InputError naming `name` unless every edge is in exactly
/// two triangles that run it in opposite directions (validate_closed()'s
/// message).
void check_closed(const MeshArrays& mesh, std::string_view name);

/// Throws abcd::InputError naming `name` unless the signed volume
/// `volume` is positive (outward-facing).
void check_encloses(double volume, std::string_view name);

}  // namespace abcd::detail
