// abcd: what a collision query returns.
#pragma once
#include "abcd/export.hpp"

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/vec3.hpp>

namespace abcd {

/// Triangle `a` of the first mesh against triangle `b` of the second (for
/// self-collision: two triangles of one mesh, a < b).
struct TrianglePair {
    std::uint32_t a = 0;
    std::uint32_t b = 0;
    auto operator<=>(const TrianglePair&) const = default;
};

/// Where two triangles meet, in world coordinates (a == b for one point;
/// for coplanar overlap, the longest chord of the overlap polygon).
struct Segment {
    glm::dvec3 a{0.0};
    glm::dvec3 b{0.0};
};

/// The planes of two intersecting triangles: each one's unit normal, in
/// world coordinates, oriented by its corner order (counter-clockwise seen
/// from the side it points to); zero for a degenerate triangle (a segment
/// or a point has no plane).
struct ContactNormals {
    glm::dvec3 a{0.0};
    glm::dvec3 b{0.0};
};

/// An axis-aligned box in world coordinates.
struct BoundingBox {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
};

/// One view of a query's region of interest as the A-buffer rendered it: an
/// orthographic cell of width x height square pixels looking along w. World
/// point p lies at pixel (dot(p - origin, u), dot(p - origin, v)) /
/// pixel_size, at depth dot(p - origin, w) in [0, depth]. u, v, w are a
/// right-handed orthonormal frame; an axis view's are coordinate axes.
struct ViewCell {
    glm::dvec3 origin{0.0};
    glm::dvec3 u{1.0, 0.0, 0.0}, v{0.0, 1.0, 0.0}, w{0.0, 0.0, 1.0};
    double pixel_size = 0.0;
    int width = 0, height = 0;
    double depth = 0.0;  ///< the view volume's extent along w, world units
};

struct ABCD_API Stats {
    // Sizes: every buffer that could fill up says how full it was.
    // With several views, sizes and times add up over them and width,
    // height and axis are the first view's. Queries of one World frame share
    // A-buffers: a query's passes and GPU times are those of the A-buffers
    // its cells were in; Frame::stats counts each A-buffer once.
    int views = 0;       ///< views rendered, each in its own cell (0: no ROI, no GPU work)
    int abuffers = 0;    ///< A-buffer renders those cells were packed into
    int resolution = 0;  ///< cell side used (Options::resolution, or the one chosen for it; a skew view chosen by pixel
                         ///< size gets more)
    int width = 0, height = 0;  ///< cell in pixels (first view; in Frame::stats, the first A-buffer)
    int axis = -1;              ///< view axis 0/1/2 (x/y/z), 3 for a skew view (Axis::Skew), -1 without a ROI
    int samples = 0;            ///< K, fragments per pixel per pass
    int passes = 0;             ///< stencil-routing passes run
    std::uint64_t triangles_rendered = 0;    ///< triangles of both meshes that touch the ROI
    std::uint64_t fragments = 0;             ///< fragments generated in the ROI
    std::uint64_t fragments_captured = 0;    ///< of those, held in the A-buffer
    std::uint32_t max_depth_complexity = 0;  ///< most fragments of one pixel
    std::uint64_t overflowed_pixels = 0;     ///< pixels deeper than K*max_passes: fragments lost
    std::uint64_t cells_skipped = 0;  ///< cells not rendered: one layer or list header alone passes max_memory_mib
    std::uint64_t pcs = 0;            ///< PCSs from the GPU, duplicates included
    std::uint64_t pcs_dropped = 0;    ///< PCSs lost at the PCS buffer's memory bound (compute reduction: a lower bound)
    std::uint64_t queries_skipped = 0;  ///< World: overlapping object pairs not queried (Options::max_queries)
    std::uint64_t pcs_unique = 0;       ///< distinct triangle pairs tested exactly (first_contact: up to the first hit)
    std::uint64_t collisions = 0;       ///< pairs that intersect
    int feedback_regrows = 0;           ///< reductions run again with a larger buffer
    double eps = 0.0;                   ///< depth threshold used, world units
    double pixel_size = 0.0;            ///< world units per pixel (first view)
    std::uint64_t bytes_copied =
        0;  ///< bytes made from the caller's meshes: posed positions in doubles, repacked indices
    /// Fast mode rendered a view: it keeps only pixels whose centre a
    /// triangle holds, so a pair whose intersection no pixel centre sees
    /// can be missing (Mode::Fast).
    bool point_sampled = false;

    // Times in milliseconds: CPU stages by steady clock, GPU stages by timer
    // queries (Options::gpu_timings; 0 without).
    double broadphase_ms = 0.0;   ///< AABBs, ROI and the selection of triangles in it (CPU)
    double gpu_surface_ms = 0.0;  ///< surface buffering: the A-buffer's passes (Options::gpu_timings)
    double gpu_pcs_ms = 0.0;      ///< PCS reduction (Options::gpu_timings)
    double gpu_wall_ms = 0.0;     ///< wall time of the GPU stages as the CPU saw it (waits, read-backs)
    double narrowphase_ms = 0.0;  ///< de-duplication and exact triangle tests
    double total_ms = 0.0;        ///< the whole call

