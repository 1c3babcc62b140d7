// abcd: the exact stages of orient3d / orient2d (see exact_predicates.hpp).
//
// Reached only when the floating-point filter cannot decide. Cheapest first:
//
// 0. Exact zeros that need no arithmetic: two equal points (shared vertices
//    and edges), or one coordinate equal in all points (axis-aligned coplanar
//    or collinear contact: a zero column of differences).
// 1. Floating-point expansions (Shewchuk's error-free transformations, in the
//    spirit of his adaptive stages B and C). The coordinate differences are
//    computed with TwoSum as a rounded value x~ and an exact tail t
//    (x = x~ + t, |t| <= u |x~|, u = 2^-53). With every nonzero x~ in
//    [2^-250, 2^250], the determinant B of the rounded differences is
//    evaluated exactly as a sum of doubles (TwoProduct, Grow-Expansion): a
//    nonzero x~ >= 2^-250 is a multiple of 2^-302, so every exact product of
//    three is a multiple of 2^-906, a normal number, and nothing overflows.
//    - All tails zero (grid-like, axis-aligned, small-integer inputs: the
//      usual source of exact zeros): B is the determinant. Done.
//    - Otherwise det = B + F + S, F the terms linear in the tails, S the rest.
//      F is evaluated in doubles (F~) and B + F~ summed exactly; the sign is
//      certain when |B + F~| exceeds the bound on |S| + |F - F~| derived
//      below. This decides the nearly-but-not-exactly degenerate inputs
//      (coordinates rounded after a transform) without GMP.
//    No heap allocation, a few hundred flops at most.
// 2. GMP for everything else (true zeros with inexact differences, extreme
//    magnitudes). Doubles convert exactly to GMP numbers: for signs all
//    coordinates of one call are scaled to integers by a common power of two
//    (mpz_class, which avoids the gcds of rationals); the crossing parameters
//    use mpq_class. Nothing is rounded.
#include "exact/exact_predicates.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

#include <gmpxx.h>

