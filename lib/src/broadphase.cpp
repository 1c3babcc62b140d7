#include "broadphase.hpp"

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

} // namespace abcd::detail