    /// True only where no intersecting pair can be missing: conservative
    /// mode (or no view to render), and no bound cost work that could hold
    /// pairs: no fragments lost (overflowed_pixels), cells not rendered,
    /// PCSs dropped or object pairs not queried. incomplete_reasons() says
    /// why not.
    bool complete() const
    {
        return !point_sampled && overflowed_pixels == 0 && cells_skipped == 0 && pcs_dropped == 0 &&
               queries_skipped == 0;
    }

    /// Why complete() is false, one sentence a cause (empty where it is true).
    std::vector<std::string> incomplete_reasons() const;

    /// Adds `other`'s work to this one's, each field by its Merge rule in
    /// for_each_member: counts and times add up, max_depth_complexity is the
    /// larger; the fields that describe one view or A-buffer (resolution,
    /// width, height, axis, samples, eps, pixel_size) keep this one's where
    /// it has them, else take `other`'s.
    Stats& add(const Stats& other);
};

/// Stats::axis as the word collide --json and the Python module give it:
/// "x", "y", "z" (Options::axis's spellings), "skew", or "none" where no
/// view was rendered.
constexpr const char* axis_word(int axis)
{
    return axis == 0 ? "x" : axis == 1 ? "y" : axis == 2 ? "z" : axis == 3 ? "skew" : "none";
}

/// How Stats::add merges a field of another Stats into this one's.
enum class Merge {
    Sum,    ///< counts and times add up
    Max,    ///< the larger
    Any,    ///< true if either is
    First,  ///< a field that describes one view or A-buffer: this one's where it has one (non-zero; axis: >= 0)
};

/// The table of Stats' fields, in declaration order: f(name, member, merge)
/// for each. Stats::add and for_each_field come from it, and through
/// for_each_field the names collide --json and the Python module give, so
/// that a new field is its declaration and one line here.
template <class F>
constexpr void for_each_member(F&& f)
{
    f("views", &Stats::views, Merge::Sum);
    f("abuffers", &Stats::abuffers, Merge::Sum);
    f("resolution", &Stats::resolution, Merge::First);
    f("width", &Stats::width, Merge::First);
    f("height", &Stats::height, Merge::First);
    f("axis", &Stats::axis, Merge::First);
    f("samples", &Stats::samples, Merge::First);
    f("passes", &Stats::passes, Merge::Sum);
    f("triangles_rendered", &Stats::triangles_rendered, Merge::Sum);
    f("fragments", &Stats::fragments, Merge::Sum);
    f("fragments_captured", &Stats::fragments_captured, Merge::Sum);
    f("max_depth_complexity", &Stats::max_depth_complexity, Merge::Max);
    f("overflowed_pixels", &Stats::overflowed_pixels, Merge::Sum);
    f("cells_skipped", &Stats::cells_skipped, Merge::Sum);
    f("pcs", &Stats::pcs, Merge::Sum);
    f("pcs_dropped", &Stats::pcs_dropped, Merge::Sum);
    f("queries_skipped", &Stats::queries_skipped, Merge::Sum);
    f("pcs_unique", &Stats::pcs_unique, Merge::Sum);
    f("collisions", &Stats::collisions, Merge::Sum);
    f("feedback_regrows", &Stats::feedback_regrows, Merge::Sum);
    f("eps", &Stats::eps, Merge::First);
    f("pixel_size", &Stats::pixel_size, Merge::First);
    f("bytes_copied", &Stats::bytes_copied, Merge::Sum);
    f("point_sampled", &Stats::point_sampled, Merge::Any);
    f("broadphase_ms", &Stats::broadphase_ms, Merge::Sum);
    f("gpu_surface_ms", &Stats::gpu_surface_ms, Merge::Sum);
    f("gpu_pcs_ms", &Stats::gpu_pcs_ms, Merge::Sum);
    f("gpu_wall_ms", &Stats::gpu_wall_ms, Merge::Sum);
    f("narrowphase_ms", &Stats::narrowphase_ms, Merge::Sum);
    f("total_ms", &Stats::total_ms, Merge::Sum);
}

/// Calls f(name, value) for every field of `stats` in declaration order
/// (axis as its axis_word), then f("complete", stats.complete()) and
/// f("incomplete", stats.incomplete_reasons()).
template <class F>
void for_each_field(const Stats& s, F&& f)
{
    for_each_member([&](const char* name, auto member, Merge) {
        if constexpr (std::is_same_v<decltype(member), int Stats::*>) {
            if (member == &Stats::axis) return f(name, axis_word(s.axis));
        }
        f(name, s.*member);
    });
    f("complete", s.complete());
    f("incomplete", s.incomplete_reasons());
}

struct Result {
    std::vector<TrianglePair> pairs;      ///< sorted, distinct, every one intersecting
    std::vector<Segment> segments;        ///< segments[k] belongs to pairs[k]
    std::vector<ContactNormals> normals;  ///< normals[k] belongs to pairs[k]; empty unless Options::normals
    /// Where the boxes of the two meshes overlap (self-collision: the mesh's
    /// box), which holds every intersection; unset where they do not.
    std::optional<BoundingBox> roi;
    /// The views rendered (Stats::views of them), each the ROI grown by a
    /// pixel; for drawing what a query looked at (debug_draw).
    std::vector<ViewCell> cells;
    Stats stats;
};

}  // namespace abcd
