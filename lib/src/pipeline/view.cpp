#include "pipeline/view.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace abcd::detail {

Basis axis_basis(int axis)
{
    Basis basis;
    basis.w = glm::dvec3(0.0);
    basis.w[axis] = 1.0;
    basis.u = glm::dvec3(0.0);
    basis.u[(axis + 1) % 3] = 1.0;
    basis.v = glm::dvec3(0.0);
    basis.v[(axis + 2) % 3] = 1.0;
    return basis;
}

const Basis& skew_basis()
{
    static const Basis basis = [] {
        const double r = std::sqrt(2.0);
        Basis b;
        b.w = glm::normalize(glm::dvec3(1.0, 1.0 + r, 1.0 + 2.0 * r));
        // u horizontal in the xy plane, v = w x u: any completion does, this
        // one is fixed and right-handed.
        b.u = glm::normalize(glm::cross(glm::dvec3(0.0, 0.0, 1.0), b.w));
        b.v = glm::cross(b.w, b.u);
        return b;
    }();
    return basis;
}

const std::array<Basis, 3>& skew_triple()
{
    // The rotation about (1,1,1) by acos(c) has the entries c, (1 + 2c)/3
    // and (2 + c)/3 up to sign in every column; c = (3 sqrt 2 - 2)/7 spaces
    // their magnitudes evenly, which is what the 45-degree faces need.
    static const std::array<Basis, 3> triple = [] {
        const double c = (3.0 * std::sqrt(2.0) - 2.0) / 7.0;
        const double a = (1.0 + 2.0 * c) / 3.0, b = (2.0 + c) / 3.0;
        const glm::dvec3 x(a, b, -c), y(-c, a, b), z(b, -c, a);
        return std::array<Basis, 3>{Basis{y, z, x}, Basis{z, x, y}, Basis{x, y, z}};
    }();
    return triple;
}

int View::axis() const
{
    for (int i = 0; i < 3; ++i)
        if (basis.w[i] == 1.0) return i;
    return 3;
}

namespace {

// The box's corners in the frame, relative to box.lo: far from the world
// origin the frame keeps the precision of the box's extent. For an axis basis
// the products are exact: lo is 0 and hi the box's extent.
void frame_bounds(const Aabb& box, const Basis& basis, glm::dvec3& lo, glm::dvec3& hi)
{
    const glm::dvec3 extent = box.extent();
    lo = hi = glm::dvec3(0.0);
    for (int i = 1; i < 8; ++i) {
        const glm::dvec3 corner((i & 1) ? extent.x : 0.0, (i & 2) ? extent.y : 0.0, (i & 4) ? extent.z : 0.0);
        const glm::dvec3 in_frame(glm::dot(corner, basis.u), glm::dot(corner, basis.v), glm::dot(corner, basis.w));
        lo = glm::min(lo, in_frame);
        hi = glm::max(hi, in_frame);
    }
}

}  // namespace

glm::dvec3 extent_in(const Aabb& box, const Basis& basis)
{
    glm::dvec3 lo, hi;
    frame_bounds(box, basis, lo, hi);
    return hi - lo;
}

std::vector<Basis> view_bases(const Aabb& roi, Axis axis, int views)
{
    if (views == 3) {
        if (axis == Axis::Skew) return {skew_triple().begin(), skew_triple().end()};
        return {axis_basis(0), axis_basis(1), axis_basis(2)};
    }
    if (axis == Axis::Skew) return {skew_basis()};
    if (axis != Axis::Auto) return {axis_basis(static_cast<int>(axis) - static_cast<int>(Axis::X))};
    const glm::dvec3 extent = roi.extent();
    int shortest = 0;
    for (int i = 1; i < 3; ++i)
        if (extent[i] < extent[shortest]) shortest = i;
    return {axis_basis(shortest)};
}

View make_view(const Aabb& roi, int resolution, const Basis& basis)
{
    glm::dvec3 lo, hi;
    frame_bounds(roi, basis, lo, hi);
    View view;
    view.basis = basis;
    // For an axis basis lo is 0: the origin is roi.lo, exactly.
    view.origin = roi.lo + (lo.x * basis.u + lo.y * basis.v + lo.z * basis.w);
    const glm::dvec3 size = hi - lo;
    view.depth = size.z;
    // The pipeline grows every ROI by a pixel, so `across` is positive; no
    // floor of a fixed size: the GPU works in pixels, whatever the scale.
    const double across = std::max(size.x, size.y);
    view.pixel = across / resolution;
    view.width = std::clamp(static_cast<int>(std::ceil(size.x / view.pixel)), 1, resolution);
    view.height = std::clamp(static_cast<int>(std::ceil(size.y / view.pixel)), 1, resolution);
    return view;
}

std::size_t append_surface(std::span<const glm::dvec3> positions, std::span<const glm::uvec3> triangles,
                           const Aabb& roi, const View& view, std::uint32_t object_bit, std::vector<SurfaceVertex>& out)
{
    std::size_t appended = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const glm::dvec3& a = positions[triangles[t][0]];
        const glm::dvec3& b = positions[triangles[t][1]];
        const glm::dvec3& c = positions[triangles[t][2]];
        const glm::dvec3 lo = glm::min(a, glm::min(b, c));
        const glm::dvec3 hi = glm::max(a, glm::max(b, c));
        if (lo.x > roi.hi.x || lo.y > roi.hi.y || lo.z > roi.hi.z || hi.x < roi.lo.x || hi.y < roi.lo.y ||
            hi.z < roi.lo.z)
            continue;
        const std::uint32_t id = object_bit | static_cast<std::uint32_t>(t);
        for (const glm::dvec3* p : {&a, &b, &c}) {
            // Relative to the view's origin: precision for scenes far from
            // the world origin.
            const glm::dvec3 local = *p - view.origin;
            out.push_back({glm::dot(local, view.basis.u) / view.pixel, glm::dot(local, view.basis.v) / view.pixel,
                           glm::dot(local, view.basis.w) / view.pixel, id});
        }
        ++appended;
    }
    return appended;
}

}  // namespace abcd::detail
