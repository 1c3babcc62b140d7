// The intersection-volume query (volume.hpp) against CGAL's exact volume
// (tests/support/exact_volume.cpp): the bracket holds it on every case, the
// estimate is close and the bracket narrows as the resolution grows, the
// gradient matches finite differences of the exact volume, and meshes that
// bound no volume are refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/pose.hpp"
#include "abcd/shapes.hpp"
#include "abcd/world.hpp"
#include "exact_volume.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "shapes.hpp"

using namespace abcd;

namespace {

Detector& detector()
{
    static Detector instance(test::context());
    return instance;
}

// A torus about z: ring radius R, tube radius r, outward.
Mesh torus(double R, double r, unsigned ring, unsigned tube)
{
    Mesh m;
    for (unsigned i = 0; i < ring; ++i)
        for (unsigned j = 0; j < tube; ++j) {
            const double u = 2.0 * std::numbers::pi * i / ring, v = 2.0 * std::numbers::pi * j / tube;
            m.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                     r * std::sin(v));
        }
    const auto at = [&](unsigned i, unsigned j) { return (i % ring) * tube + j % tube; };
    for (unsigned i = 0; i < ring; ++i)
        for (unsigned j = 0; j < tube; ++j) {
            m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    return m;
}

struct Pair {
    std::string name;
    const Mesh& a;
    Pose pose_a;
    const Mesh& b;
    Pose pose_b;
};

const Mesh& cube()
{
    static const Mesh m = test::box_mesh({0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f});
    return m;
}

const Mesh& sphere()
{
    static const Mesh m = uv_sphere({0.5, 32, 48});
    return m;
}

const Mesh& ring()
{
    static const Mesh m = torus(0.6, 0.2, 48, 24);
    return m;
}

const Mesh& bunny() { return test::mesh(test::data("bunny.obj")); }

// The pairs of the accuracy checks: boxes square and turned, spheres, a
// sphere against a box, a torus through a sphere, the bunny against a
// moved copy and deep inside a turned one.
std::vector<Pair> pairs()
{
    return {
        {"boxes", cube(), Pose(1.0), cube(), translation({0.5, 0.25, 0.1})},
        {"turned boxes", cube(), Pose(1.0), cube(), translation({0.3, 0.2, 0.1}) * rotation(30.0, {1, 2, 3})},
        {"spheres", sphere(), Pose(1.0), sphere(), translation({0.5, 0.1, 0.0})},
        {"sphere and box", sphere(), Pose(1.0), cube(), translation({0.1, -0.2, 0.3}) * rotation(20.0, {0, 1, 1})},
        {"torus and sphere", ring(), rotation(35.0, {1, 0, 0}), sphere(), translation({0.55, 0.05, 0.0})},
        {"bunny pair", bunny(), test::fit(bunny(), 2.0, {0, 0, 0}), bunny(),
         test::fit(bunny(), 2.0, {0.6, 0.2, 0.1}, 40.0)},
        {"deep bunnies", bunny(), test::fit(bunny(), 2.0, {0, 0, 0}), bunny(),
         test::fit(bunny(), 2.0, {0.05, 0.0, 0.0}, 90.0)},
    };
}

VolumeResult measure(const Pair& p, int resolution, bool gradient = true)
{
    VolumeOptions o;
    o.resolution = resolution;
    o.gradient = gradient;
    return detector().intersection_volume(p.a, p.pose_a, p.b, p.pose_b, o);
}

double exact(const Pair& p) { return bench::exact_intersection_volume(p.a, p.pose_a, p.b, p.pose_b); }

}  // namespace

TEST_CASE("volume: the bracket holds CGAL's exact volume and narrows as the resolution grows; the estimate is "
          "within 1% at 128",
          "[volume]")
{
    for (const Pair& p : pairs()) {
        const double v = exact(p);
        double width_before = 0.0;
        for (const int resolution : {32, 64, 128, 256}) {
            const VolumeResult r = measure(p, resolution, false);
            INFO(p.name << " at " << resolution << ": exact " << v << ", estimate " << r.volume << " in [" << r.lower
                        << ", " << r.upper << "]");
            std::printf("volume %-16s %4d exact %.6f estimate %.6f error %+.2e bracket %.2e\n", p.name.c_str(),
                        resolution, v, r.volume, (r.volume - v) / v, (r.upper - r.lower) / v);
            CHECK(r.lower <= v);
            CHECK(v <= r.upper);
            CHECK(r.lower <= r.volume);
            CHECK(r.volume <= r.upper);
            CHECK(r.stats.deep_pixels == 0);
            CHECK(r.stats.lost_pixels == 0);
            CHECK(r.stats.unsettled_pixels == 0);
            CHECK(r.stats.resolution == resolution);
            if (resolution == 128) CHECK(std::abs(r.volume - v) <= 0.01 * v);
            const double width = r.upper - r.lower;
            // Halved pixels: the uncertain band along the surfaces about halves.
            if (width_before > 0.0) CHECK(width < 0.7 * width_before);
            width_before = width;
        }
    }
}

