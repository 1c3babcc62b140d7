// The pose helpers of <abcd/pose.hpp>: what a consumer needs to place a mesh
// without GLM's extension headers.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/error.hpp"
#include "abcd/pose.hpp"

using namespace abcd;

TEST_CASE("translation, rotation and pose_from_rows build the matrices they name", "[pose]")
{
    CHECK(translation({1, 2, 3}) == glm::translate(Pose(1.0), glm::dvec3(1, 2, 3)));
    // A quarter turn about z takes x to y; the axis need not be unit length.
    const glm::dvec4 turned = rotation(90.0, {0, 0, 5}) * glm::dvec4(1, 0, 0, 1);
    CHECK(turned.x == Approx(0.0).margin(1e-15));
    CHECK(turned.y == Approx(1.0));
    // Turn, then move: the order of a matrix product.
    const glm::dvec4 placed = (translation({10, 0, 0}) * rotation(90.0, {0, 0, 1})) * glm::dvec4(1, 0, 0, 1);
    CHECK(placed.x == Approx(10.0));
    CHECK(placed.y == Approx(1.0));
    // Rows as printed: translation in the last column.
    const std::array<double, 16> rows{1, 0, 0, 4, 0, 1, 0, 5, 0, 0, 1, 6, 0, 0, 0, 1};
    CHECK(pose_from_rows(rows) == translation({4, 5, 6}));
}

TEST_CASE("the pose helpers refuse what has no pose", "[pose]")
{
    CHECK_THROWS_AS(rotation(30.0, {0, 0, 0}), InputError);
    CHECK_THROWS_AS(rotation(std::numeric_limits<double>::quiet_NaN(), {0, 0, 1}), InputError);
    std::array<double, 16> rows{};
    rows[5] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH(pose_from_rows(rows), Catch::Contains("(1, 1)"));
}
