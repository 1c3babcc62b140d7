// Surface buffering (the paper's section 4.2): both objects' triangles in the
// ROI rendered orthographically into a stencil-routed multisample A-buffer,
// so that the n-th fragment of a pixel lands in sample (n-1) mod K of layer
// (n-1) / K, one layer per pass. Many ROIs share one A-buffer, each in its
// own cell (section 6.1), all drawn by one draw call a pass.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "abcd/options.hpp"
#include "gl/gl.hpp"
#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

/// The multisample A-buffer with its stencil, per-pixel fragment counter and
/// the programs that fill it. Grows on demand, keeps its storage between
/// queries.
class ABuffer {
public:
    ABuffer();

    using Report = SurfaceReport;

    /// Renders `vertices` (triangles, each in its vertices' cell) into a
    /// width x height A-buffer holding `cells`, which must not overlap: the
    /// triangles are prepared (triangle_setup.cpp) and uploaded, pass 0
    /// counts every pixel's fragments, then as many passes as the deepest
    /// pixel needs, up to `max_passes`, each drawing only the triangles that
    /// reach a pixel still deeper than the passes so far (surface_cull.comp).
    /// Needs one read-back (the cells' deepest counts) after pass 0, and one
    /// more only when pixels overflowed. A fragment is kept where the
    /// triangle holds the pixel centre, or (`conservative`) wherever it
    /// touches the pixel, and only inside the triangle's cell; its depth
    /// interval is the plane's range over the pixel with `slope_aware` or
    /// `conservative`, else the depth at the centre.
    Report render(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                  bool slope_aware, int max_passes, bool conservative = false);

    int samples() const { return samples_; }
    /// Most passes the 8-bit routing stencil allows: 254 / K.
    int max_passes() const { return max_passes_hw_; }
    /// Fragments a pixel can hold after the last render: K * passes.
    std::uint32_t capacity() const;
    /// Binds the last render's fragments and counts for a reduction
    /// (abuffer_read.glsl) and says how to read them.
    FragmentSource bind_for_reading() const;

    /// Every pixel's fragment count, row-major, from the counter.
    std::vector<std::uint32_t> read_counts() const;

private:
    friend struct Inspect;  // the tests' reading of the layers and stencil (tests/inspect.hpp)

    void reserve(int width, int height, int layers, int most_layers);
    void init_stencil(int pass);
    void reserve_drawn();
    void clear_counts();
    void draw_pass(int pass, bool slope_aware);
    void count_cells(std::size_t cells, Report& report);
    void count_lost(std::span<const Cell> cells, Report& report) const;

    int samples_ = 0;
    int max_passes_hw_ = 0;
    int width_ = 0, height_ = 0, passes_ = 0;
    int capacity_width_ = 0, capacity_height_ = 0, capacity_layers_ = 0;

    SurfaceRaster raster_;
    Program stencil_program_, cull_program_;
    Texture colour_, counts_, stencil_;
    Framebuffer framebuffer_;
    Buffer drawn_;
    std::size_t drawn_capacity_ = 0;
    VertexArray empty_array_;
};

}  // namespace abcd::detail
