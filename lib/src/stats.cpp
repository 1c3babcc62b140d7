#include "abcd/result.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace abcd {

Stats& Stats::add(const Stats& o)
{
    views += o.views;
    abuffers += o.abuffers;
    passes += o.passes;
    triangles_rendered += o.triangles_rendered;
    fragments += o.fragments;
    fragments_captured += o.fragments_captured;
    max_depth_complexity = std::max(max_depth_complexity, o.max_depth_complexity);
    overflowed_pixels += o.overflowed_pixels;
    cells_skipped += o.cells_skipped;
    pcs += o.pcs;
    pcs_dropped += o.pcs_dropped;
    queries_skipped += o.queries_skipped;
    pcs_unique += o.pcs_unique;
    collisions += o.collisions;
    feedback_regrows += o.feedback_regrows;
    bytes_copied += o.bytes_copied;
    point_sampled = point_sampled || o.point_sampled;
    broadphase_ms += o.broadphase_ms;
    gpu_surface_ms += o.gpu_surface_ms;
    gpu_pcs_ms += o.gpu_pcs_ms;
    gpu_wall_ms += o.gpu_wall_ms;
    narrowphase_ms += o.narrowphase_ms;
    total_ms += o.total_ms;
    // A sum of cell sizes or axes would mean nothing: the first one stands.
    if (resolution == 0) resolution = o.resolution;
    if (width == 0 && height == 0) {
        width = o.width;
        height = o.height;
    }
    if (axis < 0) axis = o.axis;
    if (samples == 0) samples = o.samples;
    if (eps == 0.0) eps = o.eps;
    if (pixel_size == 0.0) pixel_size = o.pixel_size;
    return *this;
}

std::vector<std::string> Stats::incomplete_reasons() const
{
    std::vector<std::string> reasons;
    const auto count = [&](std::uint64_t n, const char* what) {
        if (n > 0) reasons.push_back(std::to_string(n) + what);
    };
    if (point_sampled)
        reasons.emplace_back("fast mode keeps pixel centres only: a pair whose intersection none of them sees is "
                             "missed (conservative mode finds every pair)");
    count(overflowed_pixels, " pixels lost fragments at max_passes or max_memory_mib");
    count(cells_skipped, " cells were not rendered: one layer or list header alone passes max_memory_mib");
    count(pcs_dropped, " PCSs or more were dropped at the PCS buffer's share of max_memory_mib");
    count(queries_skipped, " overlapping object pairs were not queried (max_queries)");
    return reasons;
}

}  // namespace abcd
