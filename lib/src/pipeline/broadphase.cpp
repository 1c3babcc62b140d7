#include "pipeline/broadphase.hpp"

#include <algorithm>
#include <numeric>

#include <glm/common.hpp>

namespace abcd::detail {

void Aabb::extend(const glm::dvec3& p)
{
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

Aabb Aabb::grown(double margin) const { return {lo - glm::dvec3(margin), hi + glm::dvec3(margin)}; }

Aabb bounds(std::span<const glm::dvec3> points)
{
    Aabb box;
    for (const auto& p : points) box.extend(p);
    return box;
}

std::optional<Aabb> overlap(const Aabb& a, const Aabb& b)
{
    const Aabb both{glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)};
    if (both.empty()) return std::nullopt;
    return both;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>>
overlapping_pairs(std::span<const Aabb> boxes, std::size_t most, std::size_t* total,
                  const std::function<bool(std::uint32_t, std::uint32_t)>& accept, std::size_t* rejected)
{
    std::size_t count = 0, refused = 0;
    if (rejected) *rejected = 0;
    std::vector<std::uint32_t> order;
    Aabb centres;
    for (std::uint32_t i = 0; i < boxes.size(); ++i) {
        if (boxes[i].empty()) continue;
        order.push_back(i);
        centres.extend((boxes[i].lo + boxes[i].hi) * 0.5);
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    if (total) *total = 0;
    if (order.size() < 2) return pairs;
    // Sweep along the axis on which the box centres spread most: fewest
    // boxes overlap there, so the active list stays short.
    const glm::dvec3 spread = centres.extent();
    const int axis = spread.x >= spread.y && spread.x >= spread.z ? 0 : spread.y >= spread.z ? 1 : 2;
    std::sort(order.begin(), order.end(), [&](std::uint32_t l, std::uint32_t r) {
        return boxes[l].lo[axis] != boxes[r].lo[axis] ? boxes[l].lo[axis] < boxes[r].lo[axis] : l < r;
    });
    std::vector<std::uint32_t> active;
    for (const std::uint32_t i : order) {
        const Aabb& box = boxes[i];
        // Boxes that ended before this one starts never meet a later one.
        std::erase_if(active, [&](std::uint32_t j) { return boxes[j].hi[axis] < box.lo[axis]; });
        for (const std::uint32_t j : active) {
            if (!overlap(box, boxes[j])) continue;
            if (accept && !accept(std::min(i, j), std::max(i, j))) {
                ++refused;
                continue;
            }
            if (count++ < most) pairs.emplace_back(std::min(i, j), std::max(i, j));
        }
        active.push_back(i);
    }
    std::sort(pairs.begin(), pairs.end());
    if (total) *total = count;
    if (rejected) *rejected = refused;
    return pairs;
}

}  // namespace abcd::detail
