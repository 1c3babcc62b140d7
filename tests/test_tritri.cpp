// Tests of the exact triangle-triangle test (lib/src/exact/tritri.cpp) and of the
// exact predicates under it, against CGAL (exact predicates; exact
// constructions for the reference intersection sets).
#include <catch2/catch.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include <glm/geometric.hpp>

#include "exact/exact_predicates.hpp"
#include "exact/tritri.hpp"

namespace {

using abcd::detail::Segment;
using abcd::detail::triangles_intersect;
using glm::dvec2;
using glm::dvec3;
using EPICK = CGAL::Exact_predicates_inexact_constructions_kernel;
using EPECK = CGAL::Exact_predicates_exact_constructions_kernel;

using Tri = std::array<dvec3, 3>;

// --- CGAL references -------------------------------------------------------------

/// A triangle as the CGAL object it is: Triangle_3, or Segment_3 / Point_3 when degenerate.
template <class K>
std::variant<typename K::Point_3, typename K::Segment_3, typename K::Triangle_3> cgal_object(const Tri& t)
{
    using P = typename K::Point_3;
    const P a(t[0].x, t[0].y, t[0].z), b(t[1].x, t[1].y, t[1].z), c(t[2].x, t[2].y, t[2].z);
    if (!CGAL::collinear(a, b, c)) return typename K::Triangle_3(a, b, c);
    P lo = a, hi = a;  // on a line, lexicographic order is the order along the line
    for (const P& x : {b, c}) {
        if (CGAL::compare_xyz(x, lo) == CGAL::SMALLER) lo = x;
        if (CGAL::compare_xyz(x, hi) == CGAL::LARGER) hi = x;
    }
    if (lo == hi) return lo;
    return typename K::Segment_3(lo, hi);
}

bool cgal_intersect(const Tri& p, const Tri& q)
{
    const auto a = cgal_object<EPICK>(p), b = cgal_object<EPICK>(q);
    return std::visit([](const auto& x, const auto& y) { return CGAL::do_intersect(x, y); }, a, b);
}

dvec3 to_glm(const EPECK::Point_3& p)
{
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

struct VertexCollector {
    std::vector<dvec3>* out;
    void operator()(const EPECK::Point_3& p) const { out->push_back(to_glm(p)); }
    void operator()(const EPECK::Segment_3& s) const
    {
        out->push_back(to_glm(s.source()));
        out->push_back(to_glm(s.target()));
    }
    void operator()(const EPECK::Triangle_3& t) const
    {
        for (int i = 0; i < 3; ++i) out->push_back(to_glm(t.vertex(i)));
    }
    void operator()(const std::vector<EPECK::Point_3>& v) const
    {
        for (const auto& p : v) out->push_back(to_glm(p));
    }
};

/// The vertices of the exact intersection p n q (empty if none), rounded to double.
std::vector<dvec3> cgal_intersection_vertices(const Tri& p, const Tri& q)
{
    const auto a = cgal_object<EPECK>(p), b = cgal_object<EPECK>(q);
    std::vector<dvec3> out;
    std::visit(
        [&](const auto& x, const auto& y) {
            const auto r = CGAL::intersection(x, y);
            if (r) boost::apply_visitor(VertexCollector{&out}, *r);
        },
        a, b);
    return out;
}

// --- geometry helpers (doubles) -----------------------------------------------------

/// Distance from x to the closed (possibly degenerate) triangle t, computed
/// exactly and rounded (slivers make any double formula unreliable).
double dist_point_triangle(const dvec3& x, const Tri& t)
{
    const EPECK::Point_3 px(x.x, x.y, x.z);
    const auto obj = cgal_object<EPECK>(t);
    return std::sqrt(CGAL::to_double(std::visit([&](const auto& o) { return CGAL::squared_distance(px, o); }, obj)));
}

double size_of(const Tri& t)
{
    return std::max({glm::length(t[1] - t[0]), glm::length(t[2] - t[1]), glm::length(t[0] - t[2])});
}

double diameter(const std::vector<dvec3>& v)
{
    double d = 0;
    for (const dvec3& a : v)
        for (const dvec3& b : v) d = std::max(d, glm::length(b - a));
    return d;
}

std::string show(const Tri& t)
{
    char buf[256];
    std::snprintf(buf, sizeof buf, "(%.17g %.17g %.17g) (%.17g %.17g %.17g) (%.17g %.17g %.17g)", t[0].x, t[0].y,
                  t[0].z, t[1].x, t[1].y, t[1].z, t[2].x, t[2].y, t[2].z);
    return buf;
}

/// The returned segment: both ends in both triangles; with `reference`, its
/// ends are vertices of the exact intersection and its length the
/// intersection's diameter (both the segment of a non-coplanar intersection
/// and the longest chord of a coplanar overlap are exactly that).
bool segment_ok(const Tri& p, const Tri& q, const Segment& s, bool reference)
{
    // 1e-9 of the triangles' size, but never below a few ulps of the
    // coordinates themselves (what rounding the coordinates alone costs).
    double m = 0;
    for (const Tri* t : {&p, &q})
        for (const dvec3& x : *t) m = std::max({m, std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
    const double tol = 1e-9 * std::max(size_of(p), size_of(q)) + 8 * m * DBL_EPSILON;
    for (const dvec3& x : {s.a, s.b})
        if (dist_point_triangle(x, p) > tol || dist_point_triangle(x, q) > tol) return false;
    if (!reference) return true;
    const std::vector<dvec3> v = cgal_intersection_vertices(p, q);
    if (v.empty()) return false;
    for (const dvec3& x : {s.a, s.b}) {
        double d = INFINITY;
        for (const dvec3& y : v) d = std::min(d, glm::length(x - y));
        if (d > tol) return false;
    }
    return std::fabs(glm::length(s.b - s.a) - diameter(v)) <= 2 * tol;
}

/// Counts of a batch of comparisons.
struct Tally {
    int pairs = 0, hits = 0, mismatches = 0, bad_segments = 0, exact_pairs = 0, gmp_pairs = 0;
    void report(const char* name) const
    {
        std::printf("[tritri] %-28s %7d pairs, %6.2f%% intersect, %6.3f%% reach the exact stage (%6.3f%% GMP); "
                    "%d mismatches, %d bad segments\n",
                    name, pairs, 100.0 * hits / pairs, 100.0 * exact_pairs / pairs, 100.0 * gmp_pairs / pairs,
                    mismatches, bad_segments);
    }
};

/// Compares one pair with CGAL (answer and segment), recording into `tally`.
void check_pair(const Tri& p, const Tri& q, Tally& tally, bool reference_segment)
{
    const auto before = abcd::detail::predicate_stats();
    Segment s{};
    const bool got = triangles_intersect(p.data(), q.data(), &s);
    const bool got_plain = triangles_intersect(p.data(), q.data());
    const auto after = abcd::detail::predicate_stats();
    const bool want = cgal_intersect(p, q);
    ++tally.pairs;
    tally.hits += want;
    const auto exact = [](const abcd::detail::PredicateStats& x) { return x.orient3d_exact + x.orient2d_exact; };
    const auto gmp = [](const abcd::detail::PredicateStats& x) { return x.orient3d_gmp + x.orient2d_gmp; };
    tally.exact_pairs += exact(after) != exact(before);
    tally.gmp_pairs += gmp(after) != gmp(before);
    if (got != want || got_plain != want) {
        if (++tally.mismatches <= 5)
            std::printf("[tritri] MISMATCH (cgal %d): p = %s  q = %s\n", int(want), show(p).c_str(), show(q).c_str());
        return;
    }
    if (got && !segment_ok(p, q, s, reference_segment)) {
        if (++tally.bad_segments <= 5)
            std::printf("[tritri] BAD SEGMENT: p = %s  q = %s  seg = (%.17g %.17g %.17g) (%.17g %.17g %.17g)\n",
                        show(p).c_str(), show(q).c_str(), s.a.x, s.a.y, s.a.z, s.b.x, s.b.y, s.b.z);
    }
}

Tri random_triangle(std::mt19937_64& rng, double radius)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0), off(-radius, radius);
    const dvec3 c(unit(rng), unit(rng), unit(rng));
    Tri t;
    for (dvec3& v : t) v = c + dvec3(off(rng), off(rng), off(rng));
    return t;
}

Tri grid_triangle(std::mt19937_64& rng, int n, double scale, double offset)
{
    std::uniform_int_distribution<int> g(0, n);
    Tri t;
    for (dvec3& v : t) v = offset + scale * dvec3(g(rng), g(rng), g(rng));
    return t;
}

}  // namespace

TEST_CASE("random triangle pairs agree with CGAL", "[tritri]")
{
    std::mt19937_64 rng(20240611);
    Tally t;
    for (int i = 0; i < 100000; ++i) {
        const Tri p = random_triangle(rng, 4.0), q = random_triangle(rng, 4.0);
        check_pair(p, q, t, /*reference_segment=*/i % 4 == 0);
    }
    t.report("random (a)");
    CHECK(t.mismatches == 0);
    CHECK(t.bad_segments == 0);
    CHECK(t.hits >= t.pairs / 5);  // the set must stay a meaningful mix
    CHECK(t.hits <= t.pairs * 3 / 5);
    CHECK(t.exact_pairs * 100 <= t.pairs);  // generic inputs stay in the filter (measured: none leave it)
}

TEST_CASE("grid triangle pairs agree with CGAL", "[tritri]")
{
    std::mt19937_64 rng(7);
    // Integer coordinates: many coplanar, touching, shared and degenerate cases,
    // all with exact coordinate differences.
    Tally g4, g2, g01, goff;
    for (int i = 0; i < 30000; ++i) {
        const Tri p = grid_triangle(rng, 4, 1.0, 0.0), q = grid_triangle(rng, 4, 1.0, 0.0);
        check_pair(p, q, g4, true);
    }
    for (int i = 0; i < 20000; ++i) {
        const Tri p = grid_triangle(rng, 2, 1.0, 0.0), q = grid_triangle(rng, 2, 1.0, 0.0);
        check_pair(p, q, g2, true);
    }
    // Multiples of 0.1 (rounded): nearly but mostly not exactly degenerate, and
    // coordinate differences that are not exact in double (the expansions'
    // tail correction, and GMP for the exact zeros among them).
    for (int i = 0; i < 20000; ++i) {
        const Tri p = grid_triangle(rng, 4, 0.1, 0.0), q = grid_triangle(rng, 4, 0.1, 0.0);
        check_pair(p, q, g01, true);
    }
    // A grid far from the origin.
    for (int i = 0; i < 10000; ++i) {
        const Tri p = grid_triangle(rng, 4, 0.25, 1e5), q = grid_triangle(rng, 4, 0.25, 1e5);
        check_pair(p, q, goff, true);
    }
    g4.report("grid 0..4 (b)");
    g2.report("grid 0..2");
    g01.report("grid 0.1*(0..4)");
    goff.report("grid 1e5 + 0.25*(0..4)");
    for (const Tally* t : {&g4, &g2, &g01, &goff}) {
        CHECK(t->mismatches == 0);
        CHECK(t->bad_segments == 0);
    }
}

TEST_CASE("near-degenerate random pairs agree with CGAL", "[tritri]")
{
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    Tally coplanar, shared_edge, shared_vertex;
    for (int i = 0; i < 10000; ++i) {
        const Tri p = random_triangle(rng, 0.3);
        // q in p's plane, up to the rounding of the affine combinations.
        Tri q;
        for (dvec3& v : q) {
            const double s = u(rng), r = u(rng);
            v = p[0] + s * (p[1] - p[0]) + r * (p[2] - p[0]);
        }
        check_pair(p, q, coplanar, true);
        // Exactly shared edge / vertex, the rest random.
        Tri e = random_triangle(rng, 0.3);
        e[0] = p[1];
        e[1] = p[0];
        check_pair(p, e, shared_edge, true);
        Tri w = random_triangle(rng, 0.3);
        w[2] = p[2];
        check_pair(p, w, shared_vertex, true);
    }
    coplanar.report("nearly coplanar");
    shared_edge.report("shared edge");
    shared_vertex.report("shared vertex");
    for (const Tally* t : {&coplanar, &shared_edge, &shared_vertex}) {
        CHECK(t->mismatches == 0);
        CHECK(t->bad_segments == 0);
    }
    CHECK(shared_edge.hits == shared_edge.pairs);
    CHECK(shared_vertex.hits == shared_vertex.pairs);
}

namespace {

struct Named {
    const char* name;
    Tri p, q;
    bool expected;
};

// Coordinates are small dyadic numbers, so the exact power-of-two scaling and
// the +1e5 offset below keep every case exactly what it is.
const Named kNamed[] = {
    {"coplanar overlapping", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0}, {5, 1, 0}, {1, 5, 0}}}, true},
    {"coplanar one inside other", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0}, {2, 1, 0}, {1, 2, 0}}}, true},
    {"coplanar star of David", {{{0, 0, 0}, {4, 0, 0}, {2, 3, 0}}}, {{{0, 2, 0}, {2, -1, 0}, {4, 2, 0}}}, true},
    {"coplanar touching at vertex", {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}}, {{{2, 0, 0}, {4, 0, 0}, {3, 2, 0}}}, true},
    {"coplanar vertex on edge", {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}}, {{{1, 1, 0}, {3, 1, 0}, {3, 3, 0}}}, true},
    {"coplanar touching along edge", {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}}, {{{0, 0, 0}, {2, 0, 0}, {1, -2, 0}}}, true},
    {"coplanar partial edge contact", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 0, 0}, {6, 0, 0}, {3, -2, 0}}}, true},
    {"coplanar disjoint", {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}}, {{{1.5, 1.5, 0}, {3, 1, 0}, {1, 3, 0}}}, false},
    {"coplanar disjoint, near", {{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}}, {{{1, 1.0625, 0}, {3, 1, 0}, {1, 3, 0}}}, false},
    {"coplanar tilted overlapping", {{{0, 0, 0}, {4, 4, 4}, {4, 0, 4}}}, {{{1, 0, 1}, {3, 0, 3}, {3, 2, 3}}}, true},
    {"vertex touching face interior", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0}, {1, 1, 2}, {2, 2, 3}}}, true},
    {"vertex just above face",
     {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}},
     {{{1, 1, 0.0009765625}, {1, 1, 2}, {2, 2, 3}}},
     false},
    {"vertex touching face edge", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{2, 0, 0}, {2, -1, 2}, {2, 1, 2}}}, true},
    {"vertex touching vertex", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{0, 0, 0}, {-1, -1, 2}, {-1, 1, 2}}}, true},
    {"edge crossing edge", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{2, -1, 1}, {2, 1, -1}, {2, -3, -3}}}, true},
    {"edge crossing edge, missed",
     {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}},
     {{{2, -1, 1}, {2, -0.5, -1}, {2, -3, -3}}},
     false},
    {"piercing", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, -1}, {1, 1, 1}, {3, 3, 1}}}, true},
    {"edge in plane, through face", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0}, {3, -1, 0}, {2, 0, 2}}}, true},
    {"edge in plane, outside", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{3, 3, 0}, {5, 1, 0}, {4, 2, 2}}}, false},
    {"edge in plane, touching vertex",
     {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}},
     {{{4, 0, 0}, {6, -2, 0}, {5, -1, 2}}},
     true},
    {"edge-on, other edge on edge", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 0, 0}, {3, 0, 0}, {2, 0, 2}}}, true},
    {"edge-on, collinear apart", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{5, 0, 0}, {7, 0, 0}, {6, 0, 2}}}, false},
    {"shared edge, folded", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{4, 0, 0}, {0, 0, 0}, {2, -1, 3}}}, true},
    {"shared edge, coplanar", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{4, 0, 0}, {0, 0, 0}, {2, -3, 0}}}, true},
    {"shared vertex", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{0, 0, 0}, {-4, 1, 1}, {-1, -4, 2}}}, true},
    {"shared vertex, crossing", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{0, 0, 0}, {2, 2, 1}, {2, 2, -1}}}, true},
    {"identical", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, true},
    {"identical, reversed", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{0, 4, 0}, {4, 0, 0}, {0, 0, 0}}}, true},
    {"parallel planes", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{0, 0, 1}, {4, 0, 1}, {0, 4, 1}}}, false},
    {"segment piercing face", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, -1}, {1, 1, 1}, {1, 1, 0.5}}}, true},
    {"segment missing face", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{3, 3, -1}, {3, 3, 1}, {3, 3, 0}}}, false},
    {"segment through edge", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{2, 0, -1}, {2, 0, 1}, {2, 0, 0.5}}}, true},
    {"segment ending on face", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0}, {1, 1, 2}, {1, 1, 1}}}, true},
    {"segment in plane crossing", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{-1, 1, 0}, {5, 1, 0}, {2, 1, 0}}}, true},
    {"segment in plane outside", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{-1, 6, 0}, {6, -1, 0}, {2, 3, 0}}}, false},
    {"segment on edge line", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{3, 0, 0}, {6, 0, 0}, {5, 0, 0}}}, true},
    {"point on face", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0}, {1, 1, 0}, {1, 1, 0}}}, true},
    {"point on vertex", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{4, 0, 0}, {4, 0, 0}, {4, 0, 0}}}, true},
    {"point off face", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{1, 1, 0.5}, {1, 1, 0.5}, {1, 1, 0.5}}}, false},
    {"point in plane outside", {{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}}, {{{3, 3, 0}, {3, 3, 0}, {3, 3, 0}}}, false},
    {"two segments crossing", {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}}, {{{0, 2, 0}, {2, 0, 2}, {1, 1, 1}}}, true},
    {"two segments skew", {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}}, {{{0, 2, 0}, {2, 0, 3}, {1, 1, 1.5}}}, false},
    {"two segments collinear overlapping",
     {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}},
     {{{1, 1, 1}, {3, 3, 3}, {4, 4, 4}}},
     true},
    {"two segments collinear touching", {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}}, {{{2, 2, 2}, {3, 3, 3}, {2, 2, 2}}}, true},
    {"segment (repeated corner) and point at its end",
     {{{0, 0, 0}, {2, 2, 2}, {2, 2, 2}}},
     {{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
     true},
    {"two segments collinear apart", {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}}, {{{3, 3, 3}, {5, 5, 5}, {4, 4, 4}}}, false},
    {"segment and point on it",
     {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}},
     {{{0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}}},
     true},
    {"segment and point off it",
     {{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}}},
     {{{0.5, 0.5, 0.75}, {0.5, 0.5, 0.75}, {0.5, 0.5, 0.75}}},
     false},
    {"two equal points", {{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}}, {{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}}, true},
    {"two different points", {{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}}, {{{1, 2, 3.5}, {1, 2, 3.5}, {1, 2, 3.5}}}, false},
};

