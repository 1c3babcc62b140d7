// The intersection volume's GPU stage: three axis views of the ROI, each
// taken deep enough to hold every surface crossing in front of the ROI's
// far side (a ray's winding number needs all of them), rendered as
// conservative fragment lists into one A-buffer, then a compute pass
// (volume.comp) that integrates each pixel's inside intervals and samples
// the gradient at pixel centres.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "gl/gl.hpp"
#include "gl/gpu_layout.hpp"
#include "gl/growable.hpp"
#include "pipeline/broadphase.hpp"
#include "pipeline/fragment_lists.hpp"
#include "pipeline/view.hpp"

namespace abcd::detail {

/// Per-pixel flags of volume.comp.
enum VolumeFlag : std::uint32_t {
    kVolumeDeep = 1,       ///< past the pass's per-pixel bounds (or cut: kVolumeCut)
    kVolumeLost = 2,       ///< fragments lost to the memory bound
    kVolumeUnsettled = 4,  ///< coverage did not add up to whole crossings
    kVolumeCovered = 8,    ///< a cluster's crossings counted from covered areas
    kVolumeCut = 16,       ///< the pass's loops were cut short (llvmpipe's loop budget): its samples dropped
};

/// One object as the volume pass takes it: posed positions and triangles.
struct VolumeObject {
    std::span<const glm::dvec3> world;
    std::span<const glm::uvec3> triangles;
};

/// What one view of the volume pass measured, in world units.
struct ViewVolume {
    View view;
    int axis = 0;  ///< the coordinate axis it looks along
    double lower = 0.0, upper = 0.0, estimate = 0.0;
    /// Centre crossings of one object inside the other: (pixel of the view,
    /// row-major, and the fragment ID with the object bit), sorted.
    std::vector<glm::uvec2> samples;
};

struct VolumeReport {
    std::vector<ViewVolume> views;  ///< x, y and z; with no gradient asked for, one
    std::uint64_t triangles = 0, fragments = 0;
    std::uint32_t max_depth_complexity = 0;
    std::uint64_t deep_pixels = 0, lost_pixels = 0, unsettled_pixels = 0, covered_pixels = 0;
};

class VolumePass {
public:
    VolumePass();

    /// The three axis views of `roi` (the boxes' overlap, non-empty), or
    /// without `gradient` the one along its shortest extent, at
    /// `resolution` pixels across its longer side, each reaching from the
    /// nearer object's near side to the ROI's far side along its axis.
    /// `max_bytes` bounds the fragment lists.
    VolumeReport run(const VolumeObject& a, const Aabb& box_a, const VolumeObject& b, const Aabb& box_b,
                     const Aabb& roi, int resolution, bool gradient, double max_bytes);

private:
    void upload(std::size_t views);

    FragmentLists lists_;
    ProgramCache programs_;
    GrowableBuffer cells_{"abcd volume cells", sizeof(gpu::VolumeCell)};
    GrowableBuffer triangles_{"abcd volume triangles", 3 * sizeof(glm::vec4)};
    GrowableBuffer pixels_{"abcd volume pixels", sizeof(glm::vec4)};
    /// volume.comp's gradient samples: their count and cut (2 uints), then
    /// (pixel, fragment ID) each.
    GrowableBuffer samples_{"abcd volume samples", sizeof(glm::uvec2), 2 * sizeof(std::uint32_t)};
    // Scratch of one run, kept for its storage: fresh pages for these cost
    // more than filling them (a quarter of a bunny pair's query).
    std::vector<float> corners_;
    std::array<std::vector<SurfaceVertex>, 3> view_vertices_;
    /// Per view, the fragment ID each drawn triangle had (its triangle and
    /// object bit) before it was numbered in its view.
    std::array<std::vector<std::uint32_t>, 3> view_ids_;
    std::array<std::uint32_t, 3> triangle_bases_{};
    std::vector<SurfaceVertex> drawn_;
    std::vector<glm::vec4> results_;
    std::vector<glm::uvec2> samples_read_;
};

}  // namespace abcd::detail