namespace abcd::detail {

namespace {

// Per thread, so that counting shares no cache line between threads; on
// paths that cost hundreds of flops or GMP's allocations an increment is
// free.
thread_local PredicateStats t_stats;

/// Knuth's TwoSum: s + e == a + b exactly, s = fl(a + b).
inline void two_sum(double a, double b, double& s, double& e)
{
    s = a + b;
    const double bv = s - a;
    const double av = s - bv;
    e = (a - av) + (b - bv);
}

/// TwoProduct: p + e == a * b exactly (no overflow, no underflow).
inline void two_product(double a, double b, double& p, double& e)
{
    p = a * b;
#if defined(__FMA__) || defined(__FP_FAST_FMA)
    e = std::fma(a, b, -p);
#else
    // Dekker's product with Veltkamp's split into 26-bit halves. All partial
    // products are exact, so fma contraction cannot change them (and without
    // an fma instruction the compiler cannot contract the split).
    constexpr double splitter = 134217729.0;  // 2^27 + 1
    const double ca = splitter * a, cb = splitter * b;
    const double ahi = ca - (ca - a), alo = a - ahi;
    const double bhi = cb - (cb - b), blo = b - bhi;
    const double err1 = p - ahi * bhi;
    const double err2 = err1 - alo * bhi;
    const double err3 = err2 - ahi * blo;
    e = alo * blo - err3;
#endif
}

/// Adds b to the expansion e[0..n) (nonoverlapping, increasing magnitude, no
/// zeros) in place (Shewchuk's Grow-Expansion with zero elimination); returns
/// the new length, at most n + 1.
inline int grow_expansion(double* e, int n, double b)
{
    double q = b;
    int m = 0;
    for (int i = 0; i < n; ++i) {
        double s, t;
        two_sum(q, e[i], s, t);
        q = s;
        if (t != 0.0) e[m++] = t;
    }
    if (q != 0.0) e[m++] = q;
    return m;
}

/// The sign of an expansion is the sign of its largest component.
inline int expansion_sign(const double* e, int n) { return n == 0 ? 0 : (e[n - 1] > 0.0 ? 1 : -1); }

/// b - a as its rounded value d and exact tail t (b - a == d + t); whether d
/// is zero or within [2^-250, 2^250] (the expansions' range).
inline bool split_difference(double b, double a, double& d, double& t)
{
    two_sum(b, -a, d, t);
    const double m = std::fabs(d);
    return d == 0.0 || (m >= 0x1p-250 && m <= 0x1p250);
}

/// Tails must be zero or >= 2^-300 for the double evaluation of the tail terms
/// to be free of underflow (every product there is then >= 2^-800).
inline bool tail_ok(double t) { return t == 0.0 || std::fabs(t) >= 0x1p-300; }

// Stage C bounds. With x = x~ + t, |t| <= u|x~|, and P~ the permanent of the
// rounded differences:
// orient3d: each of the 6 terms x1 x2 x3 has higher-order tail terms of at most
//   (3u^2 + u^3)|x~1 x~2 x~3|, so |S| <= (3u^2 + u^3) P~; F has 18 products,
//   each at most u |x~1 x~2 x~3| of its term (sum <= 3u P~), and each passes
//   through at most 9 roundings in the evaluation below, so
//   |F - F~| <= (27u^2 + O(u^3)) P~. With P~ <= (1 + 5u) P (the permanent as
//   the filter computes it) and |B + F~| >= (1 - 2u) |top component|, a top
//   component above 64 u^2 P = 2^-100 P decides.
// orient2d: |S| <= u^2 P~, |F - F~| <= 3u * 2u P~, total 7u^2 P~: the same
//   2^-100 P is ample.
inline constexpr double kStageCBound = 0x1p-100;

/// Adds the exact product sign * x * y * z to the expansion.
inline int add_triple(double* e, int n, double x, double y, double z, bool negate)
{
    if (x == 0.0 || y == 0.0 || z == 0.0) return n;
    double h, l;
    two_product(y, z, h, l);
    double h1, l1;
    two_product(x, h, h1, l1);
    n = grow_expansion(e, n, negate ? -h1 : h1);
    if (l1 != 0.0) n = grow_expansion(e, n, negate ? -l1 : l1);
    if (l != 0.0) {
        double h2, l2;
        two_product(x, l, h2, l2);
        n = grow_expansion(e, n, negate ? -h2 : h2);
        if (l2 != 0.0) n = grow_expansion(e, n, negate ? -l2 : l2);
    }
    return n;
}

[[maybe_unused]] inline bool finite(const glm::dvec3& p)
{
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
[[maybe_unused]] inline bool finite(const glm::dvec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

/// The doubles x[i] as integers z[i] with x[i] = z[i] * 2^e for one common
/// exponent e (exact: a double is a 53-bit integer times a power of two). The
/// determinants are homogeneous, so their sign is that of the integer ones, and
/// integer arithmetic avoids the gcds of rationals.
template <int N>
void to_common_integers(const double (&x)[N], mpz_class (&z)[N])
{
    double m[N];
    int e[N];
    int emin = std::numeric_limits<int>::max();
    for (int i = 0; i < N; ++i) {
        assert(std::isfinite(x[i]) && "the exact predicates need finite coordinates");
        e[i] = 0;
        m[i] = 0.0;
        if (x[i] == 0.0) continue;
        m[i] = std::ldexp(std::frexp(x[i], &e[i]), 53);  // an integer, |m| < 2^53
        e[i] -= 53;
        emin = std::min(emin, e[i]);
    }
    for (int i = 0; i < N; ++i) {
        z[i] = m[i];  // exact: m[i] is an integer-valued double
        if (m[i] != 0.0) mpz_mul_2exp(z[i].get_mpz_t(), z[i].get_mpz_t(), static_cast<mp_bitcnt_t>(e[i] - emin));
    }
}

/// det(b - a, c - a, d - a) in rationals: doubles convert exactly, nothing rounds.
mpq_class det3(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d)
{
    assert(finite(a) && finite(b) && finite(c) && finite(d) && "orient3d needs finite coordinates");
    const mpq_class ax(a.x), ay(a.y), az(a.z);
    const mpq_class ux = mpq_class(b.x) - ax, uy = mpq_class(b.y) - ay, uz = mpq_class(b.z) - az;
    const mpq_class vx = mpq_class(c.x) - ax, vy = mpq_class(c.y) - ay, vz = mpq_class(c.z) - az;
    const mpq_class wx = mpq_class(d.x) - ax, wy = mpq_class(d.y) - ay, wz = mpq_class(d.z) - az;
    return wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
}

/// det(b - a, c - a) in rationals.
mpq_class det2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c)
{
    assert(finite(a) && finite(b) && finite(c) && "orient2d needs finite coordinates");
    const mpq_class ax(a.x), ay(a.y);
    return (mpq_class(b.x) - ax) * (mpq_class(c.y) - ay) - (mpq_class(b.y) - ay) * (mpq_class(c.x) - ax);
}

/// The crossing parameter t = Dx / (Dx - Dy) of two determinants of opposite
/// exact signs, from their double values dx, dy and filter thresholds ex, ey,
/// when its error is below about 2^-40: with |dx - Dx| <= 2 ex and
/// |dy - Dy| <= 2 ey, |t - T| <= 2 (ex + ey) / (|Dx| + |Dy|).
inline bool fast_parameter(double dx, double ex, double dy, double ey, double& t)
{
    const double den = std::fabs(dx) + std::fabs(dy);
    if (!(2.0 * (ex + ey) <= 0x1p-40 * den)) return false;  // also false for inf / NaN
    t = std::fabs(dx) / den;
    return true;
}

/// The same, exactly from the exact values (rounded once at the end).
double exact_parameter(const mpq_class& dx, const mpq_class& dy)
{
    ++t_stats.crossing_exact;
    const mpq_class den = dx - dy;
    if (sgn(den) == 0) return 0.5;  // not a crossing (callers exclude it)
    const mpq_class t = dx / den;
    return t.get_d();
}

}  // namespace

int orient3d_exact(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d)
{
    ++t_stats.orient3d_exact;
    if (a == b || a == c || a == d || b == c || b == d || c == d) return 0;
    for (int k = 0; k < 3; ++k)
        if (a[k] == b[k] && a[k] == c[k] && a[k] == d[k]) return 0;

    double u[3], v[3], w[3], tu[3], tv[3], tw[3];
    bool in_range = true, exact = true, tails_ok = true;
    for (int k = 0; k < 3; ++k) {
        in_range = split_difference(b[k], a[k], u[k], tu[k]) && in_range;
        in_range = split_difference(c[k], a[k], v[k], tv[k]) && in_range;
        in_range = split_difference(d[k], a[k], w[k], tw[k]) && in_range;
        exact = exact && tu[k] == 0.0 && tv[k] == 0.0 && tw[k] == 0.0;
        tails_ok = tails_ok && tail_ok(tu[k]) && tail_ok(tv[k]) && tail_ok(tw[k]);
    }
    if (in_range && tails_ok) {
        // Stage B: det(u~, v~, w~) = sum_k w_k (u_{k+1} v_{k+2} - u_{k+2} v_{k+1})
        // exactly: six products of three doubles, each at most four doubles.
        double e[40];
        int n = 0;
        for (int k = 0; k < 3; ++k) {
            const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            n = add_triple(e, n, w[k], u[k1], v[k2], false);
            n = add_triple(e, n, w[k], u[k2], v[k1], true);
        }
        if (exact) return expansion_sign(e, n);
        // Stage C: add the terms linear in the tails, evaluated in doubles.
        double f = 0.0, perm = 0.0;
        for (int k = 0; k < 3; ++k) {
            const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            const double m = u[k1] * v[k2] - u[k2] * v[k1];
            const double dm = (tu[k1] * v[k2] + u[k1] * tv[k2]) - (tu[k2] * v[k1] + u[k2] * tv[k1]);
            f += tw[k] * m + w[k] * dm;
            perm += std::fabs(w[k]) * (std::fabs(u[k1] * v[k2]) + std::fabs(u[k2] * v[k1]));
        }
        n = grow_expansion(e, n, f);
        if (n > 0 && std::fabs(e[n - 1]) > kStageCBound * perm) return expansion_sign(e, n);
    }

    ++t_stats.orient3d_gmp;
    const double x[12] = {a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z};
    mpz_class z[12];
    to_common_integers(x, z);
    const mpz_class ux = z[3] - z[0], uy = z[4] - z[1], uz = z[5] - z[2];
    const mpz_class vx = z[6] - z[0], vy = z[7] - z[1], vz = z[8] - z[2];
    const mpz_class wx = z[9] - z[0], wy = z[10] - z[1], wz = z[11] - z[2];
    const mpz_class det = wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
    return sgn(det) > 0 ? 1 : (sgn(det) < 0 ? -1 : 0);
}

int orient2d_exact(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c)
{
    ++t_stats.orient2d_exact;
    if (a == b || a == c || b == c) return 0;
    if ((a.x == b.x && a.x == c.x) || (a.y == b.y && a.y == c.y)) return 0;

    double u[2], v[2], tu[2], tv[2];
    bool in_range = true, exact = true, tails_ok = true;
    for (int k = 0; k < 2; ++k) {
        in_range = split_difference(b[k], a[k], u[k], tu[k]) && in_range;
        in_range = split_difference(c[k], a[k], v[k], tv[k]) && in_range;
        exact = exact && tu[k] == 0.0 && tv[k] == 0.0;
        tails_ok = tails_ok && tail_ok(tu[k]) && tail_ok(tv[k]);
    }
    if (in_range && tails_ok) {
        // Stage B: u~0 v~1 - u~1 v~0 exactly.
        double e[8];
        int n = 0;
        double h, l;
        two_product(u[0], v[1], h, l);
        if (l != 0.0) n = grow_expansion(e, n, l);
        if (h != 0.0) n = grow_expansion(e, n, h);
        two_product(u[1], v[0], h, l);
        if (l != 0.0) n = grow_expansion(e, n, -l);
        if (h != 0.0) n = grow_expansion(e, n, -h);
        if (exact) return expansion_sign(e, n);
        // Stage C.
        const double f = (tu[0] * v[1] + u[0] * tv[1]) - (tu[1] * v[0] + u[1] * tv[0]);
        const double perm = std::fabs(u[0] * v[1]) + std::fabs(u[1] * v[0]);
        n = grow_expansion(e, n, f);
        if (n > 0 && std::fabs(e[n - 1]) > kStageCBound * perm) return expansion_sign(e, n);
    }

    ++t_stats.orient2d_gmp;
    const double x[6] = {a.x, a.y, b.x, b.y, c.x, c.y};
    mpz_class z[6];
    to_common_integers(x, z);
    const mpz_class det = (z[2] - z[0]) * (z[5] - z[1]) - (z[3] - z[1]) * (z[4] - z[0]);
    return sgn(det) > 0 ? 1 : (sgn(det) < 0 ? -1 : 0);
}

double PlaneOrient::crossing(const glm::dvec3& x, const glm::dvec3& y) const
{
    double ex, ey;
    const double dx = value(x, ex), dy = value(y, ey);
    double t;
    if (fast_parameter(dx, ex, dy, ey, t)) return t;
    return exact_parameter(det3(a_, b_, c_, x), det3(a_, b_, c_, y));
}

double line_crossing(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& x, const glm::dvec2& y)
{
    double ex, ey;
    const double dx = orient2d_value(a, b, x, ex), dy = orient2d_value(a, b, y, ey);
    double t;
    if (fast_parameter(dx, ex, dy, ey, t)) return t;
    return exact_parameter(det2(a, b, x), det2(a, b, y));
}

PredicateStats predicate_stats() { return t_stats; }

}  // namespace abcd::detail
