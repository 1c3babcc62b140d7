// Triangle setup for surface buffering, on the CPU in doubles: what every
// pass needs to decide a triangle's pixels (its edge lines, the pixels its
// box can reach, its depth plane and range) and the triangle each pass
// draws (enlarged to whole pixels), each float with a proven error bound
// (docs/conservative.md, "Rounding"). Done here and not in a shader so that
// nothing cancels in floats: a triangle far larger than its cell, or one
// whose contact is far from its first corner, keeps every pixel it touches.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "gl/gpu_layout.hpp"
#include "pipeline/view.hpp"

namespace abcd::detail {

struct Cell;

/// Relative rounding of a float (2^-24) and of a double (2^-53).
constexpr double kFloatUnit = 0x1p-24;
constexpr double kDoubleUnit = 0x1p-53;

/// How surface_pixel.glsl widens a pixel square (conservative) or an edge
/// (fast) against rounding, in pixels; above the largest error the setup's
/// floats can make at any pixel of a cell of kMaxCellSide (3 * 2^-24 *
/// kMaxCellSide = 1.95e-3 px).
constexpr double kConservativeSlack = CONSERVATIVE_SLACK;
constexpr double kFastSlack = FAST_SLACK;
/// The widest cell for which kConservativeSlack bounds the rounding.
constexpr int kMaxCellSide = 10922;

/// The triangles of one render as the passes take them: those drawn (all of
/// them for stencil routing) and, for the fragment lists, those the compute
/// rasteriser takes.
struct PreparedTriangles {
    std::vector<gpu::Triangle> drawn, rastered;
    std::vector<glm::dvec3> cells;  ///< scratch: each cell's width, height and depth in pixels
};

/// Prepares `vertices` (three a triangle, cell pixels, each tagged with its
/// cell in `cells`). Leaves out triangles that can keep no fragment
/// (outside their cell's view volume; edge-on in fast mode).
/// `single_sample`: the fragment lists, which draw only triangles whose
/// pixel box passes gpu::kRasterPixels and rasterise the others in a
/// compute pass; else stencil routing, whose drawn triangles must cover
/// every sample of a kept pixel. `out` is cleared and its memory reused.
void prepare_triangles(std::span<const Cell> cells, std::span<const SurfaceVertex> vertices, bool conservative,
                       bool single_sample, PreparedTriangles& out);

}  // namespace abcd::detail
