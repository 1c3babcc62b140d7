// The C++ side of glsl/layout.glsl: the std430 structs and binding points the
// library shares with its shaders. Change both together; the asserts catch a
// size or offset that drifted.
#pragma once

#include <cstddef>
#include <cstdint>

namespace abcd::detail::gpu {

// Shader storage binding points (layout.glsl's BINDING_*).
enum Binding : unsigned {
    kTotals = 0,
    kVertices = 2,
    kTriangles = 3,
    kDrawn = 4,
    kIndices = 5,
    kCells = 6,
    kPairings = 7,
    kListCounts = 8,
    kListHeads = 9,
    kListRows = 10,
    kListFragments = 11,
    kPcs = 12,
    kListPixels = 13,
    kListRunKeys = 14,
    kListRecorded = 15,
    kListRunPixels = 16,
    kDrawList = 17,
    kListRanks = 18,
    kListRunSources = 19,
    kListSorted = 20,
};
// One past the highest binding point (GlStateGuard restores that many; the
// A-buffer dumps also use point 1).
constexpr unsigned kBindingCount = kListSorted + 1;

struct Cell {
    std::int32_t x, y, width, height;
    float depth, pad;
};
static_assert(sizeof(Cell) == 24 && offsetof(Cell, depth) == 16);

struct Totals {
    std::uint32_t max_depth_complexity, fragments;
};
static_assert(sizeof(Totals) == 8);

struct Pairing {
    float eps;
    std::int32_t self_offset;
};
static_assert(sizeof(Pairing) == 8);

// std430 Triangle: vec2 corner[3], vec2 p[3], vec4 plane (16-aligned, at 48),
// vec2 range, uint id, uint cell; written and read by shaders only.
constexpr std::size_t kTriangleBytes = 80;

// One fragment: ID, depth lo and hi bits, cell (a uvec4).
constexpr std::size_t kFragmentBytes = 16;
// What fragment lists hold per fragment: the fragment as recorded and its
// pixel and rank there (later its PCS sweep's range); per slot of a run in
// arrival order its sort key, record and pixel; the fragment in its sorted
// run.
constexpr std::size_t kListFragmentBytes = 2 * kFragmentBytes + 6 * sizeof(std::uint32_t);

// layout.glsl's RASTER_PIXELS: the largest box in pixels of a triangle that
// surface_setup.comp rasterises for the fragment lists instead of drawing it.
constexpr unsigned kRasterPixels = 1024;

// The head of the fragment lists' draw list (surface_setup.comp): the
// arguments of glDrawArraysIndirect, then a triangle index per 3 vertices.
constexpr std::size_t kDrawListHeadBytes = 4 * sizeof(std::uint32_t);

}  // namespace abcd::detail::gpu