Tri transformed(const Tri& t, double scale, double offset)
{
    Tri r;
    for (int i = 0; i < 3; ++i) r[i] = t[i] * scale + offset;
    return r;
}

/// The 72 relabellings of a pair: swap p and q, rotate and reverse each.
std::vector<std::pair<Tri, Tri>> relabellings(const Tri& p, const Tri& q)
{
    std::vector<std::pair<Tri, Tri>> out;
    const auto variants = [](const Tri& t) {
        std::vector<Tri> v;
        for (int r = 0; r < 3; ++r) {
            v.push_back({t[r], t[(r + 1) % 3], t[(r + 2) % 3]});
            v.push_back({t[r], t[(r + 2) % 3], t[(r + 1) % 3]});
        }
        return v;
    };
    for (const Tri& a : variants(p))
        for (const Tri& b : variants(q)) {
            out.emplace_back(a, b);
            out.emplace_back(b, a);
        }
    return out;
}

}  // namespace

TEST_CASE("named configurations agree with CGAL and with the expected answer", "[tritri]")
{
    struct Frame {
        const char* name;
        double scale, offset;
        bool exact;  // the transformed case is still exactly the named configuration
    };
    const Frame frames[] = {{"unit", 1.0, 0.0, true},
                            {"tiny 2^-40", 0x1p-40, 0.0, true},
                            {"offset +1e5", 1.0, 1e5, true},
                            {"tiny 1e-12", 1e-12, 0.0, false},
                            {"offset 1e5, scale 1e-3", 1e-3, 1e5, false}};
    for (const Named& c : kNamed) {
        for (const Frame& f : frames) {
            const Tri p0 = transformed(c.p, f.scale, f.offset), q0 = transformed(c.q, f.scale, f.offset);
            const bool want = cgal_intersect(p0, q0);
            INFO(c.name << " [" << f.name << "]: p = " << show(p0) << "  q = " << show(q0));
            if (f.exact) CHECK(want == c.expected);  // the table itself is right
            for (const auto& [p, q] : relabellings(p0, q0)) {
                Segment s{};
                const bool got = triangles_intersect(p.data(), q.data(), &s);
                INFO("relabelled: p = " << show(p) << "  q = " << show(q));
                REQUIRE(got == want);
                if (got) CHECK(segment_ok(p, q, s, true));
            }
        }
    }
}

