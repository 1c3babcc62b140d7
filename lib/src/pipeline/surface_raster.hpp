// Surface buffering's shared half (the paper's section 4.2): what both
// A-buffers do the same way, so that they capture the same fragments. The
// triangles are prepared on the CPU (triangle_setup.cpp: edge lines, pixel
// span, depth plane, the drawn triangle enlarged to whole pixels) and
// uploaded with the cells; each pass then draws them with one program
// specialised at link time, under a viewport far larger than the A-buffer
// (the guard band), so that GL's clipper never splits a triangle. Stencil
// routing draws every triangle in every pass; the fragment lists rasterise
// the small triangles in a compute pass and draw only the others
// (list_pass).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "gl/gl.hpp"
#include "gl/gpu_layout.hpp"
#include "gl/growable.hpp"
#include "pipeline/triangle_setup.hpp"
#include "pipeline/view.hpp"

namespace abcd::detail {

/// Where one view lies in the A-buffer: its corner pixel; its size and
/// depth are the view's.
struct Cell {
    int x = 0, y = 0;
    View view;
};

/// One captured fragment: triangle ID (with object bit), its depth interval
/// [lo, hi] (lo == hi without the slope-aware widening) and its cell.
struct Fragment {
    std::uint32_t id;
    float lo, hi;
    std::uint32_t cell;
};

/// What one render of either A-buffer received.
struct SurfaceReport {
    struct CellReport {
        std::uint32_t max_depth_complexity = 0;  ///< deepest pixel's fragment count
        std::uint64_t fragments = 0;
        std::uint64_t fragments_captured = 0;  ///< of those, held in the A-buffer
        std::uint64_t overflowed_pixels = 0;
    };
    int passes = 0;                          ///< geometry passes drawn (fragment lists: 2)
    int needed_passes = 0;                   ///< what capturing every fragment needed (> passes: overflow)
    std::uint32_t max_depth_complexity = 0;  ///< deepest pixel's fragment count
    std::uint64_t fragments = 0;             ///< all fragments in the A-buffer
    std::uint64_t fragments_captured = 0;    ///< fragments held
    std::uint64_t overflowed_pixels = 0;     ///< pixels that lost fragments
    /// RenderBounds::memory, not the pass bound, cost fragments; with
    /// RenderBounds::stop_if_short the render ended once that was known.
    bool short_of_memory = false;
    std::vector<CellReport> cells;  ///< per cell, in the order given
};

/// An A-buffer's last render as the shaders that read it see it
/// (abuffer_read.glsl), whichever the kind.
struct FragmentSource {
    int width = 0, height = 0;
    std::uint32_t pixel_capacity = 0;  ///< most fragments one pixel holds
};

/// Where a pass sends the fragments it keeps (surface.frag's TARGET).
enum class SurfaceTarget {
    Route = TARGET_ROUTE,               ///< stencil routing: the routed sample
    RouteCount = TARGET_ROUTE_COUNT,    ///< stencil routing's pass 0: that, and counted per pixel
    ListRecord = TARGET_LIST_RECORD,    ///< fragment lists: counted per pixel and recorded in arrival order
    ListScatter = TARGET_LIST_SCATTER,  ///< fragment lists: straight into the pixel's run
};

class SurfaceRaster {
public:
    SurfaceRaster();

    /// Prepares `vertices` (three a triangle, each tagged with its cell) for
    /// stencil routing's K samples a pixel or the fragment lists'
    /// (`single_sample`) one, and uploads them with `cells`
    /// (non-overlapping, inside width x height). Throws abcd::Error if the
    /// A-buffer is too large for the guard band.
    void prepare(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                 bool conservative, bool single_sample);

    /// Fragment lists (`single_sample`): one pass into the lists bound by
    /// the caller, holding `capacity` fragments, on the bound draw
    /// framebuffer: the small triangles rasterised by a compute pass, then
    /// a draw of the rest.
    void list_pass(SurfaceTarget target, bool slope_aware, GLuint capacity);

    /// The pass state on the bound draw framebuffer (guard-band viewport,
    /// scissor to the A-buffer, no depth test, culling or blending) and the
    /// pass program for `target`, left in use for the caller's uniforms.
    GLuint begin_pass(SurfaceTarget target, bool slope_aware);
    /// Stencil routing: draws every prepared triangle.
    void draw() const;
    /// Undoes begin_pass's scissor.
    void end_passes() const;

    /// Per cell: deepest count and fragments, summed from the per-pixel
    /// counts of the counting pass by cell_totals.comp built with
    /// `read_defines` (the A-buffer's), once `bind_counts` has bound the
    /// counts for that program and set its uniforms.
    std::vector<gpu::Totals> total_cells(const std::string& read_defines,
                                         const std::function<void(GLuint program)>& bind_counts);

    /// Binds the prepared triangles and the cells at their binding points.
    void bind_storage() const;

    /// Triangles prepared (those that can keep a fragment).
    std::size_t triangles() const { return triangles_; }
    /// The pixels of the prepared triangles' pixel boxes, summed: more than
    /// the fragments they can keep.
    std::uint64_t box_pixels() const { return box_pixels_; }

    /// Bytes of the buffers a render of `triangles` prepared triangles in
    /// `cells` cells holds: the triangles, the cells and their totals.
    std::uint64_t memory_bytes(std::size_t triangles, std::size_t cells) const;

private:
    ProgramCache programs_;
    int max_viewport_ = 0;
    int width_ = 0, height_ = 0, guard_ = 0;
    bool conservative_ = false;
    std::size_t triangles_ = 0, drawn_ = 0, cells_in_use_ = 0, most_cell_pixels_ = 0;
    std::uint64_t box_pixels_ = 0;
    PreparedTriangles prepared_;  ///< kept for its memory: a query's triangles fill pages otherwise fresh
    GrowableBuffer triangles_buffer_{"abcd prepared triangles", sizeof(gpu::Triangle)};
    GrowableBuffer cells_{"abcd A-buffer cells", sizeof(gpu::Cell)};
    GrowableBuffer totals_{"abcd fragment totals per cell", sizeof(gpu::Totals)};
    VertexArray empty_array_;
};

}  // namespace abcd::detail
