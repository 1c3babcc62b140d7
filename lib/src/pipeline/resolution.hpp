// Resolution 0 in conservative mode: the cell side chosen per view of a ROI
// by a cost model of what is known before rendering. Conservative mode finds
// the same pairs at every side, so the side sets only the speed, and the time
// is U-shaped in it: coarse cells pile fragments into deep pixels (the sort
// is quadratic in a pixel's depth, and more triangle pairs share a pixel for
// the narrow phase), fine ones spend per pixel and per fragment. The model
// prices the triangles' projected sizes at each candidate side with costs
// fitted on llvmpipe (docs/settings.md, "The resolution").
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/broadphase.hpp"
#include "pipeline/view.hpp"

namespace abcd::detail {

/// What the model expects one view at one side to hold and cost.
struct CellEstimate {
    int side = 0;
    double triangles = 0.0;  ///< in the ROI grown by a pixel, as the pipeline grows it
    double pixels = 0.0;
    double fragments = 0.0;
    double pair_steps = 0.0;  ///< the sum over pixels of the squared depth
    double cost_us = 0.0;
};

/// Chooses the side of one view of a ROI: feed it both meshes' triangles,
/// then ask. `roi` is the ungrown ROI, `scale` the length a side's pixels
/// divide (the pipeline grows the ROI by scale / side), `basis` the view's.
class SideChooser {
public:
    SideChooser(const Aabb& roi, double scale, const Basis& basis, int most);

    /// Measures the triangles of `triangles` over `positions` that the ROI
    /// grown at some candidate side would hold.
    void add(std::span<const glm::dvec3> positions, std::span<const glm::uvec3> triangles);

    /// The estimate at every candidate side, from 8 to `most` a factor of
    /// 2^(1/4) apart.
    std::vector<CellEstimate> estimates() const;

    /// The candidate side of lowest estimated cost among those where a
    /// triangle touches, on average, at least kLeastFragments pixels.
    int cheapest() const;

private:
    struct Measure {
        double triangles = 0.0, area = 0.0, perimeter = 0.0;
    };
    Aabb roi_;
    Basis basis_;
    glm::dvec2 across_;            // the ROI's extent along u and v
    std::vector<int> sides_;       // candidates, coarsest first
    std::vector<double> margins_;  // the ROI's growth at each
    std::vector<Measure> bins_;    // bins_[i]: triangles that the ROI grown at sides_[i] holds, not at sides_[i+1]
};

}  // namespace abcd::detail
