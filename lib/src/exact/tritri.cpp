// abcd: exact triangle-triangle intersection test.
//
// The structure follows Guigue and Devillers, "Fast and robust
// triangle-triangle overlap test using orientation predicates" (JGT 2003),
// with every decision taken by the exact predicates of exact_predicates.hpp:
//
// 1. Signs of q's corners against p's plane, then of p's corners against q's
//    plane; all three strictly on one side -> disjoint (the common early exit).
// 2. If the planes cross (both triangles straddle or touch the other's plane),
//    each triangle meets the line L = plane(p) n plane(q) in an interval; after
//    a canonical relabelling (below) two more orient3d decide whether the
//    intervals overlap.
// 3. Everything else (all signs zero) is either coplanar or involves a
//    degenerate triangle. Each triangle is reduced to what it is (triangle,
//    segment or point), and the pair is decided in 3D where the pieces are not
//    coplanar, otherwise in 2D after projection along a coordinate axis whose
//    projection keeps the common plane non-degenerate (checked exactly with
//    orient2d, so the projection is an affine bijection of that plane and every
//    2D orientation is that of the 3D configuration, up to one global sign that
//    the tests below never depend on).
#include "exact/tritri.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "exact/exact_predicates.hpp"

namespace abcd::detail {

namespace {

using glm::dvec2;
using glm::dvec3;

// --- small helpers ---------------------------------------------------------

inline bool lex_less(const dvec3& a, const dvec3& b)
{
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

/// Drops coordinate `axis`, keeping the other two in cyclic order (so the 2D
/// orientation has the sign of the normal's `axis` component).
inline dvec2 drop(const dvec3& p, int axis)
{
    switch (axis) {
    case 0:
        return {p.y, p.z};
    case 1:
        return {p.z, p.x};
    default:
        return {p.x, p.y};
    }
}

/// The point of segment x-y at parameter t in [0, 1], interpolated from the
/// nearer end (better precision next to that end).
inline dvec3 lerp(const dvec3& x, const dvec3& y, double t)
{
    t = std::clamp(t, 0.0, 1.0);
    return t <= 0.5 ? x + t * (y - x) : y + (1.0 - t) * (x - y);
}

/// Where segment x-y meets the plane, given the exact signs sx, sy of x and y
/// against it (opposite, or one zero). Exact when an end is on the plane; else
/// the crossing parameter is accurate to 2^-40 (exact arithmetic where the
/// double one is ill-conditioned: nearly parallel planes).
inline dvec3 plane_crossing(const PlaneOrient& plane, const dvec3& x, const dvec3& y, int sx, int sy)
{
    if (sx == 0) return x;
    if (sy == 0) return y;
    return lerp(x, y, plane.crossing(x, y));
}

/// A coordinate axis along which the projection of a, b, c is a proper
/// triangle (exact test), trying the largest component of the double normal
/// first; -1 if a, b, c are collinear (then no axis works).
int plane_axis(const dvec3& a, const dvec3& b, const dvec3& c)
{
    const dvec3 n = glm::abs(glm::cross(b - a, c - a));
    int order[3] = {0, 1, 2};
    if (n.y > n.x) std::swap(order[0], order[1]);
    if (n.z > n[order[0]]) std::swap(order[0], order[2]);
    for (int k : order)
        if (orient2d(drop(a, k), drop(b, k), drop(c, k)) != 0) return k;
    return -1;
}

/// A triangle reduced to what it is: n == 3 a proper triangle (axis: a valid
/// projection axis), n == 2 the segment v[0] v[1] (v[0] lexicographically
/// smaller), n == 1 the point v[0].
struct Shape {
    int n = 0;
    int axis = -1;
    dvec3 v[3];
};

Shape reduce(const dvec3 t[3])
{
    Shape s;
    s.axis = plane_axis(t[0], t[1], t[2]);
    if (s.axis >= 0) {
        s.n = 3;
        std::copy(t, t + 3, s.v);
        return s;
    }
    // Collinear: along a line the lexicographic order is the order on the
    // line (or its reverse), so the extreme corners are the lexicographic
    // minimum and maximum.
    dvec3 lo = t[0], hi = t[0];
    for (int i = 1; i < 3; ++i) {
        if (lex_less(t[i], lo)) lo = t[i];
        if (lex_less(hi, t[i])) hi = t[i];
    }
    s.v[0] = lo;
    s.v[1] = hi;
    s.n = lo == hi ? 1 : 2;
    return s;
}

inline void set_point(Segment* seg, const dvec3& x)
{
    if (seg) *seg = {x, x};
}

// --- the coplanar case, in 2D -------------------------------------------------

/// A shape projected on the plane that drops `axis`; w holds the 3D corners.
struct Flat {
    int n = 0;
    int o = 0;  // orientation of v[0], v[1], v[2] when n == 3 (never 0 then)
    dvec2 v[3];
    const dvec3* w = nullptr;
};

Flat flatten(const Shape& s, int axis)
{
    Flat f;
    f.n = s.n;
    f.w = s.v;
    for (int i = 0; i < s.n; ++i) f.v[i] = drop(s.v[i], axis);
    if (s.n == 3) f.o = orient2d(f.v[0], f.v[1], f.v[2]);
    assert(s.n < 3 || f.o != 0);
    return f;
}

inline int edge_count(const Flat& f) { return f.n == 3 ? 3 : f.n - 1; }

/// x in the bounding box of a, b (for x on the line through a, b: x on the segment).
inline bool in_box(const dvec2& a, const dvec2& b, const dvec2& x)
{
    return std::min(a.x, b.x) <= x.x && x.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= x.y &&
           x.y <= std::max(a.y, b.y);
}

/// Whether x lies in the closed shape f.
bool point_in_flat(const Flat& f, const dvec2& x)
{
    if (f.n == 1) return x == f.v[0];
    if (f.n == 2) return orient2d(f.v[0], f.v[1], x) == 0 && in_box(f.v[0], f.v[1], x);
    for (int i = 0; i < 3; ++i)
        if (orient2d(f.v[i], f.v[(i + 1) % 3], x) == -f.o) return false;
    return true;
}

/// Whether all corners of x lie strictly outside one edge line of triangle t.
bool separated_by_edge(const Flat& t, const Flat& x)
{
    for (int i = 0; i < 3; ++i) {
        bool all_out = true;
        for (int j = 0; j < x.n && all_out; ++j) all_out = orient2d(t.v[i], t.v[(i + 1) % 3], x.v[j]) == -t.o;
        if (all_out) return true;
    }
    return false;
}

/// Whether two coplanar shapes intersect. Two disjoint convex polygons are
/// always separated by the line of an edge of one of them, with the other
/// strictly outside (the Minkowski difference's edges are parallel to those
/// edges); a segment counts as a two-sided edge. Points are handled on their
/// own.
bool flat_intersect(const Flat& a, const Flat& b)
{
    if (a.n < b.n) return flat_intersect(b, a);
    if (b.n == 1) return point_in_flat(a, b.v[0]);
    if (a.n == 3) {
        if (b.n == 2) {
            const int s0 = orient2d(b.v[0], b.v[1], a.v[0]);
            const int s1 = orient2d(b.v[0], b.v[1], a.v[1]);
            const int s2 = orient2d(b.v[0], b.v[1], a.v[2]);
            if (s0 == s1 && s1 == s2 && s0 != 0) return false;
            return !separated_by_edge(a, b);
        }
        return !separated_by_edge(a, b) && !separated_by_edge(b, a);
    }
    // Two segments.
    const int o0 = orient2d(a.v[0], a.v[1], b.v[0]);
    const int o1 = orient2d(a.v[0], a.v[1], b.v[1]);
    if (o0 == o1 && o0 != 0) return false;
    const int o2 = orient2d(b.v[0], b.v[1], a.v[0]);
    const int o3 = orient2d(b.v[0], b.v[1], a.v[1]);
    if (o2 == o3 && o2 != 0) return false;
    // Collinear segments are decided in 3D (collinear_intersect) before this.
    assert(!(o0 == 0 && o1 == 0));
    return true;
}

/// The longest chord between points of `pts` (the overlap polygon's vertices).
void diameter(const dvec3* pts, int n, Segment* seg)
{
    assert(n > 0);
    if (n == 0) return;
    *seg = {pts[0], pts[0]};
    double best = -1.0;
    for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) {
            const dvec3 d = pts[j] - pts[i];
            const double l = glm::dot(d, d);
            if (l > best) {
                best = l;
                *seg = {pts[i], pts[j]};
            }
        }
}

/// For intersecting coplanar shapes: the longest chord between vertices of the
/// overlap. Those vertices are the corners of each shape inside the other and
/// the proper crossings of their edges (exact decisions; crossings computed in
/// doubles on the edge of `a`).
void flat_chord(const Flat& a, const Flat& b, Segment* seg)
{
    dvec3 pts[16];
    int n = 0;
    for (int i = 0; i < a.n; ++i)
        if (point_in_flat(b, a.v[i])) pts[n++] = a.w[i];
    for (int j = 0; j < b.n; ++j)
        if (point_in_flat(a, b.v[j])) pts[n++] = b.w[j];
    for (int i = 0; i < edge_count(a); ++i) {
        const int i1 = (i + 1) % a.n;
        for (int j = 0; j < edge_count(b); ++j) {
            const int j1 = (j + 1) % b.n;
            const int s0 = orient2d(a.v[i], a.v[i1], b.v[j]), s1 = orient2d(a.v[i], a.v[i1], b.v[j1]);
            if (s0 == 0 || s0 != -s1) continue;
            const int t0 = orient2d(b.v[j], b.v[j1], a.v[i]), t1 = orient2d(b.v[j], b.v[j1], a.v[i1]);
            if (t0 == 0 || t0 != -t1) continue;
            pts[n++] = lerp(a.w[i], a.w[i1], line_crossing(b.v[j], b.v[j1], a.v[i], a.v[i1]));
        }
    }
    diameter(pts, n, seg);
}

bool coplanar_intersect(const Shape& a, const Shape& b, int axis, Segment* seg)
{
    const Flat fa = flatten(a, axis), fb = flatten(b, axis);
    if (!flat_intersect(fa, fb)) return false;
    if (seg) flat_chord(fa, fb, seg);
    return true;
}

// --- the degenerate and coplanar cases, in 3D ---------------------------------

/// Collinear segments a and b (lexicographically ordered ends): overlap of the
/// intervals in lexicographic order, which is the order along the line.
bool collinear_intersect(const Shape& a, const Shape& b, Segment* seg)
{
    const dvec3& lo = lex_less(a.v[0], b.v[0]) ? b.v[0] : a.v[0];
    const dvec3& hi = lex_less(a.v[1], b.v[1]) ? a.v[1] : b.v[1];
    if (lex_less(hi, lo)) return false;
    if (seg) *seg = {lo, hi};
    return true;
}

/// Whether the point x lies on the segment s (ends lexicographically ordered).
bool point_on_segment(const Shape& s, const dvec3& x)
{
    for (int k = 0; k < 3; ++k)
        if (orient2d(drop(s.v[0], k), drop(s.v[1], k), drop(x, k)) != 0) return false;
    return !lex_less(x, s.v[0]) && !lex_less(s.v[1], x);
}

bool shapes_intersect(const Shape& a, const Shape& b, Segment* seg)
{
    if (a.n < b.n) return shapes_intersect(b, a, seg);
    if (a.n == 3) {
        if (b.n == 3)  // only reached for coplanar proper triangles
            return coplanar_intersect(a, b, a.axis, seg);
        const PlaneOrient plane(a.v[0], a.v[1], a.v[2]);
        const int o0 = plane(b.v[0]);
        if (b.n == 1) {
            if (o0 != 0) return false;
            return coplanar_intersect(a, b, a.axis, seg);
        }
        const int o1 = plane(b.v[1]);
        if (o0 == o1) {
            if (o0 != 0) return false;
            return coplanar_intersect(a, b, a.axis, seg);  // segment in the plane
        }
        if (o0 == 0 || o1 == 0) {  // one end on the plane: that point against the triangle
            Shape pt;
            pt.n = 1;
            pt.v[0] = o0 == 0 ? b.v[0] : b.v[1];
            return coplanar_intersect(a, pt, a.axis, seg);
        }
        // The segment crosses the plane strictly: its line meets the closed
        // triangle iff it does not pass strictly on both sides of some edges.
        const int e0 = orient3d(b.v[0], b.v[1], a.v[0], a.v[1]);
        const int e1 = orient3d(b.v[0], b.v[1], a.v[1], a.v[2]);
        const int e2 = orient3d(b.v[0], b.v[1], a.v[2], a.v[0]);
        if ((e0 > 0 || e1 > 0 || e2 > 0) && (e0 < 0 || e1 < 0 || e2 < 0)) return false;
        if (seg) set_point(seg, plane_crossing(plane, b.v[0], b.v[1], o0, o1));
        return true;
    }
    if (a.n == 2) {
        if (b.n == 1) {
            if (!point_on_segment(a, b.v[0])) return false;
            set_point(seg, b.v[0]);
            return true;
        }
        if (orient3d(a.v[0], a.v[1], b.v[0], b.v[1]) != 0) return false;  // skew lines
        for (int i = 0; i < 2; ++i) {
            const int axis = plane_axis(a.v[0], a.v[1], b.v[i]);
            if (axis >= 0) return coplanar_intersect(a, b, axis, seg);
        }
        return collinear_intersect(a, b, seg);
    }
    if (a.v[0] != b.v[0]) return false;
    set_point(seg, a.v[0]);
    return true;
}

bool degenerate_or_coplanar(const dvec3 p[3], const dvec3 q[3], Segment* seg)
{
    // All signs of one triangle against the other's plane are zero: either
    // that plane's triangle is degenerate (then all its orient3d vanish) or the
    // two are coplanar. reduce() tells which.
    return shapes_intersect(reduce(p), reduce(q), seg);
}

// --- the main case: the planes cross -------------------------------------------

/// The canonical lone corner of a triangle whose corner signs s against the
/// other plane are neither all equal and nonzero nor all zero: index k such
/// that corner k is on one (closed) side and the other two on the other
/// (closed) side, with either corner k strictly off the plane, or corner k on
/// it and the other two strictly on one side. `flip` tells whether the other
/// plane must be reoriented to put corner k on the positive side (the others
/// then on the non-positive side).
inline int lone_corner(const int s[3], bool& flip)
{
    for (int k = 0; k < 3; ++k) {
        if (s[k] != 0 && s[(k + 1) % 3] != s[k] && s[(k + 2) % 3] != s[k]) {
            flip = s[k] < 0;
            return k;
        }
    }
    for (int k = 0; k < 3; ++k) {  // pattern (0, +, +) or (0, -, -)
        if (s[k] == 0) {
            flip = s[(k + 1) % 3] > 0;
            return k;
        }
    }
    assert(false);
    flip = false;
    return 0;
}

/// p and q are proper triangles, neither entirely on one side of the other's
/// plane, not coplanar. sp: signs of p's corners against q's plane, sq the
/// converse.
bool crossing_planes(const dvec3 p[3], const dvec3 q[3], const int sp[3], const int sq[3], const PlaneOrient& pp,
                     const PlaneOrient& pq, Segment* seg)
{
    // Relabel (as Guigue-Devillers): p = (a, b, c) with a alone on the positive
    // side of q's plane and b, c on the non-positive side (cyclic rotation of p;
    // q's plane is reoriented by swapping two corners of q if needed), then
    // q = (a2, b2, c2) likewise against p's plane (swapping b and c of p if
    // needed, which reorients p's plane and leaves the first condition intact).
    bool flip_p = false, flip_q = false;
    const int kp = lone_corner(sp, flip_p);
    int ip[3] = {kp, (kp + 1) % 3, (kp + 2) % 3};
    int qo[3] = {0, 1, 2};
    if (flip_p) std::swap(qo[1], qo[2]);
    const int sqo[3] = {sq[qo[0]], sq[qo[1]], sq[qo[2]]};
    const int kq = lone_corner(sqo, flip_q);
    const int iq[3] = {qo[kq], qo[(kq + 1) % 3], qo[(kq + 2) % 3]};
    if (flip_q) std::swap(ip[1], ip[2]);
    const dvec3 &a = p[ip[0]], &b = p[ip[1]], &c = p[ip[2]];
    const dvec3 &a2 = q[iq[0]], &b2 = q[iq[1]], &c2 = q[iq[2]];

    // p meets the line L = plane(p) n plane(q) in [j, i], i on edge ab and j on
    // ac; q meets it in [i2, j2], i2 on a2b2 and j2 on a2c2; positions t along L
    // oriented by n_p x n_q. With this labelling
    //   sign(t(i2) - t(i)) = orient3d(a, b, a2, b2),
    //   sign(t(j2) - t(j)) = orient3d(a, c, a2, c2),
    // also when corners lie on the other plane. The intervals overlap iff
    // t(i2) <= t(i) and t(j) <= t(j2).
    const int oi = orient3d(a, b, a2, b2);
    if (oi > 0) return false;
    const int oj = orient3d(a, c, a2, c2);
    if (oj < 0) return false;
    if (!seg) return true;

    // The overlap is [max(t(j), t(i2)), min(t(i), t(j2))]; the two endpoint
    // choices are exact too: sign(t(i2) - t(j)) = orient3d(a, c, a2, b2) and
    // sign(t(j2) - t(i)) = orient3d(a, b, a2, c2).
    const int sa = sp[ip[0]], sb = sp[ip[1]], sc = sp[ip[2]];
    const int sa2 = sq[iq[0]], sb2 = sq[iq[1]], sc2 = sq[iq[2]];
    const bool lower_is_j = orient3d(a, c, a2, b2) <= 0;
    const bool upper_is_i = orient3d(a, b, a2, c2) >= 0;
    const dvec3 lower = lower_is_j ? plane_crossing(pq, a, c, sa, sc) : plane_crossing(pp, a2, b2, sa2, sb2);
    dvec3 upper;
    if (lower_is_j && !upper_is_i && oj == 0)  // t(j) == t(j2)
        upper = lower;
    else if (!lower_is_j && upper_is_i && oi == 0)  // t(i2) == t(i)
        upper = lower;
    else
        upper = upper_is_i ? plane_crossing(pq, a, b, sa, sb) : plane_crossing(pp, a2, c2, sa2, sc2);
    *seg = {lower, upper};
    return true;
}

}  // namespace

bool triangles_intersect(const dvec3 p[3], const dvec3 q[3], Segment* segment)
{
    const PlaneOrient pp(p[0], p[1], p[2]);
    const int sq[3] = {pp(q[0]), pp(q[1]), pp(q[2])};
    if (sq[0] == sq[1] && sq[1] == sq[2]) {
        if (sq[0] != 0) return false;
        return degenerate_or_coplanar(p, q, segment);
    }
    const PlaneOrient pq(q[0], q[1], q[2]);
    const int sp[3] = {pq(p[0]), pq(p[1]), pq(p[2])};
    if (sp[0] == sp[1] && sp[1] == sp[2]) {
        if (sp[0] != 0) return false;
        return degenerate_or_coplanar(p, q, segment);
    }
    return crossing_planes(p, q, sp, sq, pp, pq, segment);
}

}  // namespace abcd::detail
