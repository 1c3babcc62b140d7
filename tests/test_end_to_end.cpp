// The whole pipeline on real meshes against the exact CGAL reference.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "shapes.hpp"
#include "test_options.hpp"

using namespace abcd;
using test::box;
using test::Box;
using test::data;
using test::fit;
using test::mesh;
using test::model;

namespace {

struct Case {
    const char* name;
    std::string a, b;
    Pose pose_a, pose_b;
};

std::vector<Case> cases()
{
    const Mesh& bunny = mesh(data("bunny.obj"));
    const Box bunny_box = box(bunny);
    const Mesh& wuson = mesh(model("OFF/Wuson.off"));
    const Mesh& spider = mesh(model("OBJ/spider.obj"));
    const Mesh& wuson_ply = mesh(model("PLY/Wuson.ply"));
    return {
        {"bunny x rotated, moved bunny", data("bunny.obj"), data("bunny.obj"), Pose(1.0),
         fit(bunny, bunny_box.diagonal(), bunny_box.centre() + bunny_box.diagonal() * glm::dvec3(0.2, 0.03, 0.05),
             40.0)},
        {"Wuson.off x spider.obj", model("OFF/Wuson.off"), model("OBJ/spider.obj"), fit(wuson, 2.0, {0, 0, 0}),
         fit(spider, 2.0, {0.6, 0.2, 0.0}, 30.0, {1, 1, 0})},
        {"Wuson.ply x bunny", model("PLY/Wuson.ply"), data("bunny.obj"), fit(wuson_ply, 2.0, {0, 0, 0}, 0.0),
         fit(bunny, 2.0, {0.0, 0.5, 0.4}, 75.0, {0, 0, 1})},
    };
}

void print_accuracy(const char* name, int resolution, const test::Accuracy& acc, const Stats& stats)
{
    std::printf("[accuracy] %-40s %4d px: %5zu / %5zu true pairs = %5.1f%%, %llu PCSs, %d passes\n", name, resolution,
                acc.found, acc.truth, 100.0 * acc.hit_ratio(), static_cast<unsigned long long>(stats.pcs_unique),
                stats.passes);
}

}  // namespace

TEST_CASE("real mesh pairs: every reported pair collides, sorted and distinct, hit ratio grows with resolution",
          "[e2e]")
{
    Detector detector(test::context());
    for (const Case& c : cases()) {
        const Mesh& a = mesh(c.a);
        const Mesh& b = mesh(c.b);
        const auto truth = test::exact_pairs(a, c.pose_a, b, c.pose_b);
        INFO(c.name << ": " << truth.size() << " true pairs");
        REQUIRE(truth.size() > 50);
        double previous = 0.0, first = 0.0;
        for (int resolution : {64, 128, 256}) {
            Options options = test::options();
            options.mode = Mode::Fast;  // conservative mode finds every pair at any side
            options.resolution = resolution;
            const Result result = detector.collide(a, c.pose_a, b, c.pose_b, options);
            const auto acc = test::accuracy(result.pairs, truth);
            print_accuracy(c.name, resolution, acc, result.stats);
            CHECK(acc.false_positives == 0);
            CHECK(std::is_sorted(result.pairs.begin(), result.pairs.end()));
            CHECK(std::adjacent_find(result.pairs.begin(), result.pairs.end()) == result.pairs.end());
            CHECK(result.segments.size() == result.pairs.size());
            CHECK(result.stats.collisions == result.pairs.size());
            CHECK(result.stats.point_sampled);
            CHECK_FALSE(result.stats.complete());  // fast mode: pairs may be missing, and it says so
            CHECK(result.stats.pcs >= result.stats.pcs_unique);
            CHECK(result.stats.pcs_unique >= result.stats.collisions);
            if (resolution == 64) first = acc.hit_ratio();
            previous = acc.hit_ratio();

            // Three views see what one sees and more.
            options.views = 3;
            const Result three = detector.collide(a, c.pose_a, b, c.pose_b, options);
            const auto acc_three = test::accuracy(three.pairs, truth);
            print_accuracy((std::string(c.name) + ", 3 views").c_str(), resolution, acc_three, three.stats);
            CHECK(acc_three.false_positives == 0);
            CHECK(acc_three.found >= acc.found);
        }
        CHECK(previous > first);
        CHECK(previous >= 0.4);
    }
}

