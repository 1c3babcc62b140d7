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
    kListRanks = 18,
    kListRunSources = 19,
    kListSorted = 20,
    kVolumeCells = 21,
    kVolumeVertices = 22,
    kVolumeIndices = 23,
    kVolumePixels = 24,
    kVolumeSamples = 25,
};
// One past the highest binding point (GlStateGuard restores that many; the
// A-buffer dumps also use point 1).
constexpr unsigned kBindingCount = kVolumeSamples + 1;

struct Cell {
    std::int32_t x, y, width, height;
    float depth, pad;
};
static_assert(sizeof(Cell) == 24 && offsetof(Cell, depth) == 16);

// volume.comp's cell: corner, size, depth (pixels), each object's first vertex.
struct VolumeCell {
    std::int32_t x, y, width, height;
    float depth;
    std::uint32_t vertex_base[2];
    std::uint32_t pad;
};
static_assert(sizeof(VolumeCell) == 32 && offsetof(VolumeCell, vertex_base) == 20);

struct Totals {
    std::uint32_t max_depth_complexity, fragments;
};
static_assert(sizeof(Totals) == 8);

struct Pairing {
    float eps;
    std::int32_t self_offset;
};
static_assert(sizeof(Pairing) == 8);

// One triangle as the surface passes take it (triangle_setup.cpp writes it):
// per edge its normal (largest component 1) and the triangle's extent [lo, hi] along it,
// relative to the cell's centre; the pixels its box reaches (first x, y,
// last x, y); the depth plane (gradient, depth at the cell's centre, the
// bound on its rounding); the drawn triangle; the depth range.
struct Triangle {
    float edge[3][4];
    std::int32_t span[4];
    float plane[4];
    float corner[3][2];
    float range[2];
    std::uint32_t id, cell;
    std::uint32_t pad[2];  // std430: the struct's size is a multiple of its vec4 alignment
};
static_assert(sizeof(Triangle) == 128 && offsetof(Triangle, span) == 48 && offsetof(Triangle, plane) == 64 &&
              offsetof(Triangle, corner) == 80 && offsetof(Triangle, range) == 104 && offsetof(Triangle, id) == 112);

// One fragment: ID, depth lo and hi bits, cell (a uvec4).
constexpr std::size_t kFragmentBytes = 16;
// What fragment lists hold per fragment: the fragment as recorded and its
// pixel and rank there (later its PCS sweep's range); per slot of a run in
// arrival order its sort key, record and pixel; the fragment in its sorted
// run.
constexpr std::size_t kListFragmentBytes = 2 * kFragmentBytes + 6 * sizeof(std::uint32_t);

// The largest box in pixels of a triangle that list_raster.comp rasterises
// for the fragment lists instead of drawing it (triangle_setup.cpp
// decides). Measured on llvmpipe: 1024 beats 64 and 256 on the bundled
// scenes, and it keeps an invocation's loop far within llvmpipe's 65,535
// iterations.
constexpr unsigned kRasterPixels = 1024;

}  // namespace abcd::detail::gpu
