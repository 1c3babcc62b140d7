// abcd: the intersection volume of two closed meshes, with a bracket that
// holds the exact volume and its gradient at every vertex, for simulation
// code that pushes objects apart (docs/volume.md).
#pragma once
#include "abcd/export.hpp"

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/option_table.hpp"
#include "abcd/result.hpp"

namespace abcd {

/// What an intersection-volume query may vary, with documented defaults.
struct ABCD_API VolumeOptions {
    /// Pixels across the ROI's longer side in each of the three axis views
    /// (x, y, z; each gives one component of the gradient). Range 8 to
    /// 4096. 128 by default: within 1% on the bundled test pairs
    /// (docs/volume.md has the measurements).
    int resolution = 128;

    /// The bracket's relative width (upper - lower) / volume asked for: 0
    /// (the default) runs once at `resolution`; above 0 the resolution is
    /// doubled from `resolution` until the bracket is that narrow or
    /// `max_resolution` is reached (VolumeStats::precision_met says which).
    /// Range 0 to 10^6.
    double precision = 0.0;

    /// The most pixels a side that `precision` may raise the resolution to.
    /// Range resolution to 4096.
    int max_resolution = 1024;

    /// The gradient of the volume with respect to every vertex (and the
    /// wrenches from it), which takes the three axis views. Off: the volume
    /// and bracket alone, from the one view along the ROI's shortest
    /// extent, for about a third of the work (and an estimate that averages
    /// one view, not three).
    bool gradient = true;

    /// Upper bound on the fragment lists' memory, in MiB. Pixels whose
    /// fragments do not fit are counted (VolumeStats::lost_pixels) and the
    /// bracket widened over them, so that it still holds. Range 1 to 2^20.
    int max_memory_mib = 1024;

    /// Where the torques of VolumeResult are taken about, world units;
    /// unset: each mesh's pose translation (the origin of its own frame).
    std::optional<glm::dvec3> about_a, about_b;

    /// Throws abcd::InputError naming the first option outside its row of
    /// for_each_option, or a max_resolution below resolution.
    void validate() const;

