// The CPU side of surface buffering: how one ROI is viewed (an orthographic
// projection into a cell of pixels) and which of its triangles reach the GPU,
// in that view's coordinates.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/options.hpp"
#include "gl/gpu_layout.hpp"
#include "pipeline/broadphase.hpp"

namespace abcd::detail {

/// Bit 31 of a fragment's triangle ID tells the object (0: first, 1: second).
constexpr std::uint32_t kObjectBit = OBJECT_BIT;

/// A right-handed orthonormal frame (u x v = w): a view looks along w, and u
/// and v span its pixels.
struct Basis {
    glm::dvec3 u{1.0, 0.0, 0.0}, v{0.0, 1.0, 0.0}, w{0.0, 0.0, 1.0};
};

/// Looking along coordinate axis 0, 1 or 2, u and v the next two in cyclic
/// order: unit vectors, so that every projection on them is exact.
Basis axis_basis(int axis);

/// Axis::Skew with views == 1: the direction that keeps every face with an
/// axis-aligned or 45-degree normal (the normals (1,0,0) and (1,1,0)/sqrt 2
/// up to permutation and sign) at least asin(0.2157) = 12.5 degrees from
/// edge-on, the most any one direction can:
/// (1, 1 + sqrt 2, 1 + 2 sqrt 2) normalised.
const Basis& skew_basis();

/// Axis::Skew with views == 3: x, y and z turned by acos((3 sqrt 2 - 2) / 7)
/// = 71.3 degrees about (1,1,1), which keeps those faces at least
/// asin(0.1602) = 9.2 degrees from edge-on in each of the three views, the
/// most any orthonormal triple can (a numerical search over all rotations
/// found no better).
const std::array<Basis, 3>& skew_triple();

/// The orthographic view of one ROI: world point p maps to window pixel
/// (dot(p - origin, u) / pixel, dot(p - origin, v) / pixel) at depth
/// dot(p - origin, w) / pixel (0 at the ROI's near side). All three in
/// pixels, so that what the GPU computes in floats does not depend on the
/// scene's scale: a scene scaled by 2^k renders the same fragments.
struct View {
    Basis basis;
    glm::dvec3 origin{0.0};
    double pixel = 1.0;  ///< world units per pixel (square pixels)
    int width = 1, height = 1;
    double depth = 0.0;  ///< the view volume's extent along w, world units

    /// Stats::axis: 0, 1 or 2 looking along that coordinate axis, else 3.
    int axis() const;
};

/// The view along `basis` of the box around `roi` that is aligned with the
/// basis (for an axis basis, `roi` itself): its longer side across the view
/// spans `resolution` pixels. The box holds `roi`, so every point of `roi`
/// is inside the view volume.
View make_view(const Aabb& roi, int resolution, const Basis& basis);

/// The extent along u, v and w of the box around `box` aligned with
/// `basis` (for an axis basis, box's own extent, permuted).
glm::dvec3 extent_in(const Aabb& box, const Basis& basis);

/// The bases that Options::axis and Options::views ask for: one along
/// `axis` (Axis::Auto: the ROI's shortest extent; Axis::Skew: skew_basis()),
/// or three along x, y and z (skew_triple() for Axis::Skew).
std::vector<Basis> view_bases(const Aabb& roi, Axis axis, int views);

/// One vertex of a triangle for the A-buffer: position in pixels of its
/// cell, depth in pixels, the triangle ID with the object bit, and the cell
/// (an index into the cells of ABuffer::render). Doubles: triangle setup
/// (triangle_setup.cpp) rounds to floats only what cannot cancel.
struct SurfaceVertex {
    double x, y, depth;
    std::uint32_t id;
    std::uint32_t cell = 0;
};

/// Appends the triangles of `triangles` (over world-space `positions`) whose
/// bounding box touches `roi`, three vertices each, tagged `object_bit | i`,
/// in cell 0 (gathering the cells of an A-buffer numbers them). Only these
/// reach the GPU. Returns how many were appended.
std::size_t append_surface(std::span<const glm::dvec3> positions, std::span<const glm::uvec3> triangles,
                           const Aabb& roi, const View& view, std::uint32_t object_bit,
                           std::vector<SurfaceVertex>& out);

}  // namespace abcd::detail
