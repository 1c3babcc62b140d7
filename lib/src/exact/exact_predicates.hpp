// abcd: exact orientation predicates (floating-point filter, exact fallback).
//
// orient3d and orient2d return the exact sign of their determinant for any
// finite double inputs. The common case is decided in double arithmetic by a
// semi-static filter in the style of Shewchuk ("Adaptive Precision
// Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997):
// the determinant is evaluated in doubles together with its permanent (the
// same expression with every term replaced by its absolute value), and the
// sign is certain when |det| exceeds a rigorous bound C * permanent on the
// rounding error. Only when it does not (the inputs are degenerate or very
// nearly so, or the numbers are far outside the usual range) does the
// out-of-line exact path run (exact_predicates.cpp): trivial exact zeros
// first (repeated points, a coordinate shared by all points), then
// floating-point expansions (exact when the coordinate differences are exact,
// with a certified tail correction when they are not), and GMP only for what
// is left (true zeros with inexact differences, extreme magnitudes).
//
// The filter needs IEEE double arithmetic with round-to-nearest and no
// value-changing optimisations: -ffast-math (or -Ofast) would break it.
// Contraction of a*b+c into an fma only removes roundings and keeps the
// bounds valid.
#pragma once

#include <cmath>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#if defined(__FAST_MATH__)
#error "abcd's exact predicates need IEEE floating point: do not compile with -ffast-math"
#endif

namespace abcd::detail {

// --- the error bounds -------------------------------------------------------
//
// u = 2^-53 is the unit roundoff of double (half an ulp of 1). Shewchuk proves
// (Section 4.3 of the paper above) that for an orient2d evaluated as
//     (acx*bcy - acy*bcx), acx = ax - cx, ...      with permanent
//     |acx*bcy| + |acy*bcx|
// the rounding error is at most (3 + 16u) u * permanent ("ccwerrboundA"), and
// for an orient3d evaluated as a sum of three terms x_k * (2x2 minor), every
// input a difference of two coordinates, it is at most (7 + 56u) u * permanent
// ("o3derrboundA"). Both bounds are stated for the computed permanent and
// cover the rounding of the final addition, because that error is relative to
// the computed |det| itself. We round the constants up to 4u and 8u (powers of
// two, so C * permanent is exact): the extra u * permanent of slack covers the
// rounding of the bound's own evaluation.
//
// Shewchuk's analysis assumes no underflow. With gradual underflow every
// product can carry an extra absolute error of at most 2^-1075 (half the
// smallest subnormal); sums and differences of doubles are exact when their
// result is subnormal. In orient2d that adds at most 2 * 2^-1075; in orient3d a
// minor's underflow error is multiplied by the outer factor |x_k|, so the
// extra error is below 3 * 2^-1074 * (1 + |x_0| + |x_1| + |x_2|). The filter
// adds 2^-1000 * (1 + sum |x_k|) (2^-1000 for orient2d) to the bound: far more
// than needed, always a normal number (no slow subnormal arithmetic), and
// still negligible next to any determinant that is not itself below 1e-300.
//
// Overflow: if a difference or a product overflows, the permanent is +inf or
// NaN (inf * 0), the comparisons below are false and the exact path decides.
// A finite permanent bounds the magnitude of every partial result of the
// determinant, so a finite permanent means a finite, meaningful det.
inline constexpr double kO2dErrBound = 0x1p-51;  // 4u  >= (3 + 16u) u
inline constexpr double kO3dErrBound = 0x1p-50;  // 8u  >= (7 + 56u) u
inline constexpr double kUnderflowGuard = 0x1p-1000;

/// Out-of-line exact evaluation (floating-point expansions or GMP). Called only
/// when the filter cannot decide.
int orient3d_exact(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d);
int orient2d_exact(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c);

/// Counts of the slow paths the calling thread took, for the tests that
/// check a case took the path it was built for.
struct PredicateStats {
    std::uint64_t orient3d_exact = 0;  ///< orient3d calls the filter could not decide
    std::uint64_t orient3d_gmp = 0;    ///< ... of which the expansions could not decide either (GMP)
    std::uint64_t orient2d_exact = 0;
    std::uint64_t orient2d_gmp = 0;
    std::uint64_t crossing_exact = 0;  ///< crossing parameters computed exactly (ill-conditioned)
};
PredicateStats predicate_stats();

/// orient3d(a, b, c, .) for a fixed plane a, b, c: the minors of b - a and c - a
/// (the plane's normal) and their permanents are computed once, so each query
/// costs 3 subtractions, 6 multiplications and a few additions. The answers are
/// those of orient3d(a, b, c, d) (orient3d is this class; both are exact).
class PlaneOrient {
public:
    PlaneOrient(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) : a_(a), b_(b), c_(c)
    {
        const glm::dvec3 u = b - a, v = c - a;
        const double t0 = u.y * v.z, t1 = u.z * v.y;
        const double t2 = u.z * v.x, t3 = u.x * v.z;
        const double t4 = u.x * v.y, t5 = u.y * v.x;
        m_ = {t0 - t1, t2 - t3, t4 - t5};
        mabs_ = {std::fabs(t0) + std::fabs(t1), std::fabs(t2) + std::fabs(t3), std::fabs(t4) + std::fabs(t5)};
    }

