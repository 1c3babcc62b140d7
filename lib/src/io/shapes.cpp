// Procedural meshes (see shapes.hpp): flat grids, and closed shapes of
// revolution built from rings between two poles.
#include "abcd/shapes.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "abcd/error.hpp"

namespace abcd {
namespace {

constexpr int kMaxSide = 4096;  // a bound, so that a typo cannot ask for billions of triangles

void check_size(double value, const char* shape, const char* field)
{
    if (!(std::isfinite(value) && value > 0.0))
        throw Error(std::string(shape) + " " + field + "=" + std::to_string(value) + " must be positive");
}

void check_count(int value, int least, const char* shape, const char* field)
{
    if (value < least || value > kMaxSide)
        throw Error(std::string(shape) + " " + field + "=" + std::to_string(value) + " is outside " +
                    std::to_string(least) + ".." + std::to_string(kMaxSide));
}

// nx x nz vertices over [-sx/2, sx/2] x [-sz/2, sz/2] at y = 0; each quad
// split along the same diagonal, so that a tear along a row of vertices
// follows edges.
Mesh flat_grid(double sx, double sz, int nx, int nz)
{
    Mesh m;
    m.positions.reserve(std::size_t(nx) * nz);
    for (int i = 0; i < nx; ++i)
        for (int k = 0; k < nz; ++k)
            m.positions.emplace_back(static_cast<float>(sx * (double(i) / (nx - 1) - 0.5)), 0.0f,
                                     static_cast<float>(sz * (double(k) / (nz - 1) - 0.5)));
    m.triangles.reserve(2 * std::size_t(nx - 1) * (nz - 1));
    auto at = [nz](int i, int k) { return static_cast<unsigned>(i * nz + k); };
    for (int i = 0; i + 1 < nx; ++i)
        for (int k = 0; k + 1 < nz; ++k) {
            // (x, z) -> (x, z + dz) -> (x + dx, z + dz) turns counter-clockwise seen from +y.
            m.triangles.push_back({at(i, k), at(i, k + 1), at(i + 1, k + 1)});
            m.triangles.push_back({at(i, k), at(i + 1, k + 1), at(i + 1, k)});
        }
    return m;
}

struct Ring {
    double y, radius;
};

// A closed surface of revolution about y: a pole at top_y, `rings` from top
// to bottom, a pole at bottom_y; 2 segments (rings.size()) triangles.
Mesh lathe(double top_y, const std::vector<Ring>& rings, double bottom_y, int segments)
{
    Mesh m;
    m.positions.emplace_back(0.0f, static_cast<float>(top_y), 0.0f);
    for (const Ring& ring : rings)
        for (int s = 0; s < segments; ++s) {
            const double phi = 2.0 * std::numbers::pi * s / segments;
            m.positions.emplace_back(static_cast<float>(ring.radius * std::cos(phi)), static_cast<float>(ring.y),
                                     static_cast<float>(ring.radius * std::sin(phi)));
        }
    const auto bottom = static_cast<unsigned>(m.positions.size());
    m.positions.emplace_back(0.0f, static_cast<float>(bottom_y), 0.0f);

    auto at = [segments](std::size_t ring, int s) {
        return static_cast<unsigned>(1 + ring * segments + (s % segments));
    };
    // Angles grow from +x towards +z: (upper s, upper s+1, lower s) faces outward.
    for (int s = 0; s < segments; ++s) m.triangles.push_back({0u, at(0, s + 1), at(0, s)});
    for (std::size_t r = 0; r + 1 < rings.size(); ++r)
        for (int s = 0; s < segments; ++s) {
            m.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s)});
            m.triangles.push_back({at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
        }
    const std::size_t last = rings.size() - 1;
    for (int s = 0; s < segments; ++s) m.triangles.push_back({bottom, at(last, s), at(last, s + 1)});
    return m;
}

}  // namespace

Mesh ground_grid(const GroundOptions& o)
{
    check_size(o.size_x, "ground", "size_x");
    check_size(o.size_z, "ground", "size_z");
    check_count(o.cells_x, 1, "ground", "cells_x");
    check_count(o.cells_z, 1, "ground", "cells_z");
    return flat_grid(o.size_x, o.size_z, o.cells_x + 1, o.cells_z + 1);
}

Mesh cloth_patch(const ClothOptions& o)
{
    check_size(o.size_x, "cloth", "size_x");
    check_size(o.size_z, "cloth", "size_z");
    check_count(o.vertices_x, 2, "cloth", "vertices_x");
    check_count(o.vertices_z, 2, "cloth", "vertices_z");
    return flat_grid(o.size_x, o.size_z, o.vertices_x, o.vertices_z);
}

Mesh uv_sphere(const SphereOptions& o)
{
    check_size(o.radius, "sphere", "radius");
    check_count(o.rings, 2, "sphere", "rings");
    check_count(o.segments, 3, "sphere", "segments");
    std::vector<Ring> rings;
    for (int r = 1; r < o.rings; ++r) {
        const double theta = std::numbers::pi * r / o.rings;
        rings.push_back({o.radius * std::cos(theta), o.radius * std::sin(theta)});
    }
    return lathe(o.radius, rings, -o.radius, o.segments);
}

Mesh capsule(const CapsuleOptions& o)
{
    check_size(o.radius, "capsule", "radius");
    check_size(o.length, "capsule", "length");
    check_count(o.segments, 3, "capsule", "segments");
    check_count(o.cap_rings, 1, "capsule", "cap_rings");
    check_count(o.body_rings, 1, "capsule", "body_rings");
    const double half = o.length / 2;
    std::vector<Ring> rings;
    for (int k = 1; k <= o.cap_rings; ++k) {  // top hemisphere, down to its equator
        const double phi = std::numbers::pi / 2 * k / o.cap_rings;
        rings.push_back({half + o.radius * std::cos(phi), o.radius * std::sin(phi)});
    }
    for (int j = 1; j <= o.body_rings; ++j)  // the cylinder, down to the bottom equator
        rings.push_back({half - o.length * j / o.body_rings, o.radius});
    for (int k = 1; k < o.cap_rings; ++k) {  // bottom hemisphere, short of its pole
        const double phi = std::numbers::pi / 2 * k / o.cap_rings;
        rings.push_back({-half - o.radius * std::sin(phi), o.radius * std::cos(phi)});
    }
    return lathe(half + o.radius, rings, -half - o.radius, o.segments);
}

Mesh spike(const SpikeOptions& o)
{
    check_size(o.radius, "spike", "radius");
    check_size(o.height, "spike", "height");
    check_count(o.segments, 3, "spike", "segments");
    check_count(o.rings, 1, "spike", "rings");
    std::vector<Ring> rings;
    for (int i = o.rings - 1; i >= 0; --i) {  // from just below the tip down to the base's rim
        const double f = double(i) / o.rings;
        rings.push_back({o.height * f, o.radius * (1.0 - f)});
    }
    return lathe(o.height, rings, 0.0, o.segments);
}

}  // namespace abcd