TEST_CASE("volume: edges through pixel centres are counted from covered areas", "[volume]")
{
    // The boxes' corners fall on the pixel grid, so their faces' diagonals
    // pass through pixel centres, where no edge test can say which
    // triangle holds the centre.
    const Pair p = pairs()[0];
    const VolumeResult r = measure(p, 64);
    CHECK(r.stats.covered_pixels > 0);
    CHECK(r.stats.unsettled_pixels == 0);
    const double v = exact(p);
    CHECK(r.lower <= v);
    CHECK(v <= r.upper);
    CHECK(std::abs(r.volume - v) <= 0.01 * v);
}

TEST_CASE("volume: two spheres' lens, against the closed form", "[volume]")
{
    const double radius = 0.5;
    const Mesh fine = uv_sphere({radius, 96, 144});
    for (const double d : {0.3, 0.7}) {
        const Pair p{"lens", fine, Pose(1.0), fine, translation({d, 0.0, 0.0})};
        const double lens = std::numbers::pi * (4.0 * radius + d) * (2.0 * radius - d) * (2.0 * radius - d) / 12.0;
        const double v = exact(p);
        const VolumeResult r = measure(p, 128, false);
        INFO("centres " << d << " apart: lens " << lens << ", mesh " << v << ", estimate " << r.volume);
        CHECK(r.lower <= v);
        CHECK(v <= r.upper);
        CHECK(std::abs(r.volume - v) <= 0.01 * v);
        CHECK(std::abs(r.volume - lens) <= 0.01 * lens);
    }
}

TEST_CASE("volume: the gradient against finite differences of the exact volume", "[volume]")
{
    // A smooth displacement field of b's vertices, x -> t + M x: the
    // directional derivative sum_i g_i . d(x_i) against the exact volume's
    // central difference.
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (const Pair& p : {pairs()[2], pairs()[4], pairs()[5]}) {
        for (int field = 0; field < 2; ++field) {
            const glm::dvec3 t(unit(random), unit(random), unit(random));
            glm::dmat3 m;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) m[i][j] = 0.5 * unit(random);
            std::vector<glm::dvec3> world, displacement;
            for (const glm::vec3& x : p.b.positions) {
                world.push_back(glm::dvec3(p.pose_b * glm::dvec4(glm::dvec3(x), 1.0)));
                displacement.push_back(t + m * world.back());
            }
            const double h = 1e-4;
            Mesh plus = p.b, minus = p.b;
            for (std::size_t i = 0; i < world.size(); ++i) {
                plus.positions[i] = glm::vec3(world[i] + h * displacement[i]);
                minus.positions[i] = glm::vec3(world[i] - h * displacement[i]);
            }
            // Float positions: the difference quotient of what is measured.
            const double exact_derivative = (bench::exact_intersection_volume(p.a, p.pose_a, plus, Pose(1.0)) -
                                             bench::exact_intersection_volume(p.a, p.pose_a, minus, Pose(1.0))) /
                                            (2.0 * h);
            for (const int resolution : {64, 128, 256}) {
                const VolumeResult r = measure(p, resolution);
                REQUIRE(r.gradient_b.size() == world.size());
                double derivative = 0.0;
                for (std::size_t i = 0; i < world.size(); ++i) derivative += glm::dot(r.gradient_b[i], displacement[i]);
                const double error = std::abs(derivative - exact_derivative) / std::abs(exact_derivative);
                std::printf("gradient %-16s field %d at %4d: %.6f exact %.6f error %.2e\n", p.name.c_str(), field,
                            resolution, derivative, exact_derivative, error);
                INFO(p.name << " field " << field << " at " << resolution << ": " << derivative << " against "
                            << exact_derivative);
                CHECK(error < (resolution >= 128 ? 0.05 : 0.1));
            }
        }
    }
}

