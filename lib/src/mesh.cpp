// abcd: validation of caller meshes (see mesh.hpp).
#include "abcd/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "abcd/error.hpp"
#include "exact/zero_area.hpp"
#include "mesh_checks.hpp"
#include "message.hpp"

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

void detail::check_closed(const MeshArrays& mesh, std::string_view name)
{
    // Each undirected edge (lo < hi) with its uses: +1 where a triangle
    // runs lo -> hi, -1 where it runs hi -> lo.
    struct Use {
        std::uint64_t edge;
        int direction;
        std::uint32_t triangle;
        bool operator<(const Use& o) const { return edge != o.edge ? edge < o.edge : triangle < o.triangle; }
    };
    std::vector<Use> uses;
    uses.reserve(mesh.triangles.size() * 3);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 c = mesh.triangles[t];
        if (c.x == c.y || c.y == c.z || c.z == c.x) continue;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = c[k], v = c[(k + 1) % 3];
            const std::uint64_t lo = std::min(u, v), hi = std::max(u, v);
            uses.push_back({lo << 32 | hi, u < v ? 1 : -1, static_cast<std::uint32_t>(t)});
        }
    }
    std::sort(uses.begin(), uses.end());
    struct Fault {
        std::size_t count = 0;
        std::string example;
    } open, crowded, flipped;
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        int sum = 0;
        for (; j < uses.size() && uses[j].edge == uses[i].edge; ++j) sum += uses[j].direction;
        const std::size_t n = j - i;
        Fault* fault = n == 1 ? &open : n > 2 ? &crowded : sum != 0 ? &flipped : nullptr;
        if (fault && fault->count++ == 0) {
            fault->example = "vertices " + std::to_string(uses[i].edge >> 32) + " and " +
                             std::to_string(uses[i].edge & 0xFFFFFFFFu) + ", triangle" + (n > 1 ? "s " : " ");
            for (std::size_t k = i; k < j && k < i + 4; ++k)
                fault->example += (k > i ? ", " : "") + std::to_string(uses[k].triangle);
            if (n > 4) fault->example += ", ...";
        }
        i = j;
    }
    if (open.count + crowded.count + flipped.count > 0) {
        std::string what;
        const auto add = [&](const Fault& f, const char* kind) {
            if (f.count == 0) return;
            what += (what.empty() ? "" : "; ") + std::to_string(f.count) + " " + kind + " (one: " + f.example + ")";
        };
        add(open, "boundary edges in one triangle only");
        add(crowded, "non-manifold edges in more than two triangles");
        add(flipped, "edges that two triangles run in the same direction (inconsistent orientation)");
        throw InputError(prefix(name) + " is not a closed, consistently oriented surface: " + what);
    }
}

void detail::check_encloses(double volume, std::string_view name)
{
    if (volume < 0.0)
        throw InputError(prefix(name) + " is inside out: its signed volume is " + detail::number(volume) +
                         " (reverse every triangle's corner order)");
    if (!(volume > 0.0))
        throw InputError(prefix(name) + " encloses no volume (its signed volume is " + detail::number(volume) + ")");
}

void validate_closed(const MeshArrays& mesh, std::string_view name)
{
    validate(mesh, name);
    detail::check_closed(mesh, name);
    // Closed and consistent: the signed volume (the divergence theorem over
    // its triangles) says whether it faces outward.
    double volume = 0.0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::uvec3 c = mesh.triangles[t];
        volume += glm::dot(mesh.positions[c.x], glm::cross(mesh.positions[c.y], mesh.positions[c.z])) / 6.0;
    }
    detail::check_encloses(volume, name);
}

}  // namespace abcd
