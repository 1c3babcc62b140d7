// Narrow phase (the paper's section 4.4): PCSs de-duplicated (neighbouring
// pixels repeat them), then one exact triangle-triangle test per distinct pair.
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "abcd/result.hpp"

namespace abcd::detail {

/// Sorts `pcs` (by a, then b) and removes repeats, in place.
void sort_unique(std::vector<glm::uvec2>& pcs);

/// What the narrow phase adds beyond pairs and segments (Options' fields).
struct NarrowOptions {
    bool first_contact = false;  ///< stop at the first intersecting pair
    bool normals = false;        ///< each pair's triangle normals too
};

/// Sorts and de-duplicates `pcs` in place (pairs of triangle indices of a and
/// b), tests each distinct pair exactly over the world-space positions, and
/// appends the intersecting ones with their segments (and normals) to
/// `result`, sorted as the de-duplicated PCSs are; with first_contact, only
/// the first of them. Returns the number of distinct PCSs tested.
std::size_t narrow_phase(std::vector<glm::uvec2>& pcs, std::span<const glm::dvec3> positions_a,
                         std::span<const glm::uvec3> triangles_a, std::span<const glm::dvec3> positions_b,
                         std::span<const glm::uvec3> triangles_b, const NarrowOptions& options, Result& result);

}  // namespace abcd::detail