    /// The table of the volume options, as Options::for_each_option: from
    /// it come validate(), collide's --volume-* options, the "volume"
    /// object of --json and --batch lines and the Python keywords.
    template <class F>
    static constexpr void for_each_option(F&& f);
};

template <class F>
constexpr void VolumeOptions::for_each_option(F&& f)
{
    using O = VolumeOptions;
    f(OptionRow{"resolution",
                &O::resolution,
                "pixels across the ROI's longer side in each of its three axis views",
                {8, 4096}});
    f(OptionRow{"precision",
                &O::precision,
                "the bracket's relative width (upper - lower) / volume to reach by doubling the resolution; 0: one "
                "render at the resolution",
                {0, 1e6}});
    f(OptionRow{"max_resolution",
                &O::max_resolution,
                "the most pixels a side that the precision may raise the resolution to",
                {8, 4096}});
    f(OptionRow{"gradient", &O::gradient,
                "the gradient at every vertex and the wrenches (false: the volume and bracket alone, less CPU)"});
    f(OptionRow{"max_memory_mib",
                &O::max_memory_mib,
                "bound on the fragment lists' memory; pixels past it widen the bracket, which still holds",
                {1, 1 << 20}});
    f(OptionRow{"about_a", &O::about_a,
                "the point A's torque is taken about, world units (unset: A's pose translation)"});
    f(OptionRow{"about_b", &O::about_b,
                "the point B's torque is taken about, world units (unset: B's pose translation)"});
}

/// What one intersection-volume query did.
struct ABCD_API VolumeStats {
    int resolution = 0;                      ///< pixels across the ROI's longer side, the last round's
    int rounds = 0;                          ///< renders at growing resolution (precision > 0), 0 without a ROI
    int views = 0;                           ///< views rendered, last round: 3, 1 without the gradient, 0 without a ROI
    std::uint64_t triangles_rendered = 0;    ///< triangles of both meshes in the views, last round
    std::uint64_t fragments = 0;             ///< fragments the views held, last round
    std::uint32_t max_depth_complexity = 0;  ///< most fragments of one pixel, last round
    /// Pixels past the volume pass's per-pixel bounds (VolumeStats are the
    /// last round's): more than 32,767 fragments, or crossings or clusters of
    /// one object past its arrays, or loops cut short by llvmpipe's budget
    /// of 65,535 iterations for 8 pixels (docs/volume.md, "Nothing is lost
    /// silently"). Their whole depth counts as possibly inside, in `upper`,
    /// none as surely inside, and they give no gradient samples.
    std::uint64_t deep_pixels = 0;
    /// Pixels that lost fragments to max_memory_mib: as deep_pixels.
    std::uint64_t lost_pixels = 0;
    /// Pixels where a centre test was too close to call (an edge through
    /// the pixel centre, as where a mesh's vertices lie on the pixel grid):
    /// there the crossings are counted from the areas the triangles cover.
    std::uint64_t covered_pixels = 0;
    /// Pixels where the triangles' coverage did not add up to a whole
    /// number of crossings (float rounding): from there their depth counts
    /// as possibly inside.
    std::uint64_t unsettled_pixels = 0;
    std::uint64_t boundary_samples = 0;  ///< pixel centres on one mesh inside the other (the gradient's samples)
    bool precision_met = true;           ///< the bracket is as narrow as VolumeOptions::precision asked
    double setup_ms = 0.0;               ///< posing, closedness checks, views and triangle selection (CPU)
    double gpu_wall_ms = 0.0;            ///< rendering and the volume pass as the CPU saw them
    double gradient_ms = 0.0;            ///< summing the gradient's samples (CPU)
    double total_ms = 0.0;               ///< the whole call
};

/// Calls f(name, value) for every field of `stats` in declaration order:
/// the names collide --json and the Python module give, from one list, as
/// for_each_field(const Stats&) does for the pair query.
template <class F>
void for_each_field(const VolumeStats& s, F&& f)
{
    f("resolution", s.resolution);
    f("rounds", s.rounds);
    f("views", s.views);
    f("triangles_rendered", s.triangles_rendered);
    f("fragments", s.fragments);
    f("max_depth_complexity", s.max_depth_complexity);
    f("deep_pixels", s.deep_pixels);
    f("lost_pixels", s.lost_pixels);
    f("covered_pixels", s.covered_pixels);
    f("unsettled_pixels", s.unsettled_pixels);
    f("boundary_samples", s.boundary_samples);
    f("precision_met", s.precision_met);
    f("setup_ms", s.setup_ms);
    f("gpu_wall_ms", s.gpu_wall_ms);
    f("gradient_ms", s.gradient_ms);
    f("total_ms", s.total_ms);
}

/// The net effect of a gradient on a rigid object: `force` = -(sum of the
/// vertices' gradients), the translation that shrinks the volume fastest,
/// and `torque` = sum of (x - about) x (-gradient), the same for rotation
/// about `about`. Scaled by a stiffness they are a penalty response.
struct Wrench {
    glm::dvec3 force{0.0};
    glm::dvec3 torque{0.0};
};

/// The intersection volume of two closed meshes. The meshes bound what
/// their winding number counts as inside: a point is in a mesh where its
/// winding number is positive (for a closed, outward-oriented mesh that
/// does not intersect itself, its interior).
struct ABCD_API VolumeResult {
    double volume = 0.0;  ///< the estimate: each pixel centre's ray, averaged over the three views
    double lower = 0.0;   ///< the exact volume is at least this ...
    double upper = 0.0;   ///< ... and at most this: a promise, as Stats::complete() is
    /// d volume / d position of each vertex, world units (area), in the
    /// meshes' vertex order; empty with VolumeOptions::gradient off.
    std::vector<glm::dvec3> gradient_a, gradient_b;
    Wrench wrench_a, wrench_b;       ///< each mesh's, about VolumeOptions::about_a, about_b
    std::optional<BoundingBox> roi;  ///< where the boxes overlap, which holds A ∩ B; unset where they do not
    VolumeStats stats;
};

/// The wrench of `gradient` (one per vertex of `positions`) about `about`.
ABCD_API Wrench wrench_of(const std::vector<glm::dvec3>& gradient, const std::vector<glm::dvec3>& positions,
                          const glm::dvec3& about);

}  // namespace abcd
