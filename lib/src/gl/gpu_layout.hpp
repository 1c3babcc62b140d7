// The C++ side of glsl/layout.glsl and glsl/shared_constants.h: the std430
// structs the library shares with its shaders, and the shared numbers with
// their types. Change the structs together with layout.glsl; the asserts
// catch a size or offset that drifted.
#pragma once

#include <cstddef>
#include <cstdint>

// Relative, so that every target that reaches lib/src's headers finds it.
#include "../../../glsl/shared_constants.h"

namespace abcd::detail::gpu {

// Shader storage binding points.
enum Binding : unsigned {
    kTotals = BINDING_TOTALS,
    kDump = BINDING_DUMP,
    kTriangles = BINDING_TRIANGLES,
    kDrawn = BINDING_DRAWN,
    kIndices = BINDING_INDICES,
    kCells = BINDING_CELLS,
    kPairings = BINDING_PAIRINGS,
    kListCounts = BINDING_LIST_COUNTS,
    kListHeads = BINDING_LIST_HEADS,
    kListRows = BINDING_LIST_ROWS,
    kListFragments = BINDING_LIST_FRAGMENTS,
    kPcs = BINDING_PCS,
    kListPixels = BINDING_LIST_PIXELS,
    kListRunKeys = BINDING_LIST_RUN_KEYS,
    kListRecorded = BINDING_LIST_RECORDED,
    kListRunPixels = BINDING_LIST_RUN_PIXELS,
    kListRanks = BINDING_LIST_RANKS,
    kListRunSources = BINDING_LIST_RUN_SOURCES,
    kListSorted = BINDING_LIST_SORTED,
    kVolumeCells = BINDING_VOLUME_CELLS,
    kVolumeTriangles = BINDING_VOLUME_TRIANGLES,
    kVolumePixels = BINDING_VOLUME_PIXELS,
    kVolumeSamples = BINDING_VOLUME_SAMPLES,
};
// One past the highest binding point (the state table, gl_state.cpp, saves that many).
constexpr unsigned kBindingCount = kVolumeSamples + 1;

constexpr unsigned kFeedbackBuffer = FEEDBACK_BUFFER;

// Texture and image units.
constexpr unsigned kUnitFragments = TEXTURE_UNIT_FRAGMENTS;
constexpr unsigned kUnitStencil = TEXTURE_UNIT_STENCIL;
constexpr unsigned kUnitCounts = TEXTURE_UNIT_COUNTS;
constexpr unsigned kImageCounts = IMAGE_UNIT_COUNTS;
// One past the highest texture unit (the state table, gl_state.cpp, saves that many).
constexpr unsigned kTextureUnitCount = kUnitCounts + 1;
static_assert(kUnitFragments < kTextureUnitCount && kUnitStencil < kTextureUnitCount);

// The chunks of the shaders' long loops.
constexpr std::uint32_t kCellTotalsChunk = CELL_TOTALS_CHUNK;
constexpr std::uint32_t kListSortChunk = LIST_SORT_CHUNK;
constexpr std::uint32_t kPcsReduceChunk = PCS_REDUCE_CHUNK;
constexpr std::uint32_t kListSortSlots = LIST_SORT_SLOTS;
constexpr std::uint32_t kListSortLong = LIST_SORT_LONG;

struct Cell {
    std::int32_t x, y, width, height;
    float depth, pad;
};
static_assert(sizeof(Cell) == 24 && offsetof(Cell, depth) == 16);

// volume.comp's cell (read there as 3 uvec4): corner, size, depth (pixels),
// its view's first triangle, which objects are counted from behind, the
// ROI's depth range (pixels).
struct VolumeCell {
    std::int32_t x, y, width, height;
    float depth;
    std::uint32_t triangle_base;
    std::uint32_t backward;
    float roi_near, roi_far;
    float pad[3];
};
static_assert(sizeof(VolumeCell) == 48 && offsetof(VolumeCell, triangle_base) == 20 &&
              offsetof(VolumeCell, roi_near) == 28);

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
