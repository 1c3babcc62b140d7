// Broad phase: world-space bounding boxes and the region of interest (ROI)
// where two of them overlap (the paper's section 4.1).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

namespace abcd::detail {

struct Aabb {
    glm::dvec3 lo{std::numeric_limits<double>::infinity()};
    glm::dvec3 hi{-std::numeric_limits<double>::infinity()};

    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    glm::dvec3 extent() const { return hi - lo; }
    void extend(const glm::dvec3& p);
    Aabb grown(double margin) const;
};

Aabb bounds(std::span<const glm::dvec3> points);

/// The closed intersection of two boxes (touching boxes give a flat ROI);
/// nullopt when they are apart.
std::optional<Aabb> overlap(const Aabb& a, const Aabb& b);

/// Every pair (i, j), i < j, of `boxes` whose closed boxes overlap, sorted:
/// sort and sweep along the axis of largest spread (O(n log n + k) for
/// scenes that are not all stacked along one line). Empty boxes never pair.
/// Only the first `most` pairs the sweep meets are kept (the same on every
/// run); `total`, if given, gets the count of all of them. With `accept`,
/// only the pairs (i < j) it accepts count; `rejected` gets the others'.
std::vector<std::pair<std::uint32_t, std::uint32_t>>
overlapping_pairs(std::span<const Aabb> boxes, std::size_t most = SIZE_MAX, std::size_t* total = nullptr,
                  const std::function<bool(std::uint32_t, std::uint32_t)>& accept = {},
                  std::size_t* rejected = nullptr);

}  // namespace abcd::detail