TEST_CASE("deep interpenetration of two real meshes at 128x128: three views find at least 70% of colliding pairs",
          "[e2e]")
{
    Detector detector(test::context());
    const auto deep = test::deep_interpenetration();
    const auto truth = test::exact_pairs(deep);
    REQUIRE(truth.size() > 200);
    Options options = test::options();
    options.resolution = 128;
    const Result one = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    const auto acc_one = test::accuracy(one.pairs, truth);
    print_accuracy("deep: bunny x Wuson, 1 view", 128, acc_one, one.stats);
    // One point-sampled view cannot see a pair unless some pixel centre lies
    // in both projections: about 60% of these pairs at 128 (docs/accuracy.md).
    CHECK(acc_one.false_positives == 0);
    CHECK(acc_one.hit_ratio() >= 0.50);

    options.views = 3;
    const Result three = detector.collide(deep.a, deep.pose_a, deep.b, deep.pose_b, options);
    const auto acc_three = test::accuracy(three.pairs, truth);
    print_accuracy("deep: bunny x Wuson, 3 views", 128, acc_three, three.stats);
    CHECK(three.stats.views == 3);
    CHECK(acc_three.false_positives == 0);
    CHECK(acc_three.hit_ratio() >= 0.70);
    CHECK(acc_three.found >= acc_one.found);
}

TEST_CASE("conservative mode finds every colliding pair of real meshes, deep interpenetration included", "[e2e]")
{
    Detector detector(test::context());
    std::vector<Case> all = cases();
    const auto deep = test::deep_interpenetration();
    all.push_back({"deep: bunny x Wuson", data("bunny.obj"), model("OFF/Wuson.off"), deep.pose_a, deep.pose_b});
    for (const Case& c : all) {
        const Mesh& a = mesh(c.a);
        const Mesh& b = mesh(c.b);
        const auto truth = test::exact_pairs(a, c.pose_a, b, c.pose_b);
        for (int resolution : {64, 128}) {
            Options options = test::options();
            options.mode = Mode::Conservative;
            options.resolution = resolution;
            const Result result = detector.collide(a, c.pose_a, b, c.pose_b, options);
            const auto acc = test::accuracy(result.pairs, truth);
            print_accuracy((std::string(c.name) + ", conservative").c_str(), resolution, acc, result.stats);
            INFO(c.name << " at " << resolution);
            REQUIRE(result.stats.complete());
            CHECK(acc.false_positives == 0);
            CHECK(acc.found == acc.truth);
        }
    }
}

TEST_CASE("reaching the pass or memory bound is reported, never silent", "[e2e]")
{
    Detector detector(test::context());
    const Mesh& bunny = mesh(data("bunny.obj"));
    const Pose pose_a = fit(bunny, 2.0, {0, 0, 0});
    const Pose pose_b = fit(bunny, 2.0, {0.1, 0.0, 0.0}, 60.0);
    std::vector<std::string> warnings;
    set_log_handler([&](LogLevel level, std::string_view text) {
        if (level == LogLevel::Warning) warnings.emplace_back(text);
    });
    for (const ABufferKind kind : {ABufferKind::Stencil, ABufferKind::Lists}) {
        const bool lists = kind == ABufferKind::Lists;
        INFO((lists ? "fragment lists" : "stencil routing"));
        warnings.clear();
        Options options = test::options();
        options.abuffer = kind;
        options.mode = Mode::Conservative;
        options.resolution = 128;  // the bounds below are sized for it
        const Result full = detector.collide(bunny, pose_a, bunny, pose_b, options);
        REQUIRE(full.stats.complete());
        if (lists)
            REQUIRE(full.stats.passes <= 2);
        else
            REQUIRE(full.stats.passes > 2);
        CHECK(warnings.empty());

        for (int limit : {0, 1}) {
            Options capped = options;
            if (limit == 0)
                capped.max_passes = 2;
            else
                // Its A-buffer share, 2.5 MiB: one 118 x 128 layer of 4
                // samples with the stencil, the counter and the 6,748
                // triangles' setup (2.2 MiB), but not two; and 29K fragments.
                capped.max_memory_mib = 4;
            const Result result = detector.collide(bunny, pose_a, bunny, pose_b, capped);
            INFO((limit == 0 ? "max_passes = 2" : "max_memory_mib = 4"));
            CHECK(result.stats.passes <= 2);
            CHECK(result.stats.fragments == full.stats.fragments);
            if (lists && limit == 0) {
                // The lists capture every fragment: the routing bound does not apply.
                CHECK(result.stats.complete());
                CHECK(result.pairs == full.pairs);
                continue;
            }
            CHECK_FALSE(result.stats.complete());
            CHECK(result.stats.overflowed_pixels > 0);
            CHECK(result.stats.fragments_captured < result.stats.fragments);
            // What it finds still collides.
            CHECK(std::includes(full.pairs.begin(), full.pairs.end(), result.pairs.begin(), result.pairs.end()));
            CHECK(result.pairs.size() < full.pairs.size());
        }
        CHECK(warnings.size() == (lists ? 1u : 2u));  // a warning for each bound that lost fragments
    }
    set_log_handler({});
}

