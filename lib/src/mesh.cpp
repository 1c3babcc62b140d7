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

std::string coord(double v)
{
    if (std::isnan(v)) return "nan";
    return v > 0 ? "inf" : "-inf";
}

}  // namespace

std::span<const glm::uvec3> TriangleArray::packed() const
{
    if (type != IndexType::UInt32 || step() != sizeof(glm::uvec3) ||
        reinterpret_cast<std::uintptr_t>(data) % alignof(glm::uvec3) != 0)
        return {};
    return {static_cast<const glm::uvec3*>(data), count};
}

void validate(const MeshArrays& mesh, std::string_view name)
{
    if (mesh.triangles.size() == 0) {
        throw InputError(prefix(name) + " has no triangles (" + std::to_string(mesh.positions.size()) + " positions)");
    }
    if (mesh.positions.data == nullptr || mesh.triangles.data == nullptr)
        throw InputError(prefix(name) + ": a null array pointer with a non-zero count");
    const std::size_t n = mesh.positions.size();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            if (std::size_t(tri[k]) >= n) {
                throw InputError(prefix(name) + ": triangle " + std::to_string(t) + " has index " +
                                 std::to_string(tri[k]) + " but there are " + std::to_string(n) + " vertices");
            }
        }
    }
    static constexpr const char* axis[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 p = mesh.positions[i];
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[k])) {
                throw InputError(prefix(name) + ": position " + std::to_string(i) + " is " +
                                 (std::isnan(p[k]) ? "NaN" : "infinite") + " (" + axis[k] + " = " + coord(p[k]) + ")");
            }
        }
    }
    const bool floats = mesh.positions.type == CoordinateType::Float32;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const glm::dvec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
        const bool zero =
            floats ? detail::zero_area(glm::vec3(a), glm::vec3(b), glm::vec3(c)) : detail::zero_area(a, b, c);
        if (!zero) return;
    }
    throw InputError(prefix(name) + ": every triangle is degenerate (zero area), all " +
                     std::to_string(mesh.triangles.size()) + " of them");
}

}  // namespace abcd
