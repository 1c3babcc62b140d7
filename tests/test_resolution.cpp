// Resolution 0 in conservative mode (resolution.hpp): the cost model's
// fragment estimates against what the A-buffer holds, and its choice.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/detector.hpp"
#include "gl_fixture.hpp"
#include "pipeline/broadphase.hpp"
#include "pipeline/resolution.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "shapes.hpp"
#include "test_options.hpp"

using namespace abcd;
using namespace abcd::detail;

namespace {

struct Pair {
    std::string name;
    Mesh a, b;
    Pose pose_a, pose_b;
};

std::vector<Pair> pairs()
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const Mesh sphere = test::sphere_mesh({0, 0, 0}, 1.0f, 40, 80);
    const test::MeshPair deep = test::deep_interpenetration();
    return {
        {"bunny x turned bunny", bunny, bunny, Pose(1.0),
         glm::rotate(glm::translate(Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0))},
        {"spheres of 6K", sphere, sphere, Pose(1.0), glm::translate(Pose(1.0), {1.1, 0.2, 0.1})},
        {"bunny x Wuson, deep", deep.a, deep.b, deep.pose_a, deep.pose_b},
    };
}

}  // namespace

TEST_CASE("the cost model's fragment estimates hold what the A-buffer holds, and it picks a side it priced",
          "[resolution]")
{
    Detector detector(test::context());
    // The model prices the fragment lists' sides (ABuffer::prices_sides):
    // the lists, whatever ABCD_TEST_PIPELINE chooses.
    Options lists = test::options();
    lists.abuffer = ABufferKind::Lists;
    for (const Pair& p : pairs()) {
        const auto world_a = test::world_positions(p.a, p.pose_a), world_b = test::world_positions(p.b, p.pose_b);
        const Aabb roi = *overlap(bounds(world_a), bounds(world_b));
        const glm::dvec3 extent = roi.extent();
        const Basis basis = view_bases(roi, Axis::Auto, 1).front();
        SideChooser chooser(roi, std::max({extent.x, extent.y, extent.z}), basis, 512);
        chooser.add(world_a, p.a.triangles);
        chooser.add(world_b, p.b.triangles);
        const std::vector<CellEstimate> estimates = chooser.estimates();
        REQUIRE(estimates.size() > 10);
        CHECK(estimates.front().side == 8);
        CHECK(estimates.back().side <= 512);
        for (const CellEstimate& e : estimates) {
            if (e.side > 256) continue;
            Options options = lists;
            options.resolution = e.side;
            const Result r = detector.collide(p.a, p.pose_a, p.b, p.pose_b, options);
            INFO(p.name << " at " << e.side << ": " << r.stats.fragments << " fragments, " << e.fragments
                        << " estimated");
            CHECK(e.fragments > 0.6 * double(r.stats.fragments));
            CHECK(e.fragments < 1.6 * double(r.stats.fragments));
            CHECK(e.pixels >= double(r.stats.width) * r.stats.height);
        }
        // What resolution 0 does: the side the model prices lowest.
        const int side = chooser.cheapest();
        const auto priced =
            std::find_if(estimates.begin(), estimates.end(), [&](const CellEstimate& e) { return e.side == side; });
        REQUIRE(priced != estimates.end());
        Options automatic = lists;
        automatic.resolution = 0;
        CHECK(detector.collide(p.a, p.pose_a, p.b, p.pose_b, automatic).stats.resolution == side);
        // Neither end of the range: the time is U-shaped in the side here.
        CHECK(side > 8);
        CHECK(side < 256);
    }
}
