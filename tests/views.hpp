// Views the tests make that the pipeline does not: a cell in window
// coordinates for geometry already in pixels, and the one view of an ROI
// along an Options::axis.
#pragma once

#include "pipeline/view.hpp"

namespace abcd::test {

/// A width x height cell whose window coordinates are the world's own
/// (origin 0, one unit a pixel, depth along z).
inline detail::View window_cell(int width, int height, double depth)
{
    detail::View view;
    view.width = width;
    view.height = height;
    view.depth = depth;
    return view;
}

/// The view of `roi` along the one basis view_bases(roi, axis, 1) gives.
inline detail::View axis_view(const detail::Aabb& roi, int resolution, Axis axis)
{
    return detail::make_view(roi, resolution, detail::view_bases(roi, axis, 1).front());
}

}  // namespace abcd::test
