// Conservative mode's promise, tested like one: on geometry built to break
// image-space methods (contact at a single vertex or edge, corners a hair
// deep, slivers, triangles far larger than their ROI), every view, both
// A-buffers and resolutions from 1 to 1024, the pairs found are exactly the
// pairs the exact reference finds, and `complete` is true. Cases are drawn
// from fixed seeds, so the ones that failed before the CPU triangle setup
// (26 of the default loop's 720 queries) stay in it as regressions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/detector.hpp"
#include "gl_fixture.hpp"
#include "reference.hpp"
#include "shapes.hpp"

using namespace abcd;

namespace {

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

glm::dvec3 random_unit(Rng& rng)
{
    for (;;) {
        const glm::dvec3 v(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
        const double l = glm::length(v);
        if (l > 0.1 && l <= 1.0) return v / l;
    }
}

// A random rotation about a random axis, then a shift: applied to both
// meshes alike, so that a vertex they share stays shared in world doubles.
Pose random_pose(Rng& rng)
{
    const Pose turn = glm::rotate(Pose(1.0), uniform(rng, 0.0, 6.3), random_unit(rng));
    return glm::translate(Pose(1.0), glm::dvec3(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -3, 3))) * turn;
}

struct Case {
    std::string name;
    Mesh a, b;
    Pose pose_a{1.0}, pose_b{1.0};
};

// A tetrahedron: apex X and the three other corners, its four faces with
// X at corner position `at` (0, 1 or 2) of each face that holds it.
Mesh tetrahedron(const std::array<glm::vec3, 4>& p, int at)
{
    Mesh m;
    m.positions.assign(p.begin(), p.end());
    auto face = [&](unsigned x, unsigned y, unsigned z) {
        std::array<unsigned, 3> f{x, y, z};
        if (x == 0) std::rotate(f.begin(), f.begin() + (3 - at) % 3, f.end());
        m.triangles.push_back({f[0], f[1], f[2]});
    };
    face(0, 1, 2);
    face(0, 2, 3);
    face(0, 3, 1);
    face(1, 3, 2);
    return m;
}

// Two tetrahedra on opposite sides of their shared apex X (B is A's point
// reflection, scaled), B moved by `depth` towards A: 0 touches at X alone.
Case vertex_contact(Rng& rng, double depth)
{
    const glm::dvec3 x(uniform(rng, -1e-3, 1e-3), uniform(rng, -1e-3, 1e-3), uniform(rng, -1e-3, 1e-3));
    const glm::dvec3 axis = random_unit(rng);
    std::array<glm::vec3, 4> pa{glm::vec3(x)}, pb{glm::vec3(x)};
    const double scale = uniform(rng, 0.3, 3.0);
    for (int i = 1; i < 4; ++i) {
        // Inside a cone about `axis`, so that the two cones meet at X alone.
        const glm::dvec3 d = glm::normalize(axis + 0.8 * random_unit(rng)) * uniform(rng, 0.2, 1.0);
        pa[i] = glm::vec3(x + d);
        pb[i] = glm::vec3(x - scale * d + depth * axis);
    }
    pb[0] = glm::vec3(x + depth * axis);
    Case c;
    c.name = depth == 0.0 ? "vertex contact" : "corners " + std::to_string(depth) + " deep";
    c.a = tetrahedron(pa, int(rng() % 3));
    c.b = tetrahedron(pb, int(rng() % 3));
    c.pose_a = c.pose_b = random_pose(rng);
    return c;
}

// Unit cubes touching at a corner, along an edge or over a face.
Case box_contact(Rng& rng)
{
    const int kind = int(rng() % 3);
    const glm::vec3 offset[3] = {{1, 1, 1}, {1, 1, 0}, {1, 0, 0}};
    Case c;
    c.name = std::string("cubes touching at a ") + (kind == 0 ? "corner" : kind == 1 ? "edge" : "face");
    c.a = test::box_mesh({0, 0, 0}, {1, 1, 1});
    c.b = test::box_mesh(offset[kind], offset[kind] + glm::vec3(1));
    c.pose_a = c.pose_b = random_pose(rng);
    return c;
}

// A triangle `length` long and `length / ratio` wide through `centre`.
void add_sliver(Mesh& m, Rng& rng, glm::dvec3 centre, double length, double ratio)
{
    const glm::dvec3 u = random_unit(rng);
    const glm::dvec3 v = glm::normalize(glm::cross(u, random_unit(rng)));
    const unsigned base = unsigned(m.positions.size());
    const double t = uniform(rng, 0.2, 0.8);
    m.positions.push_back(glm::vec3(centre - t * length * u));
    m.positions.push_back(glm::vec3(centre + (1 - t) * length * u));
    m.positions.push_back(glm::vec3(centre + uniform(rng, -0.5, 0.5) * length * u + length / ratio * v));
    m.triangles.push_back({base, base + 1, base + 2});
}

// Slivers of one mesh through slivers of the other, about a common point.
Case slivers(Rng& rng, double ratio, int count)
{
    Case c;
    c.name = "slivers 1:" + std::to_string(ratio) + " x" + std::to_string(count);
    for (int i = 0; i < count; ++i) {
        const glm::dvec3 centre =
            count == 1 ? glm::dvec3(0.0) : glm::dvec3(uniform(rng, -1, 1), uniform(rng, -1, 1), 0);
        add_sliver(c.a, rng, centre, 2.0, ratio);
        add_sliver(c.b, rng, centre + 0.5 / ratio * random_unit(rng), 2.0, ratio);
    }
    c.pose_a = c.pose_b = random_pose(rng);
    return c;
}

// One triangle `size` times a small sphere's diameter, through the sphere.
Case huge_triangle(Rng& rng, double size)
{
    Case c;
    c.name = "triangle " + std::to_string(size) + " x its ROI";
    c.a = test::sphere_mesh({0, 0, 0}, 0.5f, 6, 8);
    const glm::dvec3 n = random_unit(rng);
    const glm::dvec3 u = glm::normalize(glm::cross(n, random_unit(rng))), v = glm::cross(n, u);
    const glm::dvec3 through = 0.4 * random_unit(rng);
    const double phase = uniform(rng, 0.0, 6.3);
    for (int k = 0; k < 3; ++k) {
        const double angle = phase + k * 2.0944;
        c.b.positions.push_back(glm::vec3(through + size * (std::cos(angle) * u + std::sin(angle) * v)));
    }
    c.b.triangles.push_back({0, 1, 2});
    c.pose_a = c.pose_b = random_pose(rng);
    return c;
}

Case make_case(Rng& rng, int kind)
{
    switch (kind % 6) {
    case 0:
        return vertex_contact(rng, 0.0);
    case 1:
        return vertex_contact(rng, std::pow(10.0, -uniform(rng, 3, 9)));
    case 2:
        return box_contact(rng);
    case 3:
        return slivers(rng, std::pow(10.0, uniform(rng, 1, 7)), 1);
    case 4:
        return slivers(rng, std::pow(10.0, uniform(rng, 1, 4)), 50);
    default:
        return huge_triangle(rng, std::pow(10.0, uniform(rng, 2, 8)));
    }
}

struct Setting {
    Axis axis;
    int views;
    ABufferKind abuffer;
    int resolution;
};

Setting random_setting(Rng& rng)
{
    constexpr std::array<std::pair<Axis, int>, 7> kViews{
        {{Axis::Auto, 1}, {Axis::X, 1}, {Axis::Y, 1}, {Axis::Z, 1}, {Axis::Skew, 1}, {Axis::Auto, 3}, {Axis::Skew, 3}}};
    constexpr std::array<int, 8> kResolutions{0, 1, 2, 3, 16, 64, 256, 1024};
    const auto [axis, views] = kViews[rng() % kViews.size()];
    // Stencil routing pays a pass a few fragments deep: it takes the lower
    // half of the resolutions.
    const ABufferKind abuffer = rng() % 2 ? ABufferKind::Stencil : ABufferKind::Lists;
    const int resolution = kResolutions[rng() % (abuffer == ABufferKind::Stencil ? 6 : kResolutions.size())];
    return {axis, views, abuffer, resolution};
}

std::string describe(const Setting& s)
{
    const char* axes[] = {"auto", "x", "y", "z", "skew"};
    return std::string(axes[static_cast<int>(s.axis)]) + (s.views == 3 ? " x3" : "") +
           (s.abuffer == ABufferKind::Stencil ? ", stencil" : ", lists") + ", resolution " +
           std::to_string(s.resolution);
}

struct Tally {
    std::size_t cases = 0, queries = 0, pairs = 0, failures = 0;
};

// Every setting of `settings` on `c` finds exactly the exact pairs.
void check_case(Detector& detector, const Case& c, const std::vector<Setting>& settings, Tally& tally)
{
    const auto truth = test::exact_pairs(c.a, c.pose_a, c.b, c.pose_b);
    ++tally.cases;
    for (const Setting& s : settings) {
        Options o;
        o.mode = Mode::Conservative;
        o.axis = s.axis;
        o.views = s.views;
        o.abuffer = s.abuffer;
        o.reduction = s.abuffer == ABufferKind::Stencil ? Reduction::TransformFeedback : Reduction::Compute;
        o.resolution = s.resolution;
        const Result r = detector.collide(c.a, c.pose_a, c.b, c.pose_b, o);
        ++tally.queries;
        tally.pairs += truth.size();
        const bool ok = r.pairs == truth && r.stats.complete();
        if (!ok) ++tally.failures;
        INFO(c.name << ", " << describe(s) << ": " << r.pairs.size() << " found of " << truth.size());
        CHECK(r.stats.complete());
        CHECK(r.pairs == truth);
    }
}

void run_random(std::uint64_t seed, int cases, int settings_per_case, const char* label)
{
    Detector detector(test::context());
    Rng rng(seed);
    Tally tally;
    for (int i = 0; i < cases; ++i) {
        const Case c = make_case(rng, i);
        std::vector<Setting> settings;
        for (int k = 0; k < settings_per_case; ++k) settings.push_back(random_setting(rng));
        check_case(detector, c, settings, tally);
    }
    std::cout << label << ": " << tally.cases << " cases, " << tally.queries << " queries, " << tally.pairs
              << " true pairs, " << tally.failures << " queries not exact\n";
}

}  // namespace

TEST_CASE("conservative mode finds exactly the exact pairs on cases built to break it", "[promise]")
{
    run_random(20261222, 120, 6, "promise");
}

TEST_CASE("conservative mode's promise, ten times the cases", "[promise][slow]")
{
    run_random(977, 1200, 6, "promise (slow)");
}
