// The exact reference for intersection volumes (tests/support/exact_volume.cpp,
// CGAL's corefinement): what the intersection volume query will be measured
// against, checked here on cases whose volume is known.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "abcd/pose.hpp"
#include "abcd/shapes.hpp"
#include "exact_volume.hpp"
#include "shapes.hpp"

using namespace abcd;

namespace {

const std::vector<glm::vec3> kCorners = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const std::vector<glm::uvec3> kCube = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                       {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};

}  // namespace

TEST_CASE("the exact intersection volume of boxes is their overlap's, to the last bit", "[volume]")
{
    const MeshView cube{kCorners, kCube};
    CHECK(bench::exact_intersection_volume(cube, Pose(1.0), cube, translation({0.5, 0.25, 0.0})) == 0.375);
    CHECK(bench::exact_intersection_volume(cube, Pose(1.0), cube, Pose(1.0)) == 1.0);
    CHECK(bench::exact_intersection_volume(cube, Pose(1.0), cube, translation({3.0, 0.0, 0.0})) == 0.0);
    // A cube turned 45 degrees about its centre inside a larger one: all of
    // it (the turn rounds its corners' coordinates, not its volume by more
    // than that).
    const Mesh big = test::box_mesh({-1.0f, -1.0f, -1.0f}, {2.0f, 2.0f, 2.0f});
    const Pose turn = translation({0.5, 0.5, 0.5}) * rotation(45.0, {0, 0, 1}) * translation({-0.5, -0.5, -0.5});
    CHECK(std::abs(bench::exact_intersection_volume(big, Pose(1.0), cube, turn) - 1.0) < 1e-12);
}

TEST_CASE("the exact intersection volume of two fine spheres is within 1% of the lens in closed form", "[volume]")
{
    const double r = 0.5;
    const Mesh sphere = uv_sphere({r, 64, 96});
    for (const double d : {0.2, 0.5, 0.8}) {
        INFO("centres " << d << " apart");
        const double lens = std::numbers::pi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;
        const double v = bench::exact_intersection_volume(sphere, Pose(1.0), sphere, translation({d, 0.0, 0.0}));
        CHECK(std::abs(v - lens) < 0.01 * lens);
        CHECK(v < lens);  // the mesh is inscribed in its sphere
    }
}

TEST_CASE("the exact intersection volume refuses a mesh that bounds no volume", "[volume]")
{
    const std::vector<glm::uvec3> open(kCube.begin(), kCube.end() - 1);
    CHECK_THROWS_AS(
        bench::exact_intersection_volume(MeshView{kCorners, open}, Pose(1.0), MeshView{kCorners, kCube}, Pose(1.0)),
        std::runtime_error);
}
