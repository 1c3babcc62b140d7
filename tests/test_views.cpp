// The view geometry: axis views project by picking coordinates, exactly as
// before views had a basis; skew views see no axis-aligned or 45-degree face
// edge-on, and their view volume holds the ROI.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "abcd/detector.hpp"
#include "gl_fixture.hpp"
#include "pipeline/broadphase.hpp"
#include "pipeline/view.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "views.hpp"

using namespace abcd;
using namespace abcd::detail;

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Face normals of axis-aligned boxes and of 45-degree faces, one sign each.
std::vector<glm::dvec3> box_and_diagonal_normals()
{
    std::vector<glm::dvec3> normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 3; ++i)
        for (double sign : {1.0, -1.0}) {
            glm::dvec3 n(0.0);
            n[i] = 1.0;
            n[(i + 1) % 3] = sign;
            normals.push_back(glm::normalize(n));
        }
    return normals;
}

// The smallest |cos| between the view direction and a face normal: the sine
// of how far the closest of those faces is from edge-on.
double least_tilt(const Basis& basis)
{
    double least = 1.0;
    for (const glm::dvec3& n : box_and_diagonal_normals()) least = std::min(least, std::abs(glm::dot(basis.w, n)));
    return least;
}

void check_orthonormal(const Basis& b)
{
    CHECK(glm::length(b.u) == Approx(1.0).epsilon(1e-15));
    CHECK(glm::length(b.v) == Approx(1.0).epsilon(1e-15));
    CHECK(glm::length(b.w) == Approx(1.0).epsilon(1e-15));
    CHECK(std::abs(glm::dot(b.u, b.v)) < 1e-15);
    CHECK(std::abs(glm::dot(b.v, b.w)) < 1e-15);
    CHECK(std::abs(glm::dot(b.w, b.u)) < 1e-15);
    CHECK(glm::length(glm::cross(b.u, b.v) - b.w) < 1e-15);  // right-handed
}

}  // namespace

TEST_CASE("axis views pick coordinates exactly: origin, size and every vertex as by axis index", "[views]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const test::Box box = test::box(bunny);
    const Pose pose_b =
        test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.2, 0.03, 0.05), 40.0);
    // Far from the origin too, where a rounded origin would show.
    for (const Pose& place : {Pose(1.0), glm::translate(Pose(1.0), glm::dvec3(1e5, -3e4, 7.0))}) {
        const auto wa = test::world_positions(bunny, place);
        const auto wb = test::world_positions(bunny, place * pose_b);
        const Aabb roi = overlap(bounds(wa), bounds(wb))->grown(0.01);
        const glm::dvec3 extent = roi.extent();
        int shortest = 0;
        for (int i = 1; i < 3; ++i)
            if (extent[i] < extent[shortest]) shortest = i;
        for (Axis axis : {Axis::Auto, Axis::X, Axis::Y, Axis::Z}) {
            const int k = axis == Axis::Auto ? shortest : static_cast<int>(axis) - static_cast<int>(Axis::X);
            const int u = (k + 1) % 3, v = (k + 2) % 3;
            const View view = test::axis_view(roi, 64, axis);
            INFO("axis " << k);
            CHECK(view.axis() == k);
            CHECK(view.origin == roi.lo);
            CHECK(view.depth == extent[k]);
            CHECK(view.pixel == std::max(extent[u], extent[v]) / 64);
            CHECK(view.width == static_cast<int>(std::ceil(extent[u] / view.pixel)));
            CHECK(view.height == static_cast<int>(std::ceil(extent[v] / view.pixel)));
            std::vector<SurfaceVertex> vertices;
            append_surface(wa, bunny.triangles, roi, view, 0, vertices);
            REQUIRE(vertices.size() > 300);
            std::size_t differ = 0, k_vertex = 0;
            for (const auto& t : bunny.triangles) {
                const glm::dvec3 lo = glm::min(wa[t[0]], glm::min(wa[t[1]], wa[t[2]]));
                const glm::dvec3 hi = glm::max(wa[t[0]], glm::max(wa[t[1]], wa[t[2]]));
                if (!overlap(roi, {lo, hi})) continue;
                for (int c = 0; c < 3; ++c, ++k_vertex) {
                    const glm::dvec3 local = wa[t[c]] - roi.lo;
                    const SurfaceVertex& out = vertices[k_vertex];
                    differ += same_bits(out.x, static_cast<float>(local[u] / view.pixel)) &&
                                      same_bits(out.y, static_cast<float>(local[v] / view.pixel)) &&
                                      same_bits(out.depth, static_cast<float>(local[k] / view.pixel))
                                  ? 0
                                  : 1;
                }
            }
            CHECK(k_vertex == vertices.size());
            CHECK(differ == 0);
        }
    }
}