TEST_CASE("segment details", "[tritri]")
{
    const Tri base{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
    Segment s{};
    SECTION("a single touching point gives a == b exactly")
    {
        const Tri q{{{1, 1, 0}, {1, 1, 2}, {2, 2, 3}}};
        REQUIRE(triangles_intersect(base.data(), q.data(), &s));
        CHECK(s.a == dvec3(1, 1, 0));
        CHECK(s.b == s.a);
        const Tri e{{{2, -1, 1}, {2, 1, -1}, {2, -3, -3}}};  // edge crosses edge at (2, 0, 0)
        REQUIRE(triangles_intersect(base.data(), e.data(), &s));
        CHECK(s.a == s.b);
        CHECK(glm::length(s.a - dvec3(2, 0, 0)) < 1e-15);
    }
    SECTION("piercing gives the chord of both")
    {
        const Tri q{{{1, 1, -1}, {1, 1, 1}, {3, 3, 1}}};  // meets z = 0 in (1,1,0)-(2,2,0)
        REQUIRE(triangles_intersect(base.data(), q.data(), &s));
        const bool fwd = glm::length(s.a - dvec3(1, 1, 0)) < 1e-15 && glm::length(s.b - dvec3(2, 2, 0)) < 1e-15;
        const bool bwd = glm::length(s.b - dvec3(1, 1, 0)) < 1e-15 && glm::length(s.a - dvec3(2, 2, 0)) < 1e-15;
        CHECK((fwd || bwd));
    }
    SECTION("coplanar: the longest chord of the overlap")
    {
        const Tri q{{{1, 1, 0}, {5, 1, 0}, {1, 5, 0}}};  // overlap: triangle (1,1) (3,1) (1,3)
        REQUIRE(triangles_intersect(base.data(), q.data(), &s));
        CHECK(glm::length(s.b - s.a) == Approx(std::sqrt(8.0)));
    }
    SECTION("no output when disjoint")
    {
        const Tri q{{{0, 0, 1}, {4, 0, 1}, {0, 4, 1}}};
        s = {dvec3(7), dvec3(7)};
        REQUIRE_FALSE(triangles_intersect(base.data(), q.data(), &s));
    }
}

// --- the predicates on their own ----------------------------------------------------

TEST_CASE("orient2d and orient3d are exact on nearly degenerate inputs", "[tritri][predicates]")
{
    using P2 = EPICK::Point_2;
    using P3 = EPICK::Point_3;
    const auto cgal2 = [](const dvec2& a, const dvec2& b, const dvec2& c) {
        return static_cast<int>(CGAL::orientation(P2(a.x, a.y), P2(b.x, b.y), P2(c.x, c.y)));
    };
    const auto cgal3 = [](const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& d) {
        return static_cast<int>(
            CGAL::orientation(P3(a.x, a.y, a.z), P3(b.x, b.y, b.z), P3(c.x, c.y, c.z), P3(d.x, d.y, d.z)));
    };
    using abcd::detail::orient2d;
    using abcd::detail::orient3d;

    SECTION("Shewchuk's 2D example: a point on a line, moved by ulps")
    {
        int mismatches = 0, zeros = 0, pos = 0, neg = 0;
        const dvec2 b(12, 12), c(24, 24);
        for (int i = 0; i < 64; ++i)
            for (int j = 0; j < 64; ++j) {
                const dvec2 a(0.5 + i * 0x1p-53, 0.5 + j * 0x1p-53);  // one ulp of 0.5 is 2^-53
                const int s = orient2d(a, b, c);
                mismatches += s != cgal2(a, b, c);
                zeros += s == 0;
                pos += s > 0;
                neg += s < 0;
            }
        CHECK(mismatches == 0);
        CHECK(zeros == 64);  // exactly the diagonal i == j
        CHECK(pos > 0);
        CHECK(neg > 0);
    }
    SECTION("a 3D point on a plane, moved by ulps")
    {
        int mismatches = 0, zeros = 0;
        const dvec3 b(12, 12, 0), c(12, 0, 12), d(0, 12, 12);  // plane x + y + z = 24
        for (int i = -16; i < 16; ++i)
            for (int j = -16; j < 16; ++j) {
                const dvec3 a(8 + i * 0x1p-49, 8 + j * 0x1p-49, 8);  // one ulp of 8 is 2^-49
                const int s = orient3d(a, b, c, d);
                mismatches += s != cgal3(a, b, c, d);
                zeros += s == 0;
                mismatches += orient3d(b, c, d, a) != -s;  // an odd permutation
            }
        CHECK(mismatches == 0);
        CHECK(zeros == 31);  // i == -j
    }
    SECTION("random nearly coplanar / collinear points (inexact differences: expansion stage C)")
    {
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-1, 1);
        int mismatches = 0, zeros3 = 0;
        const auto before = abcd::detail::predicate_stats();
        for (int i = 0; i < 20000; ++i) {
            const dvec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
            const double s = u(rng), t = u(rng);
            const dvec3 d = a + s * (b - a) + t * (c - a);
            const int o = orient3d(a, b, c, d);
            zeros3 += o == 0;
            mismatches += o != cgal3(a, b, c, d);
            const dvec2 a2(a), b2(b), c2 = dvec2(a) + s * (dvec2(b) - dvec2(a));
            mismatches += orient2d(a2, b2, c2) != cgal2(a2, b2, c2);
        }
        const auto after = abcd::detail::predicate_stats();
        CHECK(mismatches == 0);
        CHECK(after.orient3d_exact > before.orient3d_exact);
        CHECK(after.orient2d_exact > before.orient2d_exact);
        (void)zeros3;
    }
    SECTION("exact zeros with inexact differences (GMP path)")
    {
        std::mt19937_64 rng(4);
        std::uniform_real_distribution<double> u(-1, 1);
        int mismatches = 0;
        const auto before = abcd::detail::predicate_stats();
        for (int i = 0; i < 2000; ++i) {
            // Four points on the plane z = x, three on the line y = x.
            dvec3 v[4];
            for (dvec3& x : v) {
                x.x = u(rng);
                x.y = u(rng);
                x.z = x.x;
            }
            mismatches += orient3d(v[0], v[1], v[2], v[3]) != 0;
            const dvec2 a(v[0].x, v[0].x), b(v[1].x, v[1].x), c(v[2].x, v[2].x);
            mismatches += orient2d(a, b, c) != 0;
            // And just off them.
            const dvec3 d = v[3] + dvec3(0, 0, 0x1p-60);
            mismatches += orient3d(v[0], v[1], v[2], d) != cgal3(v[0], v[1], v[2], d);
        }
        const auto after = abcd::detail::predicate_stats();
        CHECK(mismatches == 0);
        CHECK(after.orient3d_gmp > before.orient3d_gmp);
        CHECK(after.orient2d_gmp > before.orient2d_gmp);
    }
    SECTION("exact zeros on integer points (expansion path)")
    {
        std::mt19937_64 rng(6);
        std::uniform_int_distribution<int> g(-1000, 1000);
        int mismatches = 0;
        for (int i = 0; i < 20000; ++i) {
            const dvec3 a(g(rng), g(rng), g(rng)), b(g(rng), g(rng), g(rng)), c(g(rng), g(rng), g(rng));
            const int s = g(rng) % 5, t = g(rng) % 5;
            const dvec3 d = a + double(s) * (b - a) + double(t) * (c - a);  // exact: on the plane
            const dvec3 d1 = d + dvec3(0, 0, 0x1p-20);                      // just off it
            mismatches += orient3d(a, b, c, d) != 0;
            mismatches += orient3d(a, b, c, d1) != cgal3(a, b, c, d1);
            const dvec2 a2(a), b2(b), c2 = dvec2(a) + double(s) * (dvec2(b) - dvec2(a));
            mismatches += orient2d(a2, b2, c2) != 0;
        }
        CHECK(mismatches == 0);
    }
    SECTION("extreme magnitudes: scaling by powers of two keeps the sign")
    {
        std::mt19937_64 rng(8);
        std::uniform_real_distribution<double> u(-1, 1);
        int mismatches = 0;
        for (int i = 0; i < 2000; ++i) {
            dvec3 v[4];
            for (dvec3& x : v) x = dvec3(u(rng), u(rng), u(rng));
            if (i % 2) v[3] = v[0] + 0.5 * (v[1] - v[0]) + 0.25 * (v[2] - v[0]);  // nearly coplanar
            const int s = orient3d(v[0], v[1], v[2], v[3]);
            const int s2 = orient2d(dvec2(v[0]), dvec2(v[1]), dvec2(v[3]));
            mismatches += s != cgal3(v[0], v[1], v[2], v[3]);
            for (const double k : {0x1p-900, 0x1p-520, 0x1p-300, 0x1p300, 0x1p520, 0x1p1000}) {
                mismatches += orient3d(k * v[0], k * v[1], k * v[2], k * v[3]) != s;
                mismatches += orient2d(k * dvec2(v[0]), k * dvec2(v[1]), k * dvec2(v[3])) != s2;
            }
        }
        CHECK(mismatches == 0);
    }
    SECTION("the plane-cached form gives the same answers")
    {
        std::mt19937_64 rng(9);
        std::uniform_int_distribution<int> g(0, 3);
        int mismatches = 0;
        for (int i = 0; i < 5000; ++i) {
            dvec3 v[4];
            for (dvec3& x : v) x = 0.1 * dvec3(g(rng), g(rng), g(rng));
            const abcd::detail::PlaneOrient plane(v[0], v[1], v[2]);
            mismatches += plane(v[3]) != cgal3(v[0], v[1], v[2], v[3]);
            mismatches += orient3d(v[0], v[1], v[2], v[3]) != cgal3(v[0], v[1], v[2], v[3]);
        }
        CHECK(mismatches == 0);
    }
}