TEST_CASE("resolution 0 follows the size of the ROI's triangles, within the pixel budget", "[e2e]")
{
    Detector detector(test::context());
    const Mesh coarse = test::sphere_mesh({0, 0, 0}, 1.0f, 12, 24);
    const Mesh fine = test::sphere_mesh({0, 0, 0}, 1.0f, 48, 96);
    const Pose moved = glm::translate(Pose(1.0), {1.2, 0.3, 0.1});
    const auto truth = test::exact_pairs(fine, Pose(1.0), fine, moved);
    for (const Mode mode : {Mode::Conservative, Mode::Fast}) {
        const bool fast = mode == Mode::Fast;
        Options options = test::options();
        options.mode = mode;
        options.resolution = 0;
        const Result c = detector.collide(coarse, Pose(1.0), coarse, moved, options);
        const Result f = detector.collide(fine, Pose(1.0), fine, moved, options);
        INFO((fast ? "fast" : "conservative") << ": coarse " << c.stats.resolution << ", fine " << f.stats.resolution);
        // Conservative mode prices each side: sixteen times the triangles,
        // each a sixteenth of the area, want cells of about four times the
        // side. Fast mode: never below the paper's 128, finer where the
        // median edge would span fewer than edge_pixels pixels.
        if (fast)
            CHECK(c.stats.resolution >= 128);
        else
            CHECK(c.stats.resolution >= 8);
        CHECK(f.stats.resolution > (fast ? 1 : 2) * c.stats.resolution);
        CHECK(std::max(f.stats.width, f.stats.height) == f.stats.resolution);
        options.pixel_budget = 64 * 64;
        const Result capped = detector.collide(fine, Pose(1.0), fine, moved, options);
        CHECK(capped.stats.resolution <= 64);
        CHECK(test::accuracy(f.pairs, truth).false_positives == 0);
        if (fast) {
            CHECK(test::accuracy(f.pairs, truth).found >= test::accuracy(capped.pairs, truth).found);
        } else {
            // The same pairs at any side: every intersecting one.
            CHECK(f.stats.complete());
            CHECK(f.pairs == truth);
            CHECK(capped.pairs == truth);
        }
    }
}

