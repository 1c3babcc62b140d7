// A-buffer partitioning (the paper's section 6.1): the cells of a frame's
// ROIs packed side by side into as few A-buffers as a size limit allows, so
// that one render and one reduction serve many queries.
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace abcd::detail {

/// Where the cells of one A-buffer lie: its size, and each cell's corner.
struct ABufferLayout {
    int width = 0, height = 0;
    std::vector<std::size_t> cells;   ///< indices into the sizes given
    std::vector<glm::ivec2> corners;  ///< corners[k]: where cells[k] lies
};

/// Packs cells of `sizes` (width, height) into A-buffers no wider or higher
/// than `side`, in shelves: cells sorted by height (ties by index, so the
/// layout depends on nothing but the sizes), each shelf filled left to right,
/// a new A-buffer when a shelf would pass `side`. A cell larger than `side`
/// gets an A-buffer of its own size. Cells never overlap.
std::vector<ABufferLayout> partition(std::span<const glm::ivec2> sizes, int side);

}  // namespace abcd::detail
