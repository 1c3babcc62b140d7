#include "pipeline/narrowphase.hpp"

#include <glm/geometric.hpp>

#include <algorithm>

#include "exact/tritri.hpp"

namespace abcd::detail {

void sort_unique(std::vector<std::uint64_t>& pcs)
{
    std::sort(pcs.begin(), pcs.end());
    pcs.erase(std::unique(pcs.begin(), pcs.end()), pcs.end());
}

std::size_t narrow_phase(std::span<const std::uint64_t> pcs, std::span<const glm::dvec3> positions_a,
                         std::span<const glm::uvec3> triangles_a, std::span<const glm::dvec3> positions_b,
                         std::span<const glm::uvec3> triangles_b, const NarrowOptions& options, Result& result)
{
    // The plane normal of a triangle; a degenerate one (a segment or a
    // point, which intersects as what it is) has none: zero.
    const auto normal = [](const glm::dvec3(&t)[3]) {
        const glm::dvec3 n = glm::cross(t[1] - t[0], t[2] - t[0]);
        const double length = glm::length(n);
        return length > 0.0 ? n / length : glm::dvec3(0.0);
    };
    std::size_t tested = 0;
    for (const std::uint64_t key : pcs) {
        ++tested;
        const glm::uvec2 pair(static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key));
        const glm::uvec3& ta = triangles_a[pair.x];
        const glm::uvec3& tb = triangles_b[pair.y];
        const glm::dvec3 p[3] = {positions_a[ta[0]], positions_a[ta[1]], positions_a[ta[2]]};
        const glm::dvec3 q[3] = {positions_b[tb[0]], positions_b[tb[1]], positions_b[tb[2]]};
        Segment segment;
        if (triangles_intersect(p, q, &segment)) {
            result.pairs.push_back({pair.x, pair.y});
            result.segments.push_back(segment);
            if (options.normals) result.normals.push_back({normal(p), normal(q)});
            if (options.first_contact) break;
        }
    }
    return tested;
}

}  // namespace abcd::detail
