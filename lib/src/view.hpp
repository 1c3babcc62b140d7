// The CPU side of surface buffering: how one ROI is viewed (an orthographic
// projection into a cell of pixels) and which of its triangles reach the GPU,
// in that view's coordinates.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/options.hpp"
#include "broadphase.hpp"

namespace abcd::detail {

/// Bit 31 of a fragment's triangle ID tells the object (0: first, 1: second).
constexpr std::uint32_t kObjectBit = 1u << 31;

/// The orthographic view of one ROI: world point p maps to window pixel
/// ((p[u] - origin[u]) / pixel, (p[v] - origin[v]) / pixel) at depth
/// p[axis] - origin[axis] (world units, 0 at the ROI's near side).
struct View {
    int axis = 2, u = 0, v = 1;
    glm::dvec3 origin{0.0};
    double pixel = 1.0;   ///< world units per pixel (square pixels)
    int width = 1, height = 1;
    double depth = 0.0;   ///< ROI extent along the view axis

    /// A width x height cell whose window coordinates are the world's own
    /// (origin 0, one unit a pixel, depth along z): for geometry that is
    /// already in window coordinates.
    static View cell(int width, int height, double depth)
    {
        View view;
        view.width = width;
        view.height = height;
        view.depth = depth;
        return view;
    }
};

/// The view of `roi` whose longer side across `axis` spans `resolution`
/// pixels (Axis::Auto: look along the ROI's shortest extent).
View make_view(const Aabb& roi, int resolution, Axis axis);

/// One vertex of a triangle prepared for the A-buffer: position in pixels of
/// its cell, depth in world units, the triangle ID with the object bit, and
/// the cell (an index into the cells of ABuffer::render).
struct SurfaceVertex {
    float x, y, depth;
    std::uint32_t id;
    std::uint32_t cell = 0;
};
static_assert(sizeof(SurfaceVertex) == 20, "std430 Vertex of surface_setup.comp");

/// Appends the triangles of `triangles` (over world-space `positions`) whose
/// bounding box touches `roi`, three vertices each, tagged `object_bit | i`,
/// for `cell`. Only these reach the GPU. Returns how many were appended.
std::size_t append_surface(std::span<const glm::dvec3> positions,
                           std::span<const glm::uvec3> triangles, const Aabb& roi, const View& view,
                           std::uint32_t object_bit, std::vector<SurfaceVertex>& out, std::uint32_t cell = 0);

} // namespace abcd::detail
