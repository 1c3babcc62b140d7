// Small procedural meshes for tests: boxes, spheres, stacks of sheets.
#pragma once

#include <cmath>
#include <numbers>

#include "abcd/mesh.hpp"

namespace abcd::test {

/// An axis-aligned box [lo, hi] of 12 triangles, outward-facing.
inline Mesh box_mesh(glm::vec3 lo, glm::vec3 hi)
{
    Mesh m;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    const unsigned faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        m.triangles.push_back({f[0], f[1], f[2]});
        m.triangles.push_back({f[0], f[2], f[3]});
    }
    return m;
}

/// A UV sphere with `rings` x `segments` quads (split into triangles).
inline Mesh sphere_mesh(glm::vec3 centre, float radius, unsigned rings, unsigned segments)
{
    Mesh m;
    for (unsigned r = 0; r <= rings; ++r) {
        const double theta = std::numbers::pi * r / rings;
        for (unsigned s = 0; s < segments; ++s) {
            const double phi = 2 * std::numbers::pi * s / segments;
            m.positions.push_back(centre + radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                              std::sin(theta) * std::sin(phi), std::cos(theta)));
        }
    }
    for (unsigned r = 0; r < rings; ++r)
        for (unsigned s = 0; s < segments; ++s) {
            const unsigned a = r * segments + s, b = r * segments + (s + 1) % segments;
            const unsigned c = a + segments, d = b + segments;
            if (r > 0) m.triangles.push_back({a, b, d});
            if (r + 1 < rings) m.triangles.push_back({a, d, c});
        }
    return m;
}

/// `count` parallel square sheets (two triangles each) of side `size` at
/// z = z0 + i * gap, centred on (x, y).
inline Mesh sheets_mesh(float x, float y, float size, float z0, float gap, unsigned count)
{
    Mesh m;
    for (unsigned i = 0; i < count; ++i) {
        const float z = z0 + gap * static_cast<float>(i);
        const unsigned base = static_cast<unsigned>(m.positions.size());
        m.positions.push_back({x - size / 2, y - size / 2, z});
        m.positions.push_back({x + size / 2, y - size / 2, z});
        m.positions.push_back({x + size / 2, y + size / 2, z});
        m.positions.push_back({x - size / 2, y + size / 2, z});
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base, base + 2, base + 3});
    }
    return m;
}

/// An n x n-vertex cloth folded back through itself: the first half flat at
/// z = 0, the second half turned back over it and falling through it along a
/// line (the paper's self-colliding cloth, kinematically).
inline Mesh folded_cloth(unsigned n)
{
    Mesh m;
    for (unsigned i = 0; i < n; ++i)
        for (unsigned j = 0; j < n; ++j) {
            const float u = static_cast<float>(i) / static_cast<float>(n - 1);
            const float v = static_cast<float>(j) / static_cast<float>(n - 1);
            if (u < 0.5f)
                m.positions.push_back({u, v + 0.1f * u, 0.0f});
            else
                m.positions.push_back({1.05f - u, v + 0.1f * u, 0.4f * (0.75f - u)});
        }
    for (unsigned i = 0; i + 1 < n; ++i)
        for (unsigned j = 0; j + 1 < n; ++j) {
            const unsigned a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + j + 1, d = i * n + j + 1;
            m.triangles.push_back({a, b, c});
            m.triangles.push_back({a, c, d});
        }
    return m;
}

}  // namespace abcd::test
