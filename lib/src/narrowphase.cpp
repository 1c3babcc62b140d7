#include "narrowphase.hpp"

#include <algorithm>

#include "tritri.hpp"

namespace abcd::detail {

void sort_unique(std::vector<glm::uvec2>& pcs)
{
    std::sort(pcs.begin(), pcs.end(), [](const glm::uvec2& l, const glm::uvec2& r) {
        return l.x != r.x ? l.x < r.x : l.y < r.y;
    });
    pcs.erase(std::unique(pcs.begin(), pcs.end()), pcs.end());
}

std::size_t narrow_phase(std::vector<glm::uvec2>& pcs, std::span<const glm::dvec3> positions_a,
                         std::span<const glm::uvec3> triangles_a, std::span<const glm::dvec3> positions_b,
                         std::span<const glm::uvec3> triangles_b, Result& result)
{
    sort_unique(pcs);

    for (const glm::uvec2& pair : pcs) {
        const glm::uvec3& ta = triangles_a[pair.x];
        const glm::uvec3& tb = triangles_b[pair.y];
        const glm::dvec3 p[3] = {positions_a[ta[0]], positions_a[ta[1]], positions_a[ta[2]]};
        const glm::dvec3 q[3] = {positions_b[tb[0]], positions_b[tb[1]], positions_b[tb[2]]};
        Segment segment;
        if (triangles_intersect(p, q, &segment)) {
            result.pairs.push_back({pair.x, pair.y});
            result.segments.push_back(segment);
        }
    }
    return pcs.size();
}

} // namespace abcd::detail
