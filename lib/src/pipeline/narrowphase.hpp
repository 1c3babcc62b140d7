// Narrow phase (the paper's section 4.4): PCSs de-duplicated (neighbouring
// pixels repeat them), then one exact triangle-triangle test per distinct pair.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "abcd/result.hpp"

namespace abcd::detail {

/// A PCS (triangle a of the first mesh, b of the second) as one 64-bit
/// key, a in the high half: sorting the keys sorts by a, then b, and one
/// integer comparison does it.
constexpr std::uint64_t pcs_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

/// Sorts `pcs` (by a, then b) and removes repeats, in place.
void sort_unique(std::vector<std::uint64_t>& pcs);

/// What the narrow phase adds beyond pairs and segments (Options' fields).
struct NarrowOptions {
    bool first_contact = false;  ///< stop at the first intersecting pair
    bool normals = false;        ///< each pair's triangle normals too
};

/// Tests each of `pcs` (pcs_key of triangle indices of a and b, sorted and
/// distinct: sort_unique) exactly over the world-space positions, and
/// appends the intersecting ones with their segments (and normals) to
/// `result`, in the same order; with first_contact, only the first of them.
/// Returns the number of PCSs tested.
std::size_t narrow_phase(std::span<const std::uint64_t> pcs, std::span<const glm::dvec3> positions_a,
                         std::span<const glm::uvec3> triangles_a, std::span<const glm::dvec3> positions_b,
                         std::span<const glm::uvec3> triangles_b, const NarrowOptions& options, Result& result);

}  // namespace abcd::detail
