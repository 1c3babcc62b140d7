// abcd: what a collision query may vary, with documented defaults.
#pragma once
#include "abcd/export.hpp"

#include <optional>

#include "abcd/mesh.hpp"
#include "abcd/option_table.hpp"

namespace abcd {

/// The direction the ROI is viewed along (the A-buffer's depth axis).
enum class Axis {
    Auto,  ///< the ROI's shortest extent: the two longer ones get the pixels
    X,
    Y,
    Z,
    /// A fixed oblique direction, (1, 1 + sqrt 2, 1 + 2 sqrt 2) normalised:
    /// an axis view sees the faces of axis-aligned geometry edge-on, where
    /// the fast mode's pixel centres find none of their pairs; this one keeps
    /// every face with an axis-aligned or 45-degree normal at least 12.5
    /// degrees from edge-on, the most one direction can. The view volume is
    /// the box around the ROI aligned with the view, larger than the ROI: at
    /// one resolution its pixels are coarser than an axis view's, with
    /// pixel_size or resolution 0 it gets more of them instead.
    Skew,
};

/// What the A-buffer holds.
enum class Mode {
    /// The paper's: a triangle's fragment at every pixel whose centre it
    /// holds. Pairs whose intersection no pixel centre sees are missed, and
    /// Stats::complete() says so.
    Fast,
    /// A fragment at every pixel the triangle touches, with its depth range
    /// over the pixel: every intersecting pair becomes a PCS (docs/conservative.md
    /// has the argument), for more fragments and PCSs. Misses nothing unless
    /// Stats::complete() is false (a pass or memory bound was reached).
    Conservative,
};

/// How the A-buffer holds a pixel's fragments.
enum class ABufferKind {
    /// The paper's: a multisample target with stencil routing, K fragments a
    /// pixel per pass (K = GL_MAX_INTEGER_SAMPLES, 4 on llvmpipe), as many
    /// passes as the deepest pixel needs.
    Stencil,
    /// Fragment lists: one pass counts and records every fragment, then a
    /// prefix sum and a filing pass (compute) put them in per-pixel runs;
    /// every fragment in one geometry pass, whatever the depth complexity
    /// (two when the record buffer must grow). The same fragments as
    /// Stencil, in the same order.
    Lists,
};

/// How the PCSs are compacted on the GPU before read-back.
enum class Reduction {
    /// The paper's: a geometry shader per pixel writing PCSs by transform
    /// feedback.
    TransformFeedback,
    /// A compute shader per pixel appending PCSs to a buffer. The same PCSs.
    Compute,
};

/// The word for each value of the enums above, in enum order: how collide's
/// options, its --json and batch lines, and the Python module spell them
/// (Options::for_each_option names them).
inline constexpr const char* kAxisNames[] = {"auto", "x", "y", "z", "skew"};
inline constexpr const char* kModeNames[] = {"fast", "conservative"};
inline constexpr const char* kABufferNames[] = {"stencil", "lists"};
inline constexpr const char* kReductionNames[] = {"feedback", "compute"};
constexpr const char* name(Axis v) { return kAxisNames[static_cast<int>(v)]; }
constexpr const char* name(Mode v) { return kModeNames[static_cast<int>(v)]; }
constexpr const char* name(ABufferKind v) { return kABufferNames[static_cast<int>(v)]; }
constexpr const char* name(Reduction v) { return kReductionNames[static_cast<int>(v)]; }

struct ABCD_API Options {
    /// Mode::Conservative by default: every intersecting pair, exactly
    /// (Stats::complete() true unless a bound was reached). Mode::Fast is
    /// the paper's method, one option away: on the bundled scenes it finds
    /// 52-91% of the pairs at 128 pixels, for 0.8 to 8.5 times the
    /// default's time (docs/bench.md has both measured).
    Mode mode = Mode::Conservative;