TEST_CASE("volume: a rigid object's wrench is the gradient's sum and moment, and moving along it shrinks the volume",
          "[volume]")
{
    const Pair p = pairs()[5];
    const VolumeResult r = measure(p, 128);
    glm::dvec3 sum(0.0);
    for (const glm::dvec3& g : r.gradient_b) sum += g;
    CHECK(glm::length(r.wrench_b.force + sum) <= 1e-12 * glm::length(sum));
    // The translation derivative along x: -force.x, against the exact volume.
    const double h = 1e-4;
    const double along_x = (bench::exact_intersection_volume(p.a, p.pose_a, p.b, translation({h, 0, 0}) * p.pose_b) -
                            bench::exact_intersection_volume(p.a, p.pose_a, p.b, translation({-h, 0, 0}) * p.pose_b)) /
                           (2.0 * h);
    INFO("dV/dx " << along_x << " against " << -r.wrench_b.force.x);
    CHECK(std::abs(-r.wrench_b.force.x - along_x) <= 0.05 * glm::length(r.wrench_b.force));
    // A step along the force: less volume.
    const glm::dvec3 step = 0.02 * glm::normalize(r.wrench_b.force);
    const VolumeResult moved = detector().intersection_volume(p.a, p.pose_a, p.b, translation(step) * p.pose_b);
    CHECK(moved.upper < r.lower);
    // Equal and opposite: a's force is b's reversed.
    CHECK(glm::length(r.wrench_a.force + r.wrench_b.force) <= 0.05 * glm::length(r.wrench_b.force));
}

TEST_CASE("volume: disjoint and touching boxes give a zero bracket", "[volume]")
{
    const VolumeResult apart = detector().intersection_volume(cube(), Pose(1.0), cube(), translation({2, 0, 0}));
    CHECK(apart.volume == 0.0);
    CHECK(apart.upper == 0.0);
    CHECK(!apart.roi);
    CHECK(apart.gradient_b.size() == cube().positions.size());
    const VolumeResult touching = detector().intersection_volume(cube(), Pose(1.0), cube(), translation({1, 0.5, 0}));
    CHECK(touching.roi);
    CHECK(touching.lower == 0.0);
    CHECK(touching.upper == 0.0);
}

TEST_CASE("volume: the same query gives the same volume and gradients, bit for bit", "[volume]")
{
    const Pair p = pairs()[4];
    const VolumeResult first = measure(p, 64), second = measure(p, 64);
    CHECK(first.volume == second.volume);
    CHECK(first.lower == second.lower);
    CHECK(first.upper == second.upper);
    CHECK(first.gradient_a == second.gradient_a);
    CHECK(first.gradient_b == second.gradient_b);
}

TEST_CASE("volume: precision raises the resolution until the bracket is that narrow", "[volume]")
{
    const Pair p = pairs()[2];
    VolumeOptions o;
    o.resolution = 32;
    o.precision = 0.05;
    const VolumeResult r = detector().intersection_volume(p.a, p.pose_a, p.b, p.pose_b, o);
    CHECK(r.stats.precision_met);
    CHECK(r.upper - r.lower <= 0.05 * r.volume);
    CHECK(r.stats.rounds > 1);
    CHECK(r.stats.resolution == 32 << (r.stats.rounds - 1));
    // Out of reach: stops at max_resolution and says so.
    o.precision = 1e-4;
    o.max_resolution = 64;
    const VolumeResult capped = detector().intersection_volume(p.a, p.pose_a, p.b, p.pose_b, o);
    CHECK(!capped.stats.precision_met);
    CHECK(capped.stats.resolution == 64);
}

