// Tearing (see tear.hpp).
#include "io/tear.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_set>

#include <glm/geometric.hpp>

namespace abcd::detail {
namespace {

std::uint64_t key(std::uint32_t a, std::uint32_t b)
{
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) | b;
}

glm::dvec2 xz(const glm::vec3& p) { return {p.x, p.z}; }

}  // namespace

Tear::Tear(MeshView rest, const TearLine& line)
    : line_(line), rest_positions_(rest.positions.begin(), rest.positions.end()),
      rest_triangles_(rest.triangles.begin(), rest.triangles.end())
{
    length_ = glm::length(line.to - line.from);
    along_ = (line.to - line.from) / length_;
    across_ = {-along_.y, along_.x};

    triangle_side_.resize(rest_triangles_.size());
    for (std::size_t t = 0; t < rest_triangles_.size(); ++t) {
        const glm::uvec3& tri = rest_triangles_[t];
        const glm::dvec2 centroid =
            (xz(rest_positions_[tri.x]) + xz(rest_positions_[tri.y]) + xz(rest_positions_[tri.z])) / 3.0;
        triangle_side_[t] = glm::dot(centroid - line.from, across_) >= 0.0 ? 1 : -1;
    }

    first_.assign(rest_positions_.size() + 1, 0);
    for (const auto& tri : rest_triangles_)
        for (int k = 0; k < 3; ++k) ++first_[tri[k] + 1];
    std::partial_sum(first_.begin(), first_.end(), first_.begin());
    incident_.resize(first_.back());
    std::vector<std::uint32_t> fill(first_.begin(), first_.end() - 1);
    for (std::uint32_t t = 0; t < rest_triangles_.size(); ++t)
        for (int k = 0; k < 3; ++k) incident_[fill[rest_triangles_[t][k]]++] = t;

    // An edge with one triangle on each side, inside the line's extent.
    struct Half {
        std::uint64_t edge;
        std::uint32_t triangle;
    };
    std::vector<Half> halves;
    for (std::uint32_t t = 0; t < rest_triangles_.size(); ++t)
        for (int k = 0; k < 3; ++k) halves.push_back({key(rest_triangles_[t][k], rest_triangles_[t][(k + 1) % 3]), t});
    std::sort(halves.begin(), halves.end(), [](const Half& l, const Half& r) { return l.edge < r.edge; });
    for (std::size_t i = 0; i < halves.size();) {
        std::size_t j = i;
        while (j < halves.size() && halves[j].edge == halves[i].edge) ++j;
        if (j - i == 2 && triangle_side_[halves[i].triangle] != triangle_side_[halves[i + 1].triangle]) {
            const auto a = static_cast<std::uint32_t>(halves[i].edge >> 32);
            const auto b = static_cast<std::uint32_t>(halves[i].edge & 0xffffffffu);
            const double s = glm::dot((xz(rest_positions_[a]) + xz(rest_positions_[b])) * 0.5 - line.from, along_);
            if (s >= 0.0 && s <= length_) candidates_.push_back({a, b, s});
        }
        i = j;
    }
    std::stable_sort(candidates_.begin(), candidates_.end(), [](const Edge& l, const Edge& r) { return l.s < r.s; });
}

double Tear::front(double t) const
{
    return std::min(length_ + line_.band, line_.speed * std::max(0.0, t - line_.start));
}

std::size_t Tear::cut(double t) const
{
    const double f = front(t);
    return static_cast<std::size_t>(
        std::upper_bound(candidates_.begin(), candidates_.end(), f, [](double v, const Edge& e) { return v < e.s; }) -
        candidates_.begin());
}

