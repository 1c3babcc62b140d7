// The exact reference (tests only): every colliding triangle pair of two
// posed meshes, decided by CGAL's exact predicates, and the hit ratio of a
// result against it.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <vector>

#include "abcd/detector.hpp"
#include "poses.hpp"

namespace abcd::test {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

inline std::vector<glm::dvec3> world_positions(MeshView mesh, const Pose& pose)
{
    std::vector<glm::dvec3> out;
    out.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions) out.push_back(glm::dvec3(pose * glm::dvec4(glm::dvec3(p), 1.0)));
    return out;
}

/// Whether two closed triangles meet, exactly; a degenerate triangle is the
/// segment or point it is.
inline bool cgal_intersect(const glm::dvec3 p[3], const glm::dvec3 q[3])
{
    using P = Kernel::Point_3;
    using S = Kernel::Segment_3;
    using T = Kernel::Triangle_3;
    struct Shape {
        int kind = 0;  // 0 point, 1 segment, 2 triangle
        P a, b, c;
    };
    auto shape = [](const glm::dvec3 v[3]) {
        const P a(v[0].x, v[0].y, v[0].z), b(v[1].x, v[1].y, v[1].z), c(v[2].x, v[2].y, v[2].z);
        if (!CGAL::collinear(a, b, c)) return Shape{2, a, b, c};
        if (a == b && b == c) return Shape{0, a, a, a};
        // Collinear: the segment between the two farthest corners.
        const P pts[3] = {a, b, c};
        int i0 = 0, i1 = 1;
        auto d = [&](int i, int j) { return CGAL::squared_distance(pts[i], pts[j]); };
        if (d(0, 2) > d(i0, i1)) {
            i0 = 0;
            i1 = 2;
        }
        if (d(1, 2) > d(i0, i1)) {
            i0 = 1;
            i1 = 2;
        }
        return Shape{1, pts[i0], pts[i1], pts[i1]};
    };
    const Shape s = shape(p), t = shape(q);
    auto meet = [](const Shape& x, const Shape& y) -> bool {
        if (x.kind == 2 && y.kind == 2) return CGAL::do_intersect(T(x.a, x.b, x.c), T(y.a, y.b, y.c));
        if (x.kind == 2 && y.kind == 1) return CGAL::do_intersect(T(x.a, x.b, x.c), S(y.a, y.b));
        if (x.kind == 2 && y.kind == 0) return T(x.a, x.b, x.c).has_on(y.a);
        if (x.kind == 1 && y.kind == 1) return CGAL::do_intersect(S(x.a, x.b), S(y.a, y.b));
        if (x.kind == 1 && y.kind == 0) return S(x.a, x.b).has_on(y.a);
        if (x.kind == 0 && y.kind == 0) return x.a == y.a;
        return false;
    };
    return s.kind >= t.kind ? meet(s, t) : meet(t, s);
}

using TriangleBox = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t>;

/// Each triangle's bounding box, tagged with its index.
inline std::vector<TriangleBox> triangle_boxes(const std::vector<glm::dvec3>& w, MeshView m)
{
    std::vector<TriangleBox> out;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min({w[m.triangles[t][0]][k], w[m.triangles[t][1]][k], w[m.triangles[t][2]][k]});
            hi[k] = std::max({w[m.triangles[t][0]][k], w[m.triangles[t][1]][k], w[m.triangles[t][2]][k]});
        }
        out.emplace_back(lo, hi, t);
    }
    return out;
}

/// All intersecting pairs (triangle of a, triangle of b), sorted.
inline std::vector<TrianglePair> exact_pairs(MeshView a, const Pose& pose_a, MeshView b, const Pose& pose_b)
{
    const auto wa = world_positions(a, pose_a);
    const auto wb = world_positions(b, pose_b);
    auto ba = triangle_boxes(wa, a), bb = triangle_boxes(wb, b);
    std::vector<TrianglePair> pairs;
    CGAL::box_intersection_d(
        ba.begin(), ba.end(), bb.begin(), bb.end(),
        [&](const TriangleBox& x, const TriangleBox& y) {
            const auto& ta = a.triangles[x.info()];
            const auto& tb = b.triangles[y.info()];
            const glm::dvec3 p[3] = {wa[ta[0]], wa[ta[1]], wa[ta[2]]};
            const glm::dvec3 q[3] = {wb[tb[0]], wb[tb[1]], wb[tb[2]]};
            if (cgal_intersect(p, q)) pairs.push_back({x.info(), y.info()});
        },
        std::ptrdiff_t(10), CGAL::Box_intersection_d::CLOSED);
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
}

/// All intersecting pairs (a < b) of triangles of one mesh that share no
/// vertex index, sorted.
inline std::vector<TrianglePair> exact_self_pairs(MeshView mesh, const Pose& pose)
{
    const auto w = world_positions(mesh, pose);
    auto boxes = triangle_boxes(w, mesh);
    std::vector<TrianglePair> pairs;
    CGAL::box_self_intersection_d(
        boxes.begin(), boxes.end(),
        [&](const TriangleBox& x, const TriangleBox& y) {
            const auto& s = mesh.triangles[x.info()];
            const auto& t = mesh.triangles[y.info()];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    if (s[i] == t[j]) return;  // adjacent: left out by definition
            const glm::dvec3 p[3] = {w[s[0]], w[s[1]], w[s[2]]};
            const glm::dvec3 q[3] = {w[t[0]], w[t[1]], w[t[2]]};
            if (cgal_intersect(p, q)) pairs.push_back({std::min(x.info(), y.info()), std::max(x.info(), y.info())});
        },
        std::ptrdiff_t(10), CGAL::Box_intersection_d::CLOSED);
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
}

inline std::vector<TrianglePair> exact_pairs(const MeshPair& pair)
{
    return exact_pairs(pair.a, pair.pose_a, pair.b, pair.pose_b);
}

struct Accuracy {
    std::size_t found = 0;            ///< reported pairs that truly collide
    std::size_t truth = 0;            ///< truly colliding pairs
    std::size_t false_positives = 0;  ///< reported pairs that do not
    double hit_ratio() const { return truth == 0 ? 1.0 : double(found) / double(truth); }
};

inline Accuracy accuracy(const std::vector<TrianglePair>& reported, const std::vector<TrianglePair>& truth)
{
    Accuracy acc;
    acc.truth = truth.size();
    for (const auto& pair : reported) {
        if (std::binary_search(truth.begin(), truth.end(), pair))
            ++acc.found;
        else
            ++acc.false_positives;
    }
    return acc;
}

}  // namespace abcd::test
