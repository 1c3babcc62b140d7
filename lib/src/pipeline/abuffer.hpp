// The A-buffer (the paper's section 4.2): where surface buffering keeps
// every pixel's fragments of many cells' triangles for the PCS reduction.
// Two kinds implement it (Options::abuffer): stencil routing
// (stencil_routing.hpp, the paper's), multisample layers filled K fragments
// a pixel per pass, and fragment lists (fragment_lists.hpp), every fragment
// in one pass into per-pixel runs. Both decide and shape fragments with the
// same code (surface_raster.hpp), so they hold the same ones; each counts
// its own memory, and the shaders that read them (abuffer_read.glsl) are
// built in the variant each names.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "abcd/options.hpp"
#include "gl/gl.hpp"
#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

/// What one render may take.
struct RenderBounds {
    /// Bytes for every texture and buffer the A-buffer holds for the render
    /// (its memory arithmetic: StencilRouting::memory_bytes,
    /// FragmentLists::memory_bytes); fragments past what fits are lost and
    /// counted.
    double memory = std::numeric_limits<double>::infinity();
    /// Stencil routing's pass bound (Options::max_passes); the lists capture
    /// any depth in one pass.
    int max_passes = Options::kMaxPasses;
    /// Where `memory`, not `max_passes`, would cost fragments: end the render
    /// once that is known (SurfaceReport::short_of_memory), so that the
    /// caller can split the cells.
    bool stop_if_short = false;
};

class ABuffer {
public:
    /// The kind asked for, its programs linked. Throws abcd::Error where the
    /// GL lacks what it needs.
    static std::unique_ptr<ABuffer> make(ABufferKind kind);

    virtual ~ABuffer() = default;

    virtual ABufferKind kind() const = 0;

    /// Renders `vertices` (triangles, each in its vertices' cell) into a
    /// width x height A-buffer holding `cells`, which must not overlap. A
    /// fragment is kept where the triangle holds the pixel centre, or
    /// (`conservative`) wherever it touches the pixel, and only inside the
    /// triangle's cell; its depth interval is the plane's range over the
    /// pixel with `slope_aware` or `conservative`, else the depth at the
    /// centre. Fragments past `bounds` are lost and counted per cell and in
    /// overflowed_pixels. The storage grows on demand (growable.hpp) and is
    /// kept between renders.
    virtual SurfaceReport render(std::span<const Cell> cells, int width, int height,
                                 std::span<const SurfaceVertex> vertices, bool slope_aware, bool conservative,
                                 const RenderBounds& bounds) = 0;

    /// Bytes a width x height render of `triangles` triangles in `cells`
    /// cells holds before its first fragment: one layer of stencil
    /// routing, the lists' per-pixel storage; with the prepared triangles.
    virtual std::uint64_t least_bytes(int width, int height, std::size_t triangles, std::size_t cells) const = 0;

    /// Whether conservative mode at resolution 0 may choose each view's side
    /// by resolution.cpp's cost model, which was fitted on this kind's costs.
    virtual bool prices_sides() const = 0;

    /// The last render as its readers see it.
    virtual FragmentSource source() const = 0;
    /// The #define lines of the shaders that read this kind
    /// (abuffer_read.glsl and cell_totals.comp's variant).
    virtual std::string read_defines() const = 0;
    /// Binds the last render's storage and sets the uniforms with which
    /// `program`, built with read_defines(), opens pixels (open_pixel).
    virtual void bind_for_reading(GLuint program) const = 0;
    /// Runs the compute reduction `program` (pcs_reduce.comp built with
    /// read_defines()) over the last render: one invocation a pixel
    /// (stencil routing) or a slot of the runs (the lists, a layer of
    /// invocations per PCS_REDUCE_CHUNK fragments of the deepest pixel).
    virtual void dispatch_reduction(GLuint program, std::uint32_t max_depth_complexity) const = 0;

    /// Every pixel's fragment count, row-major.
    virtual std::vector<std::uint32_t> read_counts() const = 0;
};

/// K, the samples stencil routing routes a pixel per pass on the current
/// context: GL_MAX_INTEGER_SAMPLES and GL_MAX_DEPTH_TEXTURE_SAMPLES, at most
/// 8. Queried without building the stencil routing.
int stencil_samples();

}  // namespace abcd::detail