    /// Exact sign of det(b - a, c - a, d - a): +1 when d lies on the side the
    /// normal (b - a) x (c - a) points to, -1 on the other side, 0 on the plane.
    int operator()(const glm::dvec3& d) const
    {
        double err;
        const double det = value(d, err);
        if (det > err) return 1;
        if (-det > err) return -1;
        return orient3d_exact(a_, b_, c_, d);
    }

    /// The filter's double value of det(b - a, c - a, d - a) and in `err` its
    /// threshold: |value| > err certifies the sign, and |value - det| <= 2 err
    /// always (the final rounding adds at most u |value| to the bound above).
    double value(const glm::dvec3& d, double& err) const
    {
        const glm::dvec3 w = d - a_;
        const double det = w.x * m_.x + w.y * m_.y + w.z * m_.z;
        const double ax = std::fabs(w.x), ay = std::fabs(w.y), az = std::fabs(w.z);
        const double perm = ax * mabs_.x + ay * mabs_.y + az * mabs_.z;
        err = kO3dErrBound * perm + kUnderflowGuard * (1.0 + ax + ay + az);
        return det;
    }

    /// Where segment x-y crosses the plane, as the parameter t of x + t (y - x),
    /// for x and y strictly on opposite sides: computed in doubles when that is
    /// accurate to 2^-40, exactly (then rounded) when not.
    double crossing(const glm::dvec3& x, const glm::dvec3& y) const;

    /// The double normal (b - a) x (c - a).
    const glm::dvec3& normal() const { return m_; }

private:
    glm::dvec3 a_, b_, c_;
    glm::dvec3 m_;     // minors of (b - a, c - a): the normal
    glm::dvec3 mabs_;  // their permanents
};

/// Exact sign of det(b - a, c - a, d - a) (CGAL's orientation(a, b, c, d)):
/// +1 when d is on the positive side of the plane a, b, c (where
/// (b - a) x (c - a) points), i.e. a, b, c appear counterclockwise seen from d.
/// Note: Shewchuk's orient3d has the opposite sign.
inline int orient3d(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d)
{
    return PlaneOrient(a, b, c)(d);
}

/// The filter's double value of det(b - a, c - a) and in `err` its threshold:
/// |value| > err certifies the sign, and |value - det| <= 2 err always.
inline double orient2d_value(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, double& err)
{
    const double acx = a.x - c.x, bcx = b.x - c.x;
    const double acy = a.y - c.y, bcy = b.y - c.y;
    const double l = acx * bcy, r = acy * bcx;
    err = kO2dErrBound * (std::fabs(l) + std::fabs(r)) + kUnderflowGuard;
    return l - r;
}

/// Exact sign of det(b - a, c - a): +1 when a, b, c turn counterclockwise.
inline int orient2d(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c)
{
    double err;
    const double det = orient2d_value(a, b, c, err);
    if (det > err) return 1;
    if (-det > err) return -1;
    return orient2d_exact(a, b, c);
}

/// Where segment x-y crosses the line a-b (x and y strictly on opposite
/// sides), as the parameter t of x + t (y - x): in doubles when that is
/// accurate to 2^-40, exactly (then rounded) when not.
double line_crossing(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& x, const glm::dvec2& y);

}  // namespace abcd::detail
