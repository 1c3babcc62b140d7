// Whether a triangle of float positions has zero area, decided exactly:
// shared by validate() and the loader's count of degenerate triangles.
#pragma once

#include <cmath>

#include <glm/vec3.hpp>

namespace abcd::detail {

// a*b - c*d with Kahan's fma algorithm: relative error at most 2u (Jeannerod,
// Louvet and Muller, 2013), so the result is zero exactly when a*b == c*d.
inline double diff_of_products(double a, double b, double c, double d)
{
    const double w = c * d;
    const double e = std::fma(-c, d, w);  // w - c*d, exact
    const double f = std::fma(a, b, -w);  // a*b - w, rounded once
    return f + e;
}

// Zero area: the cross product of the two edge vectors is the zero vector.
// The edge vectors are differences of floats computed in double (exact unless
// two coordinates differ in magnitude by a factor of more than about 2^28),
// and each component of the cross product is zero exactly when its true value
// is, so for all practical meshes this is the exact predicate "the three
// corners are collinear".
inline bool zero_area(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c)
{
    const double ux = double(b.x) - double(a.x), uy = double(b.y) - double(a.y), uz = double(b.z) - double(a.z);
    const double vx = double(c.x) - double(a.x), vy = double(c.y) - double(a.y), vz = double(c.z) - double(a.z);
    return diff_of_products(uy, vz, uz, vy) == 0.0 && diff_of_products(uz, vx, ux, vz) == 0.0 &&
           diff_of_products(ux, vy, uy, vx) == 0.0;
}

// Doubles (MeshArrays of Float64): the same test; the edge differences can
// round, so a triangle this calls non-degenerate may still be a sliver,
// which is all validate() asks (one triangle that can hold a surface).
inline bool zero_area(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c)
{
    const glm::dvec3 u = b - a, v = c - a;
    return diff_of_products(u.y, v.z, u.z, v.y) == 0.0 && diff_of_products(u.z, v.x, u.x, v.z) == 0.0 &&
           diff_of_products(u.x, v.y, u.y, v.x) == 0.0;
}

}  // namespace abcd::detail
