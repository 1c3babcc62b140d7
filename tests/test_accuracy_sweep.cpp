// The measurements behind docs/accuracy.md (hidden: run with
// `abcd-tests "[sweep]"`): hit ratio on a deep interpenetration of two real
// meshes against eps, the slope-aware threshold, views and resolution, and
// the most any one point-sampled view could find.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "abcd/detector.hpp"
#include "gl_fixture.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/broadphase.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "test_options.hpp"
#include "views.hpp"

using namespace abcd;

namespace {

bool centre_inside(const glm::dvec2 p[3], glm::dvec2 c)
{
    const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    if (area == 0.0) return false;
    for (int e = 0; e < 3; ++e) {
        const glm::dvec2 a = p[e], b = p[(e + 1) % 3];
        if (((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) * (area > 0 ? 1 : -1) < 0) return false;
    }
    return true;
}

// True pairs whose projections along the view share at least one pixel centre:
// the most a point-sampled A-buffer of that view can report.
std::size_t seen_by_centres(const std::vector<TrianglePair>& truth, MeshView a, const std::vector<glm::dvec3>& wa,
                            MeshView b, const std::vector<glm::dvec3>& wb, const detail::View& view)
{
    std::size_t seen = 0;
    for (const auto& pair : truth) {
        glm::dvec2 p[3], q[3];
        glm::dvec2 lo(1e300), hi(-1e300);
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 pa = wa[a.triangles[pair.a][k]] - view.origin;
            const glm::dvec3 pb = wb[b.triangles[pair.b][k]] - view.origin;
            p[k] = {glm::dot(pa, view.basis.u) / view.pixel, glm::dot(pa, view.basis.v) / view.pixel};
            q[k] = {glm::dot(pb, view.basis.u) / view.pixel, glm::dot(pb, view.basis.v) / view.pixel};
            lo = glm::min(lo, glm::min(p[k], q[k]));
            hi = glm::max(hi, glm::max(p[k], q[k]));
        }
        bool found = false;
        for (int y = int(std::floor(lo.y)); y <= int(hi.y) && !found; ++y)
            for (int x = int(std::floor(lo.x)); x <= int(hi.x) && !found; ++x)
                found = centre_inside(p, {x + 0.5, y + 0.5}) && centre_inside(q, {x + 0.5, y + 0.5});
        seen += found ? 1 : 0;
    }
    return seen;
}

}  // namespace

TEST_CASE("accuracy sweep on a deep interpenetration (bunny x Wuson)", "[.][sweep]")
{
    Detector detector(test::context());
    const auto deep = test::deep_interpenetration();
    const auto truth = test::exact_pairs(deep);
    std::printf("%zu x %zu triangles, %zu colliding pairs (CGAL)\n", deep.a.triangles.size(), deep.b.triangles.size(),
                truth.size());

    const auto wa = test::world_positions(deep.a, deep.pose_a);
    const auto wb = test::world_positions(deep.b, deep.pose_b);
    const auto roi = *detail::overlap(detail::bounds(wa), detail::bounds(wb));
    std::printf(
        "\n| resolution | pairs some pixel centre sees, view along x | y | z | skew |\n|---|---|---|---|---|\n");
    for (int resolution : {64, 128, 256}) {
        std::printf("| %d |", resolution);
        for (Axis axis : {Axis::X, Axis::Y, Axis::Z, Axis::Skew}) {
            const auto view = test::axis_view(roi, resolution, axis);
            const std::size_t seen = seen_by_centres(truth, deep.a, wa, deep.b, wb, view);
            std::printf(" %.1f%% |", 100.0 * double(seen) / double(truth.size()));
        }
        std::printf("\n");
    }

    std::printf("\n| resolution | views | slope-aware | eps (px) | hit ratio | PCSs distinct | total ms |\n"
                "|---|---|---|---|---|---|---|\n");
    for (int resolution : {64, 128, 256})
        for (int views : {1, 3})
            for (bool slope : {false, true})
                for (double eps_px : {0.5, 1.0, 2.0, 4.0}) {
                    Options options = test::options();
                    options.resolution = resolution;
                    options.views = views;
                    options.slope_aware = slope;
                    const glm::dvec3 extent = roi.extent();
                    options.eps = eps_px * std::max({extent.x, extent.y, extent.z}) / resolution;
                    detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);  // warm-up
                    const Result r = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
                    const auto acc = test::accuracy(r.pairs, truth);
                    CHECK(acc.false_positives == 0);
                    std::printf("| %d | %d | %s | %.1f | %.1f%% | %llu | %.1f |\n", resolution, views,
                                slope ? "yes" : "no", eps_px, 100.0 * acc.hit_ratio(),
                                static_cast<unsigned long long>(r.stats.pcs_unique), r.stats.total_ms);
                }

    std::printf("\n| conservative, resolution | hit ratio | passes | fragments | PCSs distinct | total ms |\n"
                "|---|---|---|---|---|---|\n");
    for (int resolution : {32, 64, 128, 256}) {
        Options options = test::options();
        options.mode = Mode::Conservative;
        options.resolution = resolution;
        detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);  // warm-up
        const Result r = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
        const auto acc = test::accuracy(r.pairs, truth);
        CHECK(acc.false_positives == 0);
        CHECK((acc.found == acc.truth || !r.stats.complete()));
        std::printf("| %d | %.1f%%%s | %d | %llu | %llu | %.1f |\n", resolution, 100.0 * acc.hit_ratio(),
                    r.stats.complete() ? "" : " (incomplete)", r.stats.passes,
                    static_cast<unsigned long long>(r.stats.fragments),
                    static_cast<unsigned long long>(r.stats.pcs_unique), r.stats.total_ms);
    }
}