    /// A-buffer cell side in pixels: the ROI's longer side across the view
    /// (for a skew view, its box's around the ROI) maps to this many pixels,
    /// the other side keeps square pixels. Range 1 to 4096, or 0 (the
    /// default): chosen per ROI and view, within `pixel_budget`. Conservative
    /// mode finds the same pairs at every side, so the side only sets its
    /// speed: with fragment lists a cost model of the ROI's triangles picks
    /// the cheapest (docs/settings.md, "The resolution"), with stencil
    /// routing the median triangle edge spans `edge_pixels` pixels. In fast
    /// mode accuracy grows with the side (128 is the paper's main setting,
    /// under 30% missed on a deep interpenetration): the median edge spans
    /// `edge_pixels` pixels, and the side is never below 128.
    int resolution = 0;

    /// Cell side from the ROI's extent instead: world units per pixel, the
    /// cell's longest side then ceil(ROI's longest side / pixel_size) (for
    /// a skew view, of its box around the ROI), within 1 to 4096. Above 0
    /// and at most kMaxCoordinate. Unset by default (resolution decides);
    /// set, it overrides resolution, so that pixels are the same size in
    /// every ROI.
    std::optional<double> pixel_size;

    /// The shared A-buffer's largest side in pixels: the cells of all ROIs
    /// of a query or World frame (each view of each ROI is one cell) are
    /// packed side by side into A-buffers this big, rendered and reduced
    /// once each; a larger cell gets one of its own. Range 16 to 4096
    /// (docs/settings.md, "The defaults", says why 1024).
    int abuffer_side = 1024;

    /// With resolution 0 in fast mode or with stencil routing: pixels the
    /// median longest triangle edge in the ROI should span. Above 0, at
    /// most 10^6.
    double edge_pixels = 6.0;

    /// With resolution 0: most pixels a cell may have (side at most its
    /// square root, and at least 16). Range 256 to 4096^2.
    int pixel_budget = 512 * 512;

    /// Depth threshold in world units: two fragments of one pixel form a PCS
    /// when their depth intervals come closer than this. Unset: in fast mode
    /// one pixel, i.e. the ROI's longest side / resolution, which scales with
    /// the scene and the resolution (docs/accuracy.md has the measurements
    /// behind it); in conservative mode 1e-4 of that side, a margin for float
    /// rounding, since the intervals already hold the true depths. Set: 0
    /// to kMaxCoordinate.
    std::optional<double> eps;

    /// Widens each fragment's depth by half its depth change across the
    /// pixel (the triangle plane's slope), clamped to the triangle's own depth
    /// range, before the eps test. Steep surfaces then pair as they should;
    /// off gives the paper's plain point test. (Conservative mode always
    /// uses the range.)
    bool slope_aware = true;

    /// Stencil routing only (fragment lists capture any depth in one pass):
    /// upper bound on its passes (each captures K fragments a pixel, K =
    /// GL_MAX_INTEGER_SAMPLES), from 1 to kMaxPasses (validate()). Passes run
    /// only as the deepest pixel needs them, so the bound costs nothing until
    /// it is reached; pixels deeper than K*max_passes lose fragments, and
    /// Stats::overflowed_pixels reports them. The 8-bit stencil routes at
    /// most 254 fragments a pixel, so no more than 254 / K passes run
    /// whatever the bound (63 at K = 4, 31 at K = 8): the default asks for
    /// all of them at K = 4, since conservative mode at coarse resolutions
    /// needs tens of passes.
    static constexpr int kMaxPasses = 254;
    int max_passes = 64;