TEST_CASE("axis views: Auto is the shortest axis, and three views ignore any axis but Skew", "[views]")
{
    Detector detector(test::context());
    const auto deep = test::deep_interpenetration();
    Options options;
    options.resolution = 64;
    const Result automatic = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    REQUIRE(automatic.stats.axis >= 0);
    REQUIRE(automatic.stats.axis <= 2);
    options.axis = static_cast<Axis>(static_cast<int>(Axis::X) + automatic.stats.axis);
    const Result chosen = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    CHECK(chosen.pairs == automatic.pairs);
    CHECK(chosen.stats.pcs == automatic.stats.pcs);
    CHECK(chosen.stats.fragments == automatic.stats.fragments);
    options.views = 3;
    const Result three = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    options.axis = Axis::Auto;
    const Result three_auto = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    CHECK(three.pairs == three_auto.pairs);
    CHECK(three.stats.pcs == three_auto.stats.pcs);
    CHECK(three.stats.axis == 0);
    options.axis = Axis::Skew;
    const Result skew_three = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    CHECK(skew_three.stats.axis == 3);
    CHECK(skew_three.stats.views == 3);
}

TEST_CASE("skew bases are orthonormal and see no axis-aligned or 45-degree face near edge-on", "[views]")
{
    check_orthonormal(skew_basis());
    CHECK(least_tilt(skew_basis()) > 0.2157);  // 12.5 degrees
    for (int i = 0; i < 3; ++i) {
        INFO("view " << i << " of the triple");
        const Basis& b = skew_triple()[i];
        check_orthonormal(b);
        CHECK(least_tilt(b) > 0.1601);  // 9.2 degrees
        CHECK(std::abs(glm::dot(b.w, skew_triple()[(i + 1) % 3].w)) < 1e-15);
    }
    // The axis views, for contrast: every box face is edge-on to two of them.
    for (int i = 0; i < 3; ++i) CHECK(least_tilt(axis_basis(i)) == 0.0);
}

TEST_CASE("a skew view's volume holds the ROI, near the origin and far from it", "[views]")
{
    for (const glm::dvec3 shift : {glm::dvec3(0.0), glm::dvec3(1e5, -2e5, 3e4)}) {
        const Aabb roi{shift + glm::dvec3(-0.3, 0.1, 0.2), shift + glm::dvec3(0.9, 0.4, 1.7)};
        for (const Basis& basis : {skew_basis(), skew_triple()[0], skew_triple()[1], skew_triple()[2]}) {
            const View view = make_view(roi, 100, basis);
            CHECK(view.axis() == 3);
            const glm::dvec3 size = extent_in(roi, basis);
            CHECK(std::max(view.width, view.height) == 100);
            CHECK(view.pixel == std::max(size.x, size.y) / 100);
            CHECK(view.depth == size.z);
            // A margin for the rounding of the frame, far below a pixel.
            const double slack = 1e-12 * std::max(1.0, glm::length(shift));
            for (int i = 0; i < 8; ++i) {
                const glm::dvec3 corner((i & 1) ? roi.hi.x : roi.lo.x, (i & 2) ? roi.hi.y : roi.lo.y,
                                        (i & 4) ? roi.hi.z : roi.lo.z);
                const glm::dvec3 local = corner - view.origin;
                CHECK(glm::dot(local, basis.u) >= -slack);
                CHECK(glm::dot(local, basis.v) >= -slack);
                CHECK(glm::dot(local, basis.w) >= -slack);
                CHECK(glm::dot(local, basis.u) <= view.width * view.pixel + slack);
                CHECK(glm::dot(local, basis.v) <= view.height * view.pixel + slack);
                CHECK(glm::dot(local, basis.w) <= view.depth + slack);
            }
        }
    }
}

TEST_CASE("pixel_size and resolution 0 keep their pixel size in a skew view", "[views]")
{
    Detector detector(test::context());
    const auto deep = test::deep_interpenetration();
    for (bool by_size : {true, false}) {
        Options options;
        if (by_size)
            options.pixel_size = 0.05;
        else
            options.resolution = 0;
        const Result axis = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
        options.axis = Axis::Skew;
        const Result skew = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
        INFO((by_size ? "pixel_size" : "resolution 0")
             << ": axis view " << axis.stats.pixel_size << ", skew " << skew.stats.pixel_size);
        // The skew cell is larger instead: within a pixel's rounding of the ROI's.
        CHECK(skew.stats.pixel_size <= axis.stats.pixel_size * 1.05);
        CHECK(std::max(skew.stats.width, skew.stats.height) > std::max(axis.stats.width, axis.stats.height));
    }
}
