// Surface buffering into fragment lists, the second A-buffer beside stencil
// routing: pass one counts every pixel's fragments, a prefix sum
// (list_offsets.comp) turns the counts into where each pixel's run begins,
// and pass two writes each fragment into its pixel's run. Every fragment is
// captured in two passes, whatever the depth complexity, where stencil
// routing needs one pass per K fragments of the deepest pixel. The passes
// keep and shape fragments exactly as stencil routing's do (surface.frag), so
// both hold the same fragments; only their order within a pixel may differ.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gl.hpp"
#include "surface_raster.hpp"

namespace abcd::detail {

class FragmentLists {
public:
    FragmentLists();

    /// Renders `vertices` (triangles, each in its vertices' cell) into a
    /// width x height A-buffer holding `cells` (non-overlapping). At most
    /// `max_fragments` are kept (the memory bound): with `stop_if_short`
    /// the render ends after the count pass when they do not all fit
    /// (report.captured 0, report.passes 1), so that the caller can split
    /// the cells; otherwise the first max_fragments in list order are kept
    /// and every pixel that lost some is counted in overflowed_pixels.
    SurfaceReport render(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                         bool slope_aware, bool conservative, std::uint64_t max_fragments, bool stop_if_short);

    int width() const { return width_; }
    int height() const { return height_; }

    /// Binds the last render's lists for a reduction (abuffer_read.glsl).
    FragmentSource bind_for_reading() const;

    /// Every pixel's captured fragments, row-major (tests: it stalls).
    std::vector<std::vector<Fragment>> read_fragments() const;
    /// Every pixel's fragment count, row-major.
    std::vector<std::uint32_t> read_counts() const;

private:
    SurfaceRaster raster_;
    Program offsets_program_;
    Framebuffer framebuffer_;
    Buffer counts_, heads_, rows_, fragments_;
    std::size_t pixel_capacity_ = 0, row_capacity_ = 0, fragment_capacity_ = 0;
    int width_ = 0, height_ = 0;
    int framebuffer_width_ = 0, framebuffer_height_ = 0;
    std::uint64_t held_ = 0;   ///< fragments the last render's buffer holds
};

} // namespace abcd::detail
