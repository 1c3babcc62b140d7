#include "pipeline/resolution.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace abcd::detail {

namespace {

// Fitted on llvmpipe, LP_NUM_THREADS=0, conservative mode, fragment lists
// (docs/settings.md, "The resolution"), by least squares on relative error
// over 14 mesh pairs at 8 to 256 pixels: fragments a triangle touches per
// projected area (pixels squared), perimeter (pixels) and triangle, and the
// microseconds of a query per triangle, fragment, pixel and pair step.
constexpr double kAreaFragments = 0.90, kPerimeterFragments = 0.62, kTriangleFragments = 1.22;
constexpr double kPerTriangle = 0.255, kPerFragment = 0.062, kPerPixel = 0.0094, kPerPairStep = 0.0033;
// Below about 3.5 fragments a triangle more triangle pairs share a pixel
// than the model's prices say (the narrow phase's work): every fastest side
// measured lay above.
constexpr double kLeastFragments = 3.5;

// How far the box [lo, hi] lies outside `roi` (0 where they overlap): the
// growth of `roi` at which they start to overlap.
double gap(const Aabb& roi, const glm::dvec3& lo, const glm::dvec3& hi)
{
    const glm::dvec3 outside = glm::max(glm::max(lo - roi.hi, roi.lo - hi), glm::dvec3(0.0));
    return std::max({outside.x, outside.y, outside.z});
}

}  // namespace

SideChooser::SideChooser(const Aabb& roi, double scale, const Basis& basis, int most) : roi_(roi), basis_(basis)
{
    const glm::dvec3 extent = extent_in(roi, basis);
    across_ = {extent.x, extent.y};
    for (double s = 8.0; s <= most + 0.5; s *= 1.189207115) {
        sides_.push_back(static_cast<int>(std::round(s)));
        margins_.push_back(scale / sides_.back());
    }
    if (sides_.empty()) {
        sides_.push_back(std::max(most, 1));
        margins_.push_back(scale / sides_.back());
    }
    bins_.resize(sides_.size());
}

void SideChooser::add(std::span<const glm::dvec3> positions, std::span<const glm::uvec3> triangles)
{
    const double section = across_.x * across_.y, rim = 2.0 * (across_.x + across_.y);
    for (const glm::uvec3& t : triangles) {
        const glm::dvec3 &a = positions[t[0]], &b = positions[t[1]], &c = positions[t[2]];
        const double g = gap(roi_, glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c)));
        if (!(g <= margins_.front())) continue;
        // The finest side whose grown ROI still holds it (margins shrink).
        const auto bin = std::upper_bound(margins_.begin(), margins_.end(), g, std::greater<>()) - margins_.begin() - 1;
        const glm::dvec2 p(glm::dot(b - a, basis_.u), glm::dot(b - a, basis_.v));
        const glm::dvec2 q(glm::dot(c - a, basis_.u), glm::dot(c - a, basis_.v));
        Measure& m = bins_[static_cast<std::size_t>(bin)];
        m.triangles += 1.0;
        m.area += std::min(0.5 * std::abs(p.x * q.y - p.y * q.x), section);
        m.perimeter += std::min(glm::length(p) + glm::length(q) + glm::length(q - p), rim);
    }
}

std::vector<CellEstimate> SideChooser::estimates() const
{
    std::vector<CellEstimate> out(sides_.size());
    Measure m;  // the triangles held at sides_[i]: bins i and finer
    for (std::size_t i = sides_.size(); i-- > 0;) {
        m.triangles += bins_[i].triangles;
        m.area += bins_[i].area;
        m.perimeter += bins_[i].perimeter;
        CellEstimate& e = out[i];
        e.side = sides_[i];
        e.triangles = m.triangles;
        const glm::dvec2 across = across_ + 2.0 * margins_[i];
        const double k = e.side / std::max(across.x, across.y);  // pixels a world unit
        e.pixels = std::max(1.0, std::ceil(across.x * k)) * std::max(1.0, std::ceil(across.y * k));
        e.fragments =
            kAreaFragments * m.area * k * k + kPerimeterFragments * m.perimeter * k + kTriangleFragments * m.triangles;
        // Fragments spread evenly over the pixels they can cover.
        const double covered = std::clamp(m.area * k * k + 0.5 * m.perimeter * k, 1.0, e.pixels);
        e.pair_steps = e.fragments * e.fragments / covered;
        e.cost_us = kPerTriangle * e.triangles + kPerFragment * e.fragments + kPerPixel * e.pixels +
                    kPerPairStep * e.pair_steps;
    }
    return out;
}

int SideChooser::cheapest() const
{
    const std::vector<CellEstimate> all = estimates();
    const CellEstimate* best = nullptr;
    for (const CellEstimate& e : all)
        if (e.fragments >= kLeastFragments * e.triangles && (!best || e.cost_us < best->cost_us)) best = &e;
    return best ? best->side : all.back().side;
}

}  // namespace abcd::detail
