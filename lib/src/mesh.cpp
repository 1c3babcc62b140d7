// abcd: validation of caller meshes (see mesh.hpp).
#include "abcd/mesh.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "abcd/error.hpp"

namespace abcd {
namespace {

// a*b - c*d with Kahan's fma algorithm: relative error at most 2u (Jeannerod,
// Louvet and Muller, 2013), so the result is zero exactly when a*b == c*d.
double diff_of_products(double a, double b, double c, double d)
{
    const double w = c * d;
    const double e = std::fma(-c, d, w); // w - c*d, exact
    const double f = std::fma(a, b, -w); // a*b - w, rounded once
    return f + e;
}

// Zero area: the cross product of the two edge vectors is the zero vector.
// The edge vectors are differences of floats computed in double (exact unless
// two coordinates differ in magnitude by a factor of more than about 2^28),
// and each component of the cross product is zero exactly when its true value
// is, so for all practical meshes this is the exact predicate "the three
// corners are collinear".
// Keep in step with the copy in mesh_io.cpp, which counts the degenerate
// triangles of loaded meshes.
bool zero_area(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c)
{
    const double ux = double(b.x) - double(a.x), uy = double(b.y) - double(a.y), uz = double(b.z) - double(a.z);
    const double vx = double(c.x) - double(a.x), vy = double(c.y) - double(a.y), vz = double(c.z) - double(a.z);
    return diff_of_products(uy, vz, uz, vy) == 0.0 && diff_of_products(uz, vx, ux, vz) == 0.0 &&
           diff_of_products(ux, vy, uy, vx) == 0.0;
}

std::string prefix(std::string_view name)
{
    std::string s = "mesh '";
    s += name;
    s += "'";
    return s;
}

std::string coord(float v)
{
    if (std::isnan(v)) return "nan";
    return v > 0 ? "inf" : "-inf";
}

} // namespace

void validate(MeshView mesh, std::string_view name)
{
    if (mesh.triangles.empty()) {
        throw Error(prefix(name) + " has no triangles (" + std::to_string(mesh.positions.size()) +
                    " positions)");
    }
    const std::size_t n = mesh.positions.size();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            if (std::size_t(tri[k]) >= n) {
                throw Error(prefix(name) + ": triangle " + std::to_string(t) + " has index " +
                            std::to_string(tri[k]) + " but there are " + std::to_string(n) + " vertices");
            }
        }
    }
    static constexpr const char* axis[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3& p = mesh.positions[i];
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[k])) {
                throw Error(prefix(name) + ": position " + std::to_string(i) + " is " +
                            (std::isnan(p[k]) ? "NaN" : "infinite") + " (" + axis[k] + " = " + coord(p[k]) +
                            ")");
            }
        }
    }
    for (const glm::uvec3& tri : mesh.triangles) {
        if (!zero_area(mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z])) return;
    }
    throw Error(prefix(name) + ": every triangle is degenerate (zero area), all " +
                std::to_string(mesh.triangles.size()) + " of them");
}

} // namespace abcd