    /// Upper bound on the memory of a query or World frame, in MiB, shared
    /// out as: 5/8 the A-buffer (every texture and buffer of its kind, its
    /// copy of the triangles included: stencil routing's layers, which caps
    /// the passes too, or fragment lists), 1/8 the PCS buffer on the GPU, 1/8
    /// its copy on the CPU and 1/8 the triangles prepared for the GPU, a
    /// batch of cells at a time (docs/settings.md, "The defaults", has the
    /// bytes of each). A frame whose cells do not fit is split into renders that
    /// do; a single cell that does not fit keeps what fits and reports the
    /// pixels that lost fragments (Stats::overflowed_pixels), and one whose
    /// single layer or list header does not fit is not rendered
    /// (Stats::cells_skipped). PCSs past their share are dropped and counted
    /// (Stats::pcs_dropped). Every such loss makes Stats::complete() false.
    /// Range 1 to 2^20 (1 TiB).
    int max_memory_mib = 1024;

    /// World: at most this many queries a frame (overlapping object pairs and
    /// self-colliding objects): self-collisions first, then the first pairs
    /// that the sweep over the boxes meets (the same on every run); the rest
    /// are counted in Stats::queries_skipped. Bounds a frame's work where
    /// thousands of objects overlap (n objects: up to n(n-1)/2 pairs).
    /// Range 1 to 10^7.
    int max_queries = 10000;

    /// Fragment lists by default: the same PCSs as the paper's stencil
    /// routing, in less time on llvmpipe (docs/bench.md). Stencil routing
    /// stays for the paper's method and for GPUs where fixed-function
    /// routing may win; both are tested alike.
    ABufferKind abuffer = ABufferKind::Lists;

    /// The compute reduction by default: the same PCSs, and on llvmpipe,
    /// which runs geometry shaders on one thread only, in less time
    /// (docs/bench.md). Transform feedback takes fragment lists up to 256
    /// fragments deep; deeper ones go to the compute shader
    /// (docs/architecture.md, llvmpipe's loop budget).
    Reduction reduction = Reduction::Compute;

    /// View direction of the A-buffer. With views == 3 only Axis::Skew
    /// matters (it turns the three views; any other value gives x, y, z).
    /// Auto by default, the paper's choice: the most pixels across the ROI;
    /// Skew trades them for no blind spot on axis-aligned faces
    /// (docs/accuracy.md has both measured).
    Axis axis = Axis::Auto;

    /// 1: one view (a cell of the A-buffer) along `axis`, the paper's
    /// method. 3: three orthogonal views, PCSs united: along x, y and z, or
    /// with Axis::Skew along x, y and z turned by 71.3 degrees about (1,1,1),
    /// which keeps axis-aligned and 45-degree faces at least 9.2 degrees from
    /// edge-on in every view. A pair whose intersection no pixel centre sees
    /// in one view is often seen in another, for two to four times the GPU
    /// work; 1 by default for that cost. (Measured on a deep interpenetration
    /// at 128: docs/accuracy.md; on the scenes: docs/bench.md.)
    int views = 1;

    /// Early exit, for "do these two touch at all?": the narrow phase stops
    /// at the first intersecting pair (the lowest (a, b) of the PCSs found),
    /// so Result::pairs holds at most one pair a query (in a World, one per
    /// object pair). The GPU stages run in full (they see every cell at
    /// once); what it saves is the narrow phase's remaining tests, measured
    /// in docs/queries.md. Off by default.
    bool first_contact = false;

    /// Result::normals: each pair's two triangle normals in world
    /// coordinates, beside its segment. Off by default (most callers want
    /// pairs only).
    bool normals = false;

    /// Stats::gpu_surface_ms and gpu_pcs_ms from GPU timer queries: three
    /// timestamps an A-buffer render, each waited for (on llvmpipe 1 us on
    /// the calling thread, some 25 us with worker threads). Off by default:
    /// those two stay 0; Stats::gpu_wall_ms, the GPU stages as the CPU saw
    /// them, is always measured.
    bool gpu_timings = false;

    /// Throws abcd::InputError naming the first option outside its row of
    /// for_each_option.
    void validate() const;

