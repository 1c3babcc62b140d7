// abcd: validation of caller meshes (see mesh.hpp).
#include "abcd/mesh.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "abcd/error.hpp"
#include "zero_area.hpp"

namespace abcd {
namespace {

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
        throw InputError(prefix(name) + " has no triangles (" + std::to_string(mesh.positions.size()) +
                    " positions)");
    }
    const std::size_t n = mesh.positions.size();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            if (std::size_t(tri[k]) >= n) {
                throw InputError(prefix(name) + ": triangle " + std::to_string(t) + " has index " +
                            std::to_string(tri[k]) + " but there are " + std::to_string(n) + " vertices");
            }
        }
    }
    static constexpr const char* axis[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3& p = mesh.positions[i];
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[k])) {
                throw InputError(prefix(name) + ": position " + std::to_string(i) + " is " +
                            (std::isnan(p[k]) ? "NaN" : "infinite") + " (" + axis[k] + " = " + coord(p[k]) +
                            ")");
            }
        }
    }
    for (const glm::uvec3& tri : mesh.triangles) {
        if (!detail::zero_area(mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z])) return;
    }
    throw InputError(prefix(name) + ": every triangle is degenerate (zero area), all " +
                std::to_string(mesh.triangles.size()) + " of them");
}

} // namespace abcd
