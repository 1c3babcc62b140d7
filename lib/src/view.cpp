#include "view.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace abcd::detail {

View make_view(const Aabb& roi, int resolution, Axis axis)
{
    const glm::dvec3 extent = roi.extent();
    View view;
    if (axis == Axis::Auto) {
        view.axis = 0;
        for (int i = 1; i < 3; ++i)
            if (extent[i] < extent[view.axis]) view.axis = i;
    } else {
        view.axis = static_cast<int>(axis) - static_cast<int>(Axis::X);
    }
    view.u = (view.axis + 1) % 3;
    view.v = (view.axis + 2) % 3;
    view.origin = roi.lo;
    view.depth = extent[view.axis];
    const double across = std::max(extent[view.u], extent[view.v]);
    // A ROI that is a point or a segment across the view (touching corners
    // or edges) still gets one pixel of a size that the coordinates resolve.
    const double floor_size = 1e-9 * std::max({1.0, std::abs(roi.lo.x), std::abs(roi.lo.y), std::abs(roi.lo.z)});
    view.pixel = std::max(across / resolution, floor_size);
    view.width = std::clamp(static_cast<int>(std::ceil(extent[view.u] / view.pixel)), 1, resolution);
    view.height = std::clamp(static_cast<int>(std::ceil(extent[view.v] / view.pixel)), 1, resolution);
    return view;
}

std::size_t append_surface(std::span<const glm::dvec3> positions,
                           std::span<const glm::uvec3> triangles, const Aabb& roi, const View& view,
                           std::uint32_t object_bit, std::vector<SurfaceVertex>& out, std::uint32_t cell)
{
    std::size_t appended = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const glm::dvec3& a = positions[triangles[t][0]];
        const glm::dvec3& b = positions[triangles[t][1]];
        const glm::dvec3& c = positions[triangles[t][2]];
        const glm::dvec3 lo = glm::min(a, glm::min(b, c));
        const glm::dvec3 hi = glm::max(a, glm::max(b, c));
        if (lo.x > roi.hi.x || lo.y > roi.hi.y || lo.z > roi.hi.z || hi.x < roi.lo.x ||
            hi.y < roi.lo.y || hi.z < roi.lo.z)
            continue;
        const std::uint32_t id = object_bit | static_cast<std::uint32_t>(t);
        for (const glm::dvec3* p : {&a, &b, &c}) {
            // Subtracting the ROI origin in doubles first keeps float precision
            // for scenes far from the world origin.
            const glm::dvec3 local = *p - view.origin;
            out.push_back({static_cast<float>(local[view.u] / view.pixel),
                           static_cast<float>(local[view.v] / view.pixel),
                           static_cast<float>(local[view.axis]), id, cell});
        }
        ++appended;
    }
    return appended;
}

} // namespace abcd::detail