TEST_CASE("volume: meshes that bound no volume are refused with what is wrong", "[volume]")
{
    Mesh open = cube();
    open.triangles.pop_back();
    Mesh flipped = cube();
    std::swap(flipped.triangles[0].y, flipped.triangles[0].z);
    Mesh inside_out = cube();
    for (auto& t : inside_out.triangles) std::swap(t.y, t.z);
    const auto refusal = [](const Mesh& bad, const Pose& pose) {
        try {
            detector().intersection_volume(cube(), Pose(1.0), bad, pose);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string open_message = refusal(open, Pose(1.0));
    INFO(open_message);
    CHECK(open_message.find("mesh 'b'") != std::string::npos);
    CHECK(open_message.find("3 boundary edges") != std::string::npos);
    CHECK(refusal(flipped, Pose(1.0)).find("inconsistent orientation") != std::string::npos);
    CHECK(refusal(inside_out, Pose(1.0)).find("inside out") != std::string::npos);
    // A mirroring pose turns a good mesh inside out.
    CHECK(refusal(cube(), glm::scale(Pose(1.0), glm::dvec3(-1, 1, 1))).find("inside out") != std::string::npos);
    VolumeOptions o;
    o.resolution = 4;
    CHECK_THROWS_AS(detector().intersection_volume(cube(), Pose(1.0), cube(), Pose(1.0), o), InputError);
}

TEST_CASE("volume: 1,000 random poses of closed pairs, the bracket holds CGAL's volume", "[volume][slow]")
{
    std::mt19937 random(2026);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const Mesh* meshes[] = {&cube(), &sphere(), &ring(), &bunny()};
    const double sizes[] = {1.0, 1.0, 1.6, 1.5};
    int checked = 0, overlapping = 0;
    for (int i = 0; i < 1000; ++i) {
        const int ia = static_cast<int>(random() % 4), ib = static_cast<int>(random() % 4);
        const auto pose = [&](int k) {
            const glm::dvec3 axis(unit(random), unit(random), unit(random) + 1e-3);
            return test::fit(*meshes[k], sizes[k], 0.5 * glm::dvec3(unit(random), unit(random), unit(random)),
                             180.0 * unit(random), axis);
        };
        const Pose pa = pose(ia), pb = pose(ib);
        const int resolution = 16 << (random() % 4);
        const Pair p{"random", *meshes[ia], pa, *meshes[ib], pb};
        const VolumeResult r = measure(p, resolution, false);
        const double v = exact(p);
        INFO("case " << i << ": meshes " << ia << ", " << ib << " at " << resolution << ": exact " << v << " in ["
                     << r.lower << ", " << r.upper << "]");
        CHECK(r.lower <= v);
        CHECK(v <= r.upper);
        ++checked;
        if (v > 0.0) ++overlapping;
    }
    CHECK(checked == 1000);
    CHECK(overlapping > 500);
}

TEST_CASE("volume: where llvmpipe cuts the pass's loops short the pixels are deep, and the bracket holds", "[volume]")
{
    // A flat double cone of 10,000 segments on an ellipse, 1 x 0.08 x 0.04:
    // every triangle meets an apex, and seen along z (the ROI's shortest
    // side) at 9 pixels across, it lies in one row of pixels, its apexes in
    // one pixel that then holds 20,000 fragments. llvmpipe ends the loops of
    // 8 pixels' invocations after 65,535 iterations in all, without a word:
    // the pass finds that and gives those pixels the trivial bounds (before,
    // their whole depth counted as outside). In a box, the intersection is
    // the cone, its volume exact from its tetrahedra.
    const unsigned segments = 10000;
    Mesh cone;
    cone.positions = {{0.0f, 0.0f, 0.02f}, {0.0f, 0.0f, -0.02f}};
    for (unsigned i = 0; i < segments; ++i) {
        const double angle = 2.0 * std::numbers::pi * i / segments;
        cone.positions.emplace_back(0.5 * std::cos(angle), 0.04 * std::sin(angle), 0.0);
    }
    for (unsigned i = 0; i < segments; ++i) {
        const unsigned a = 2 + i, b = 2 + (i + 1) % segments;
        cone.triangles.emplace_back(0, a, b);
        cone.triangles.emplace_back(1, b, a);
    }
    double v = 0.0;
    for (const glm::uvec3& t : cone.triangles) {
        const glm::dvec3 p(cone.positions[t.x]), q(cone.positions[t.y]), r(cone.positions[t.z]);
        v += glm::dot(p, glm::cross(q, r)) / 6.0;
    }
    REQUIRE(v > 0.0);
    const Mesh box = test::box_mesh({-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f});
    const VolumeResult r = measure({"cone in a box", cone, Pose(1.0), box, Pose(1.0)}, 9, false);
    INFO("exact " << v << " in [" << r.lower << ", " << r.upper << "], estimate " << r.volume << ", deepest "
                  << r.stats.max_depth_complexity << ", " << r.stats.deep_pixels << " deep pixels");
    CHECK(r.stats.max_depth_complexity >= 20000);
    CHECK(r.stats.deep_pixels >= 1);
    CHECK(r.lower <= v);
    CHECK(v <= r.upper);
}

TEST_CASE("volume: a World gives every colliding object pair's volume, as the Detector does", "[volume]")
{
    World world(test::context());
    const Pair p = pairs()[5];
    const ObjectId a = world.add(p.a, p.pose_a);
    const ObjectId far = world.add(cube(), translation({10, 0, 0}));
    const ObjectId b = world.add(p.b, p.pose_b);
    const Frame frame = world.collide();
    REQUIRE(frame.find(a, b));
    const std::vector<ObjectVolume> volumes = world.intersection_volumes(frame);
    REQUIRE(volumes.size() == 1);
    CHECK(volumes[0].a == a);
    CHECK(volumes[0].b == b);
    const VolumeResult alone = detector().intersection_volume(p.a, p.pose_a, p.b, p.pose_b);
    CHECK(volumes[0].result.volume == alone.volume);
    CHECK(volumes[0].result.upper == alone.upper);
    CHECK(volumes[0].result.gradient_b == alone.gradient_b);
    // An open object colliding is refused by its name.
    Mesh open = cube();
    open.triangles.pop_back();
    world.set_mesh(far, open);
    world.set_pose(far, p.pose_a);
    const Frame with_open = world.collide();
    REQUIRE(with_open.find(a, far));
    CHECK_THROWS_WITH(world.intersection_volumes(with_open), Catch::Contains("object 1"));
}
