// abcd: the exact stages of orient3d / orient2d (see exact_predicates.hpp).
//
// Reached only when the floating-point filter cannot decide. Two exact
// methods, cheapest first:
//
// 1. Floating-point expansions (Shewchuk's error-free transformations). When
//    every coordinate difference is computed exactly in double (checked with
//    TwoSum: true for the grid-like, shared-vertex and axis-aligned inputs
//    that make a determinant exactly zero) and every nonzero difference lies
//    in [2^-250, 2^250], the determinant is a sum of products of exact doubles
//    and is evaluated exactly as a sum of doubles with TwoProduct and
//    Grow-Expansion. The range keeps every partial result free of overflow and
//    of underflow: a nonzero difference >= 2^-250 is a multiple of 2^-302, so
//    every exact product of three is a multiple of 2^-906, a normal number.
//    No heap allocation, a few hundred flops at most.
// 2. GMP for everything else. Doubles convert exactly to GMP numbers (mpq_class
//    directly; for the signs we scale all coordinates of one call to integers
//    by a common power of two, mpz_class, which avoids the rationals' gcds) and
//    the determinant is then computed without any rounding.
#include "exact_predicates.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <limits>

#include <gmpxx.h>

namespace abcd::detail {

namespace {

std::atomic<std::uint64_t> g_o3d_exact{0}, g_o3d_gmp{0}, g_o2d_exact{0}, g_o2d_gmp{0}, g_crossing_exact{0};

/// Knuth's TwoSum: s + e == a + b exactly, s = fl(a + b).
inline void two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bv = s - a;
    const double av = s - bv;
    e = (a - av) + (b - bv);
}

/// TwoProduct: p + e == a * b exactly (no overflow, no underflow).
inline void two_product(double a, double b, double& p, double& e) {
    p = a * b;
#if defined(__FMA__) || defined(__FP_FAST_FMA)
    e = std::fma(a, b, -p);
#else
    // Dekker's product with Veltkamp's split into 26-bit halves. All partial
    // products are exact, so fma contraction cannot change them (and without
    // an fma instruction the compiler cannot contract the split).
    constexpr double splitter = 134217729.0; // 2^27 + 1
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
inline int grow_expansion(double* e, int n, double b) {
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

/// Whether b - a is exact in double and, if nonzero, within [2^-250, 2^250].
inline bool exact_difference(double b, double a, double& d) {
    double t;
    two_sum(b, -a, d, t);
    const double m = std::fabs(d);
    return t == 0.0 && (d == 0.0 || (m >= 0x1p-250 && m <= 0x1p250));
}

/// Adds the exact product sign * x * y * z to the expansion.
inline int add_triple(double* e, int n, double x, double y, double z, bool negate) {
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

[[maybe_unused]] inline bool finite(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
[[maybe_unused]] inline bool finite(const glm::dvec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }


/// The doubles x[i] as integers z[i] with x[i] = z[i] * 2^e for one common
/// exponent e (exact: a double is a 53-bit integer times a power of two). The
/// determinants are homogeneous, so their sign is that of the integer ones, and
/// integer arithmetic avoids the gcds of rationals.
template <int N>
void to_common_integers(const double (&x)[N], mpz_class (&z)[N]) {
    double m[N];
    int e[N];
    int emin = std::numeric_limits<int>::max();
    for (int i = 0; i < N; ++i) {
        assert(std::isfinite(x[i]) && "the exact predicates need finite coordinates");
        e[i] = 0;
        m[i] = 0.0;
        if (x[i] == 0.0) continue;
        m[i] = std::ldexp(std::frexp(x[i], &e[i]), 53); // an integer, |m| < 2^53
        e[i] -= 53;
        emin = std::min(emin, e[i]);
    }
    for (int i = 0; i < N; ++i) {
        z[i] = m[i]; // exact: m[i] is an integer-valued double
        if (m[i] != 0.0) mpz_mul_2exp(z[i].get_mpz_t(), z[i].get_mpz_t(), static_cast<mp_bitcnt_t>(e[i] - emin));
    }
}

/// det(b - a, c - a, d - a) in rationals: doubles convert exactly, nothing rounds.
mpq_class det3(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
    assert(finite(a) && finite(b) && finite(c) && finite(d) && "orient3d needs finite coordinates");
    const mpq_class ax(a.x), ay(a.y), az(a.z);
    const mpq_class ux = mpq_class(b.x) - ax, uy = mpq_class(b.y) - ay, uz = mpq_class(b.z) - az;
    const mpq_class vx = mpq_class(c.x) - ax, vy = mpq_class(c.y) - ay, vz = mpq_class(c.z) - az;
    const mpq_class wx = mpq_class(d.x) - ax, wy = mpq_class(d.y) - ay, wz = mpq_class(d.z) - az;
    return wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
}

/// det(b - a, c - a) in rationals.
mpq_class det2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    assert(finite(a) && finite(b) && finite(c) && "orient2d needs finite coordinates");
    const mpq_class ax(a.x), ay(a.y);
    return (mpq_class(b.x) - ax) * (mpq_class(c.y) - ay) - (mpq_class(b.y) - ay) * (mpq_class(c.x) - ax);
}

/// The crossing parameter t = dx / (dx - dy) of values of opposite exact signs,
/// from their double values and error bounds, when its error is below 2^-40:
/// with |dx - Dx| <= ex and |dy - Dy| <= ey, |t - T| <= (ex + ey) / (|Dx| + |Dy|).
inline bool fast_parameter(double dx, double ex, double dy, double ey, double& t) {
    const double den = std::fabs(dx) + std::fabs(dy);
    if (!(ex + ey <= 0x1p-40 * den)) return false; // also false for inf / NaN
    t = std::fabs(dx) / den;
    return true;
}

/// The same, exactly from the exact values (rounded once at the end).
double exact_parameter(const mpq_class& dx, const mpq_class& dy) {
    g_crossing_exact.fetch_add(1, std::memory_order_relaxed);
    const mpq_class den = dx - dy;
    if (sgn(den) == 0) return 0.5; // not a crossing (callers exclude it)
    const mpq_class t = dx / den;
    return t.get_d();
}

} // namespace

int orient3d_exact(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
    g_o3d_exact.fetch_add(1, std::memory_order_relaxed);
    // Cheap exact zeros: two equal points (a shared vertex or edge), or all
    // four points with the same x, y or z (axis-aligned coplanar contact: a
    // zero column of differences, whatever the other differences are).
    if (a == b || a == c || a == d || b == c || b == d || c == d) return 0;
    for (int k = 0; k < 3; ++k)
        if (a[k] == b[k] && a[k] == c[k] && a[k] == d[k]) return 0;
    double u[3], v[3], w[3];
    bool exact = true;
    for (int k = 0; k < 3; ++k) {
        exact = exact_difference(b[k], a[k], u[k]) && exact;
        exact = exact_difference(c[k], a[k], v[k]) && exact;
        exact = exact_difference(d[k], a[k], w[k]) && exact;
    }
    if (exact) {
        // det(u, v, w) = sum_k w_k (u_{k+1} v_{k+2} - u_{k+2} v_{k+1}):
        // six products of three doubles, each at most four doubles exactly.
        double e[32];
        int n = 0;
        for (int k = 0; k < 3; ++k) {
            const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            n = add_triple(e, n, w[k], u[k1], v[k2], false);
            n = add_triple(e, n, w[k], u[k2], v[k1], true);
        }
        return expansion_sign(e, n);
    }

    g_o3d_gmp.fetch_add(1, std::memory_order_relaxed);
    const double x[12] = {a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z};
    mpz_class z[12];
    to_common_integers(x, z);
    const mpz_class ux = z[3] - z[0], uy = z[4] - z[1], uz = z[5] - z[2];
    const mpz_class vx = z[6] - z[0], vy = z[7] - z[1], vz = z[8] - z[2];
    const mpz_class wx = z[9] - z[0], wy = z[10] - z[1], wz = z[11] - z[2];
    const mpz_class det = wx * (uy * vz - uz * vy) + wy * (uz * vx - ux * vz) + wz * (ux * vy - uy * vx);
    return sgn(det) > 0 ? 1 : (sgn(det) < 0 ? -1 : 0);
}

int orient2d_exact(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    g_o2d_exact.fetch_add(1, std::memory_order_relaxed);
    if (a == b || a == c || b == c) return 0;
    if ((a.x == b.x && a.x == c.x) || (a.y == b.y && a.y == c.y)) return 0;
    double u[2], v[2];
    bool exact = true;
    for (int k = 0; k < 2; ++k) {
        exact = exact_difference(b[k], a[k], u[k]) && exact;
        exact = exact_difference(c[k], a[k], v[k]) && exact;
    }
    if (exact) {
        double e[8];
        int n = 0;
        double h, l;
        if (u[0] != 0.0 && v[1] != 0.0) {
            two_product(u[0], v[1], h, l);
            n = grow_expansion(e, n, h);
            if (l != 0.0) n = grow_expansion(e, n, l);
        }
        if (u[1] != 0.0 && v[0] != 0.0) {
            two_product(u[1], v[0], h, l);
            n = grow_expansion(e, n, -h);
            if (l != 0.0) n = grow_expansion(e, n, -l);
        }
        return expansion_sign(e, n);
    }

    g_o2d_gmp.fetch_add(1, std::memory_order_relaxed);
    const double x[6] = {a.x, a.y, b.x, b.y, c.x, c.y};
    mpz_class z[6];
    to_common_integers(x, z);
    const mpz_class det = (z[2] - z[0]) * (z[5] - z[1]) - (z[3] - z[1]) * (z[4] - z[0]);
    return sgn(det) > 0 ? 1 : (sgn(det) < 0 ? -1 : 0);
}

double PlaneOrient::crossing(const glm::dvec3& x, const glm::dvec3& y) const {
    double ex, ey;
    const double dx = value(x, ex), dy = value(y, ey);
    double t;
    if (fast_parameter(dx, ex, dy, ey, t)) return t;
    return exact_parameter(det3(a_, b_, c_, x), det3(a_, b_, c_, y));
}

double line_crossing(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& x, const glm::dvec2& y) {
    double ex, ey;
    const double dx = orient2d_value(a, b, x, ex), dy = orient2d_value(a, b, y, ey);
    double t;
    if (fast_parameter(dx, ex, dy, ey, t)) return t;
    return exact_parameter(det2(a, b, x), det2(a, b, y));
}

PredicateStats predicate_stats() {
    PredicateStats s;
    s.orient3d_exact = g_o3d_exact.load(std::memory_order_relaxed);
    s.orient3d_gmp = g_o3d_gmp.load(std::memory_order_relaxed);
    s.orient2d_exact = g_o2d_exact.load(std::memory_order_relaxed);
    s.orient2d_gmp = g_o2d_gmp.load(std::memory_order_relaxed);
    s.crossing_exact = g_crossing_exact.load(std::memory_order_relaxed);
    return s;
}

} // namespace abcd::detail