    /// The table of the options: f(OptionRow{name, member, help, range,
    /// words}) for each field, in declaration order. validate(), collide's
    /// command line, --help, --json and --batch lines and the Python
    /// keywords are made from it, so that a new option is its declaration
    /// above and one row here.
    template <class F>
    static constexpr void for_each_option(F&& f);
};

/// Options::views' values.
inline constexpr int kViewCounts[] = {1, 3};

template <class F>
constexpr void Options::for_each_option(F&& f)
{
    using O = Options;
    f(OptionRow{"mode",
                &O::mode,
                "conservative (every pixel touched: every pair, exactly) or fast (pixel centres only, the paper's: "
                "misses pairs)",
                {},
                kModeNames});
    f(OptionRow{"resolution",
                &O::resolution,
                "A-buffer cell side in pixels; 0: chosen per ROI from its triangles' size",
                {0, 4096}});
    f(OptionRow{"pixel_size",
                &O::pixel_size,
                "cell side from the ROI's extent instead: world units per pixel (overrides resolution)",
                {0, kMaxCoordinate, true}});
    f(OptionRow{"abuffer_side",
                &O::abuffer_side,
                "largest side of the A-buffers that the cells of all ROIs are packed into",
                {16, 4096}});
    f(OptionRow{"edge_pixels",
                &O::edge_pixels,
                "resolution 0, fast mode and stencil routing: pixels the ROI's median triangle edge spans",
                {0, 1e6, true}});
    f(OptionRow{"pixel_budget",
                &O::pixel_budget,
                "resolution 0: most pixels of a cell (its largest side is the square root, at most 4096)",
                {256, 4096.0 * 4096.0}});
    f(OptionRow{"eps",
                &O::eps,
                "depth threshold in world units (unset: one pixel in fast mode, 1e-4 of the ROI's side in "
                "conservative mode)",
                {0, kMaxCoordinate}});
    f(OptionRow{"slope_aware", &O::slope_aware,
                "fast mode: a fragment's depth interval spans its plane over the pixel (true) or is the centre's "
                "depth (false); conservative mode always spans it"});
    f(OptionRow{"max_passes",
                &O::max_passes,
                "bound on stencil-routing passes (K fragments a pixel each; the 8-bit stencil runs at most 254/K of "
                "them whatever the bound: 63 at K = 4)",
                {1, kMaxPasses}});
    f(OptionRow{"max_memory_mib",
                &O::max_memory_mib,
                "bound on a query's or frame's memory: A-buffer, PCSs, prepared triangles (what it costs is "
                "reported)",
                {1, 1 << 20}});
    f(OptionRow{"max_queries", &O::max_queries, "bound on the queries a World frame (collide --scene) runs", {1, 1e7}});
    f(OptionRow{"abuffer",
                &O::abuffer,
                "lists (count, prefix sum, scatter: every fragment in two passes) or stencil (the paper's stencil "
                "routing, K fragments a pixel a pass)",
                {},
                kABufferNames});
    f(OptionRow{"reduction",
                &O::reduction,
                "how PCSs are compacted on the GPU: compute (a compute shader) or feedback (the paper's "
                "transform-feedback geometry shader)",
                {},
                kReductionNames});
    f(OptionRow{"axis",
                &O::axis,
                "view axis: auto, x, y, z or skew (an oblique one that sees no axis-aligned face edge-on)",
                {},
                kAxisNames});
    f(OptionRow{"views",
                &O::views,
                "1: one view (along axis); 3: along x, y and z (axis skew: a skew orthogonal triple)",
                {1, 3, false, kViewCounts}});
    f(OptionRow{"first_contact", &O::first_contact,
                "stop at the first colliding pair (\"do they touch at all?\"): at most one pair a query"});
    f(OptionRow{"normals", &O::normals,
                "each pair's two triangle normals (world coordinates), beside its segment (collide: in --json)"});
    f(OptionRow{"gpu_timings", &O::gpu_timings,
                "the GPU stages' times (gpu_surface_ms, gpu_pcs_ms) from timer queries, 1 to 25 us a render"});
}

}  // namespace abcd
