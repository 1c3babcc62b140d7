// Stencil routing, the paper's A-buffer (section 4.2): both objects' triangles
// in the ROI rendered orthographically into a stencil-routed multisample
// texture, so that the n-th fragment of a pixel lands in sample (n-1) mod K
// of layer (n-1) / K, one layer per pass. Many ROIs share one A-buffer, each
// in its own cell (section 6.1), all drawn by one draw call a pass.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gl/gl.hpp"
#include "gl/growable.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

/// The multisample layers with their stencil, per-pixel fragment counter
/// and the programs that fill them.
class StencilRouting final : public ABuffer {
public:
    StencilRouting();

    ABufferKind kind() const override { return ABufferKind::Stencil; }

    /// Pass 0 counts every pixel's fragments, then as many passes run as the
    /// deepest pixel needs, up to bounds.max_passes and what bounds.memory
    /// holds, each drawing only the triangles that reach a pixel still deeper
    /// than the passes so far (surface_cull.comp). Needs one read-back (the
    /// cells' deepest counts) after pass 0, and one more only when pixels
    /// overflowed.
    SurfaceReport render(std::span<const Cell> cells, int width, int height, std::span<const SurfaceVertex> vertices,
                         bool slope_aware, bool conservative, const RenderBounds& bounds) override;

    std::uint64_t least_bytes(int width, int height, std::size_t triangles, std::size_t cells) const override
    {
        return memory_bytes(width, height, 1, triangles, cells);
    }
    /// Stencil routing pays a pass per K fragments of the deepest pixel,
    /// which the model's coarse sides pile up: it keeps the edge rule.
    bool prices_sides() const override { return false; }

    FragmentSource source() const override;
    std::string read_defines() const override { return "#define ABUFFER_LISTS 0\n"; }
    void bind_for_reading(GLuint program) const override;
    void dispatch_reduction(GLuint program, std::uint32_t max_depth_complexity) const override;
    std::vector<std::uint32_t> read_counts() const override;

    /// The memory arithmetic: bytes of every texture and buffer a width x
    /// height render of `layers` layers (passes) and `triangles` prepared
    /// triangles in `cells` cells holds. Per pixel, K samples of 16 bytes a
    /// layer and of the 4-byte depth-stencil, and a 4-byte counter; per
    /// triangle, its setup and the corners a culled pass draws.
    std::uint64_t memory_bytes(int width, int height, int layers, std::size_t triangles, std::size_t cells) const;

    int samples() const { return samples_; }

private:
    friend struct Inspect;  // the tests' reading of the layers and stencil (tests/inspect.hpp)

    /// Fragments a pixel holds after the last render: K * passes.
    std::uint32_t capacity() const;
    std::uint64_t plane_bytes(int width, int height) const;  ///< the stencil and the counter
    std::uint64_t layer_bytes(int width, int height) const;
    void reserve(int width, int height, int layers, int most_layers);
    void init_stencil(int pass);
    void clear_counts();
    void draw_pass(int pass, bool slope_aware);
    void count_cells(std::size_t cells, SurfaceReport& report);
    void count_lost(std::span<const Cell> cells, SurfaceReport& report) const;

    int samples_ = 0;
    int max_passes_hw_ = 0;  ///< most passes the 8-bit routing stencil allows: 254 / K
    int width_ = 0, height_ = 0, passes_ = 0;
    int capacity_width_ = 0, capacity_height_ = 0, capacity_layers_ = 0;

    SurfaceRaster raster_;
    Program stencil_program_, cull_program_;
    Texture colour_, counts_, stencil_;
    Framebuffer framebuffer_;
    /// The culling pass's output: the corners of the triangles a pass draws.
    GrowableBuffer drawn_{"abcd triangles drawn in a pass", 3 * 2 * sizeof(float), 0, 0};
    VertexArray empty_array_;
};

}  // namespace abcd::detail