TEST_CASE("self-collision: a folded cloth against the exact reference, adjacent triangles left out", "[e2e]")
{
    Detector detector(test::context());
    const Mesh cloth = test::folded_cloth(22);
    REQUIRE(cloth.triangles.size() == 882);
    const Pose tilt = glm::rotate(Pose(1.0), 0.3, glm::dvec3(1, 2, 0.5));
    const auto truth = test::exact_self_pairs(cloth, tilt);
    REQUIRE(truth.size() > 20);
    for (int resolution : {64, 128}) {
        for (Mode mode : {Mode::Fast, Mode::Conservative}) {
            Options options = test::options();
            options.mode = mode;
            options.resolution = resolution;
            const Result r = detector.collide_self(cloth, tilt, options);
            const auto acc = test::accuracy(r.pairs, truth);
            print_accuracy(mode == Mode::Fast ? "self: folded cloth 22x22, fast"
                                              : "self: folded cloth 22x22, conservative",
                           resolution, acc, r.stats);
            CHECK(acc.false_positives == 0);
            for (const auto& pair : r.pairs) CHECK(pair.a < pair.b);
            CHECK(std::is_sorted(r.pairs.begin(), r.pairs.end()));
            if (mode == Mode::Conservative) {
                CHECK(r.stats.complete());
                CHECK(acc.found == acc.truth);
            }
        }
    }
    // A closed mesh that does not pass through itself: what the exact test
    // says, and in conservative mode exactly that.
    const Mesh& bunny = mesh(data("bunny.obj"));
    const auto bunny_truth = test::exact_self_pairs(bunny, Pose(1.0));
    Options options = test::options();
    options.mode = Mode::Conservative;
    const Result r = detector.collide_self(bunny, Pose(1.0), options);
    CHECK(r.pairs == bunny_truth);
    std::printf("[accuracy] self: bunny, conservative: %zu pairs (exact: %zu)\n", r.pairs.size(), bunny_truth.size());
}

TEST_CASE("the same input gives the same sorted pairs", "[e2e]")
{
    Detector detector(test::context());
    const Mesh& bunny = mesh(data("bunny.obj"));
    const Pose pose_b = glm::rotate(glm::translate(Pose(1.0), {0.3, 0.1, 0.0}), 0.7, glm::dvec3(0, 1, 0));
    const Result first = detector.collide(bunny, Pose(1.0), bunny, pose_b, test::options());
    REQUIRE(!first.pairs.empty());
    for (int run = 0; run < 3; ++run) {
        const Result again = detector.collide(bunny, Pose(1.0), bunny, pose_b, test::options());
        CHECK(again.pairs == first.pairs);
        CHECK(again.stats.pcs == first.stats.pcs);
    }
}

TEST_CASE("boxes apart: no GPU work and no pairs; boxes overlapping but surfaces apart: no pairs", "[e2e]")
{
    Detector detector(test::context());
    const Mesh& bunny = mesh(data("bunny.obj"));
    const Result apart =
        detector.collide(bunny, Pose(1.0), bunny, glm::translate(Pose(1.0), {100.0, 0, 0}), test::options());
    CHECK(apart.pairs.empty());
    CHECK(apart.stats.views == 0);
    CHECK(apart.stats.width == 0);
    CHECK(apart.stats.passes == 0);
    // A small copy inside the bunny's box, near its centre: the exact
    // reference decides whether any surface meets.
    const Pose inside = fit(bunny, 0.05, {0.0, 0.0, 0.0});
    const auto truth = test::exact_pairs(bunny, fit(bunny, 2.0, {0, 0, 0}), bunny, inside);
    const Result near = detector.collide(bunny, fit(bunny, 2.0, {0, 0, 0}), bunny, inside, test::options());
    CHECK(test::accuracy(near.pairs, truth).false_positives == 0);
    if (truth.empty()) CHECK(near.pairs.empty());
}

TEST_CASE("bad poses and options are clear errors", "[e2e]")
{
    Detector detector(test::context());
    const Mesh& bunny = mesh(data("bunny.obj"));
    Pose nan_pose(1.0);
    nan_pose[3][0] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(detector.collide(bunny, Pose(1.0), bunny, nan_pose), Catch::Contains("not finite"));
    Options bad;
    bad.resolution = -1;
    CHECK_THROWS_WITH(detector.collide(bunny, Pose(1.0), bunny, Pose(1.0), bad), Catch::Contains("resolution"));
    bad = {};
    bad.resolution = 0;
    bad.pixel_budget = 10;
    CHECK_THROWS_WITH(detector.collide(bunny, Pose(1.0), bunny, Pose(1.0), bad), Catch::Contains("pixel_budget"));
    bad = {};
    bad.eps = -1.0;
    CHECK_THROWS_WITH(detector.collide(bunny, Pose(1.0), bunny, Pose(1.0), bad), Catch::Contains("eps"));
    Mesh broken = bunny;
    broken.triangles[5].y = 1u << 30;
    CHECK_THROWS_AS(detector.collide(bunny, Pose(1.0), broken, Pose(1.0)), abcd::Error);
}
