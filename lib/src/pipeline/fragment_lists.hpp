// Surface buffering into fragment lists, the second A-buffer beside stencil
// routing: one pass counts every pixel's fragments and records each with its
// pixel and its rank there (small triangles rasterised in the setup's
// compute shader, the others drawn), a prefix sum (list_offsets.comp) turns
// the counts into where each pixel's run begins, a compute pass
// (list_bucket.comp) files each record at its rank in its pixel's run, and
// another (list_sort.comp) puts each run in depth order, the order the PCS
// reduction sweeps. Every fragment is captured in one pass, whatever the
// depth complexity, where stencil routing needs one pass per K fragments of
// the deepest pixel. Both decide and shape fragments with the same code
// (surface_pixel.glsl), so they hold the same fragments in every pixel:
// stencil routing in arrival order, the lists in depth order.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gl/gl.hpp"
#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

class FragmentLists {
public:
    FragmentLists();

    /// Renders `vertices` (triangles, each in its vertices' cell) into a
    /// width x height A-buffer holding `cells` (non-overlapping). At most
    /// `max_fragments` are kept (the memory bound): with `stop_if_short`
    /// the render ends after the recording pass when they do not all fit
    /// (report.fragments_captured 0), so that the caller can split the cells;
    /// otherwise a second pass keeps the first max_fragments in the runs'
    /// order (row-major pixels) and every pixel that lost some is counted
    /// in overflowed_pixels. The record buffer keeps its size between
    /// renders; a render that outgrows it draws again into a larger one.
    SurfaceReport render(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                         bool slope_aware, bool conservative, std::uint64_t max_fragments, bool stop_if_short);

    /// Binds the last render's lists for a reduction (abuffer_read.glsl).
    FragmentSource bind_for_reading() const;

    /// Every pixel's fragment count, row-major.
    std::vector<std::uint32_t> read_counts() const;

private:
    friend struct Inspect;  // the tests' reading of the runs (tests/inspect.hpp)
    void reserve(std::uint64_t fragments);
    void reserve_pixels();
    void draw(SurfaceTarget target, bool slope_aware, SurfaceReport& report);
    void clear_counts();
    void record(std::size_t cells, bool slope_aware, std::uint64_t most, SurfaceReport& report);
    void file_records(bool short_of_memory, bool slope_aware, SurfaceReport& report);
    void sort_runs(std::uint64_t slots, std::uint32_t deepest);
    void count_lost(std::span<const Cell> cells, SurfaceReport& report) const;
    void bind_buffers() const;  ///< every buffer of the lists, at layout.glsl's binding points

    SurfaceRaster raster_;
    Program offsets_program_, bucket_program_, sort_program_, chunked_sort_program_;
    Framebuffer framebuffer_;
    Buffer counts_, heads_, rows_, recorded_;
    /// Per record: the fragment and (pixel, rank), the latter after sorting
    /// the sweep range of each sorted slot; per slot of the runs in arrival
    /// order: sort key, record and pixel; the sorted runs; per slot, deep
    /// runs only: its ranks.
    Buffer fragments_, pixels_of_, run_keys_, run_sources_, run_pixels_, sorted_, ranks_;
    std::size_t pixel_capacity_ = 0, row_capacity_ = 0;
    std::uint64_t capacity_ = 0;  ///< records the buffers hold
    int width_ = 0, height_ = 0;
    int framebuffer_width_ = 0, framebuffer_height_ = 0;
    std::uint64_t held_ = 0;  ///< fragments the last render's buffer holds
};

}  // namespace abcd::detail