void Tear::rebuild(std::size_t cut)
{
    std::unordered_set<std::uint64_t> is_cut;
    std::vector<bool> on_cut(rest_positions_.size(), false);
    for (std::size_t i = 0; i < cut; ++i) {
        is_cut.insert(key(candidates_[i].a, candidates_[i].b));
        on_cut[candidates_[i].a] = on_cut[candidates_[i].b] = true;
    }
    triangles_ = rest_triangles_;
    copies_.clear();
    auto side_of = [&](const std::vector<std::uint32_t>& triangles) {
        const int side = triangle_side_[triangles.front()];
        for (const auto t : triangles)
            if (triangle_side_[t] != side) return 0;
        return side;
    };
    std::vector<Copy> extra;
    for (std::uint32_t v = 0; v < rest_positions_.size(); ++v) {
        const std::vector<std::uint32_t> around(incident_.begin() + first_[v], incident_.begin() + first_[v + 1]);
        if (around.empty()) {
            copies_.push_back({v, 0});
            continue;
        }
        if (!on_cut[v]) {
            copies_.push_back({v, side_of(around)});
            continue;
        }
        // The fans of triangles around v that stay joined across an uncut edge.
        std::vector<std::size_t> group(around.size());
        std::iota(group.begin(), group.end(), 0);
        auto root = [&](std::size_t i) {
            while (group[i] != i) i = group[i] = group[group[i]];
            return i;
        };
        for (std::size_t i = 0; i < around.size(); ++i)
            for (std::size_t j = i + 1; j < around.size(); ++j) {
                const glm::uvec3 &p = rest_triangles_[around[i]], &q = rest_triangles_[around[j]];
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t x = p[k];
                    if (x == v || (q.x != x && q.y != x && q.z != x)) continue;
                    if (!is_cut.contains(key(v, x))) group[root(j)] = root(i);
                }
            }
        // The fan of v's first triangle keeps v; each other fan gets a new vertex.
        std::vector<std::size_t> roots;
        for (std::size_t i = 0; i < around.size(); ++i)
            if (std::find(roots.begin(), roots.end(), root(i)) == roots.end()) roots.push_back(root(i));
        for (std::size_t g = 0; g < roots.size(); ++g) {
            std::vector<std::uint32_t> fan;
            for (std::size_t i = 0; i < around.size(); ++i)
                if (root(i) == roots[g]) fan.push_back(around[i]);
            if (g == 0) {
                copies_.push_back({v, side_of(fan)});
                continue;
            }
            const auto index = static_cast<std::uint32_t>(rest_positions_.size() + extra.size());
            extra.push_back({v, side_of(fan)});
            for (const auto t : fan)
                for (int k = 0; k < 3; ++k)
                    if (triangles_[t][k] == v) triangles_[t][k] = index;
        }
    }
    copies_.insert(copies_.end(), extra.begin(), extra.end());
    built_ = cut;
}

void Tear::torn(double t, Mesh& out)
{
    const std::size_t edges = cut(t);
    if (edges != built_) rebuild(edges);
    const double f = front(t);
    const glm::dvec3 across(across_.x, 0.0, across_.y);
    out.positions.resize(copies_.size());
    for (std::size_t i = 0; i < copies_.size(); ++i) {
        const glm::vec3& p = rest_positions_[copies_[i].vertex];
        glm::dvec3 q(p);
        if (copies_[i].side != 0) {
            const glm::dvec2 r = xz(p) - line_.from;
            const double s = glm::dot(r, along_), d = std::abs(glm::dot(r, across_));
            // The gap grows from nothing at the front to `opening` one band
            // behind it, and fades out one band before the start; each side
            // moves half of it, less further from the line. The pull falls
            // by opening / (2 band) < 1 per metre across: no triangle flips.
            const double gap =
                line_.opening * std::clamp((f - s) / line_.band, 0.0, 1.0) * std::clamp(1.0 + s / line_.band, 0.0, 1.0);
            q += across * (copies_[i].side * 0.5 * gap * std::max(0.0, 1.0 - d / line_.band));
        }
        out.positions[i] = glm::vec3(q);
    }
    out.triangles = triangles_;
}

}  // namespace abcd::detail
