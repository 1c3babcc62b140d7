// Where image-space methods fail: for each case, what the fast mode finds is
// measured (and printed) with one and three views, along the ROI's shortest
// axis (x, y, z) and skew (Axis::Skew), and the conservative mode must find
// every colliding pair the exact reference finds, with no false positive,
// with the default view and the skew ones.
#include <catch2/catch.hpp>

#include <cstdio>
#include <random>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/detector.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "shapes.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

/// Fast and conservative mode with the default view (Axis::Auto, one view);
/// the fast mode also with three views and with the skew view(s).
struct Outcome {
    test::Accuracy fast, conservative;
    test::Accuracy fast_three, fast_skew, fast_skew_three;
    Result fast_result, conservative_result;
};

/// Whether the conservative skew views must capture every fragment, or may
/// reach stencil routing's pass bound (and must then say so): a skew view's
/// box around the ROI is larger, so at one resolution its pixels are larger
/// and deeper.
enum class SkewBound { Fits, MayOverflow };

Outcome run(const char* name, MeshView a, const Pose& pose_a, MeshView b, const Pose& pose_b, int resolution = 64,
            SkewBound skew_bound = SkewBound::Fits)
{
    static Detector detector(test::context());
    const auto truth = test::exact_pairs(a, pose_a, b, pose_b);
    INFO(name);
    REQUIRE(!truth.empty());
    Outcome out;
    auto query = [&](Mode mode, Axis axis, int views) {
        Options options = test::options();
        options.resolution = resolution;
        options.mode = mode;
        options.axis = axis;
        options.views = views;
        Result r = detector.collide(a, pose_a, b, pose_b, options);
        INFO((mode == Mode::Fast ? "fast" : "conservative")
             << ", " << views << " view(s), axis " << static_cast<int>(axis));
        CHECK(test::accuracy(r.pairs, truth).false_positives == 0);
        if (mode == Mode::Conservative) {
            // Only stencil routing has a depth bound: fragment lists hold any depth.
            const bool may_overflow =
                axis == Axis::Skew && skew_bound == SkewBound::MayOverflow && options.abuffer == ABufferKind::Stencil;
            CHECK((r.stats.complete() || may_overflow));
            if (r.stats.complete()) CHECK(test::accuracy(r.pairs, truth).found == truth.size());
        }
        return r;
    };
    out.fast_result = query(Mode::Fast, Axis::Auto, 1);
    out.fast = test::accuracy(out.fast_result.pairs, truth);
    out.fast_three = test::accuracy(query(Mode::Fast, Axis::Auto, 3).pairs, truth);
    out.fast_skew = test::accuracy(query(Mode::Fast, Axis::Skew, 1).pairs, truth);
    out.fast_skew_three = test::accuracy(query(Mode::Fast, Axis::Skew, 3).pairs, truth);
    out.conservative_result = query(Mode::Conservative, Axis::Auto, 1);
    out.conservative = test::accuracy(out.conservative_result.pairs, truth);
    const Result skew = query(Mode::Conservative, Axis::Skew, 1);
    const Result skew_three = query(Mode::Conservative, Axis::Skew, 3);
    std::printf("[stability] %-44s %4d px: %4zu true pairs, fast %5.1f%% (3 views %5.1f%%, skew %5.1f%%, 3 skew "
                "%5.1f%%), conservative %5.1f%% (%d passes, %.1f ms; skew %d, %.1f ms; 3 skew %d, %.1f ms)\n",
                name, resolution, truth.size(), 100.0 * out.fast.hit_ratio(), 100.0 * out.fast_three.hit_ratio(),
                100.0 * out.fast_skew.hit_ratio(), 100.0 * out.fast_skew_three.hit_ratio(),
                100.0 * out.conservative.hit_ratio(), out.conservative_result.stats.passes,
                out.conservative_result.stats.total_ms, skew.stats.passes, skew.stats.total_ms, skew_three.stats.passes,
                skew_three.stats.total_ms);
    return out;
}

Pose turn(double degrees, glm::dvec3 axis, glm::dvec3 move = {0, 0, 0})
{
    return glm::rotate(glm::translate(Pose(1.0), move), glm::radians(degrees), glm::normalize(axis));
}

}  // namespace

TEST_CASE("stability: triangles edge-on to the view axis", "[stability]")
{
    // Two boxes overlapping mostly in z: the ROI is a slab viewed along z, and
    // every side face is edge-on to that view.
    const Mesh a = test::box_mesh({0, 0, 0}, {1, 1, 1});
    const Mesh b = test::box_mesh({0.3f, 0.2f, 0.6f}, {1.4f, 1.3f, 1.5f});
    const auto out = run("edge-on side faces (two boxes)", a, Pose(1.0), b, Pose(1.0));
    CHECK(out.fast.hit_ratio() < 1.0);                        // the point-sampled view cannot see edge-on faces
    CHECK(out.fast_skew.hit_ratio() > out.fast.hit_ratio());  // a skew view sees no face edge-on
}

TEST_CASE("stability: two crossing axis-aligned bars", "[stability]")
{
    // Every true pair is two perpendicular faces, and every axis view has one
    // of them edge-on: no x, y or z view sees a pair, a skew view sees most.
    const Mesh a = test::box_mesh({-1.0f, -0.2f, -0.2f}, {1.0f, 0.2f, 0.2f});
    const Mesh b = test::box_mesh({-0.3f, -1.0f, -0.1f}, {0.3f, 1.0f, 0.1f});
    const auto out = run("two crossing axis-aligned bars", a, Pose(1.0), b, Pose(1.0));
    CHECK(out.fast.found == 0);
    CHECK(out.fast_three.found == 0);
    CHECK(out.fast_skew.hit_ratio() >= 0.75);  // 100% at this commit
    CHECK(out.fast_skew_three.hit_ratio() >= 0.75);
}

TEST_CASE("stability: coplanar contact", "[stability]")
{
    // A box resting exactly on another: the touching faces are coplanar.
    const Mesh a = test::box_mesh({0, 0, 0}, {1, 1, 1});
    const Mesh b = test::box_mesh({0.25f, 0.25f, 1.0f}, {0.75f, 0.75f, 1.5f});
    run("coplanar faces (box on box)", a, Pose(1.0), b, Pose(1.0));
}

TEST_CASE("stability: touching, zero-volume contact", "[stability]")
{
    // A box balanced on one corner, that corner exactly on the top face.
    const Mesh a = test::box_mesh({0, 0, 0}, {1, 1, 1});
    Mesh corner = test::box_mesh({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f});
    // Turn it so that the corner (-0.5,-0.5,-0.5) points straight down, then
    // put that corner at (0.5, 0.5, 1).
    const glm::dvec3 down = glm::normalize(glm::dvec3(-1, -1, -1));
    const glm::dvec3 axis = glm::cross(down, glm::dvec3(0, 0, -1));
    const double angle = std::acos(glm::dot(down, glm::dvec3(0, 0, -1)));
    Pose pose = glm::rotate(Pose(1.0), angle, glm::normalize(axis));
    const glm::dvec3 tip = glm::dvec3(pose * glm::dvec4(-0.5, -0.5, -0.5, 1.0));
    // Bake the pose in doubles and round once, then move the tip onto z = 1 exactly.
    for (auto& p : corner.positions) p = glm::vec3(glm::dvec3(pose * glm::dvec4(glm::dvec3(p), 1.0)) - tip);
    const Pose place = glm::translate(Pose(1.0), {0.5, 0.5, 1.0});
    run("vertex on face (box on its corner)", a, Pose(1.0), corner, place);
}

TEST_CASE("stability: sub-pixel triangles", "[stability][slow-stencil]")
{
    const Mesh a = test::sphere_mesh({0, 0, 0}, 1.0f, 100, 200);  // 39,800 triangles
    const Mesh b = test::sphere_mesh({1.5f, 0.2f, 0.1f}, 1.0f, 100, 200);
    // The skew views' coarser pixels hold more than 63 passes of fragments here.
    const auto out =
        run("sub-pixel triangles (two fine spheres)", a, Pose(1.0), b, Pose(1.0), 32, SkewBound::MayOverflow);
    CHECK(out.fast.hit_ratio() < 0.5);
}

TEST_CASE("stability: depth complexity above three times K", "[stability]")
{
    // 20 sheets of one object crossed by a tilted sheet stack of the other.
    const Mesh a = test::sheets_mesh(0, 0, 2.0f, 0.0f, 0.05f, 20);
    const Mesh b = test::sheets_mesh(0, 0, 2.0f, -0.5f, 0.1f, 20);
    const Pose tilt = turn(80.0, {1, 0, 0}, {0.0, 0.0, 0.5});
    const auto out = run("depth complexity > 3K (crossed sheet stacks)", a, Pose(1.0), b, tilt);
    CHECK(out.conservative_result.stats.max_depth_complexity >
          3u * static_cast<unsigned>(out.conservative_result.stats.samples));
    // Stencil routing needs a pass per K fragments of the deepest pixel;
    // lists one, and one more where the record buffer had to grow.
    if (test::options().abuffer == ABufferKind::Stencil)
        CHECK(out.conservative_result.stats.passes > 3);
    else
        CHECK(out.conservative_result.stats.passes <= 2);
}

TEST_CASE("stability: deep interpenetration", "[stability]")
{
    const auto deep = test::deep_interpenetration();
    run("deep interpenetration (bunny x Wuson)", deep.a, deep.pose_a, deep.b, deep.pose_b);
}

TEST_CASE("stability: degenerate triangles among good ones", "[stability]")
{
    // Needles (three collinear corners) and points pierce the box; they
    // collide as the segments and points they are.
    Mesh a = test::sphere_mesh({0, 0, 0}, 1.0f, 20, 40);
    const Mesh b = test::box_mesh({0.5f, -0.4f, -0.4f}, {1.5f, 0.4f, 0.4f});
    const unsigned base = static_cast<unsigned>(a.positions.size());
    for (unsigned i = 0; i < 10; ++i) {
        const float y = -0.3f + 0.06f * static_cast<float>(i);
        a.positions.push_back({0.2f, y, 0.1f});
        a.positions.push_back({0.8f, y, 0.1f});
        a.positions.push_back({1.9f, y, 0.1f});
        a.triangles.push_back({base + 3 * i, base + 3 * i + 1, base + 3 * i + 2});
    }
    a.positions.push_back({1.0f, 0.0f, 0.4f});  // a point on the box's top face
    a.triangles.push_back({base + 30, base + 30, base + 30});
    const auto out = run("degenerate triangles (needles, a point)", a, Pose(1.0), b, Pose(1.0));
    CHECK(out.conservative.truth > 10);
}

TEST_CASE("stability: far from the origin and at a tiny scale", "[stability]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const test::Box box = test::box(bunny);
    const Pose b = test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.2, 0.03, 0.05), 40.0);
    const auto near = run("bunny pair at the origin", bunny, Pose(1.0), bunny, b);
    const Pose far = glm::translate(Pose(1.0), glm::dvec3(1e5));
    const auto offset = run("bunny pair offset by 1e5", bunny, far, bunny, far * b);
    const Pose tiny = glm::scale(Pose(1.0), glm::dvec3(1e-4));
    const auto small = run("bunny pair scaled by 1e-4", bunny, tiny, bunny, tiny * b);
    // The same pairs whatever the placement: the image does not depend on it.
    CHECK(offset.conservative_result.pairs == near.conservative_result.pairs);
    CHECK(small.conservative_result.pairs == near.conservative_result.pairs);
}

TEST_CASE("stability: a pose jittered by a tenth of a pixel", "[stability]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const test::Box box = test::box(bunny);
    const Pose b = test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.2, 0.03, 0.05), 40.0);
    const auto still = run("bunny pair", bunny, Pose(1.0), bunny, b);
    const double pixel = still.conservative_result.stats.pixel_size;
    std::size_t fast_changes = 0;
    for (int k = 0; k < 4; ++k) {
        const glm::dvec3 step = 0.1 * pixel * glm::dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, 0.5);
        const Pose jittered = glm::translate(Pose(1.0), step) * b;
        const auto moved = run("bunny pair, jittered 0.1 px", bunny, Pose(1.0), bunny, jittered);
        const auto truth_moved = test::exact_pairs(bunny, Pose(1.0), bunny, jittered);
        const auto truth_still = test::exact_pairs(bunny, Pose(1.0), bunny, b);
        // The conservative result follows the exact one and nothing else.
        if (truth_moved == truth_still) CHECK(moved.conservative_result.pairs == still.conservative_result.pairs);
        fast_changes += moved.fast_result.pairs != still.fast_result.pairs ? 1 : 0;
    }
    std::printf("[stability] jitter of 0.1 px changed the fast result in %zu of 4 poses\n", fast_changes);

    // Where a tenth of a pixel changes no true pair, the conservative result
    // does not change either.
    const Mesh c = test::box_mesh({0, 0, 0}, {1, 1, 1});
    const Pose d = turn(30.0, {0, 0, 1}, {0.6, 0.5, 0.3});
    const auto base = run("two crossing boxes", c, Pose(1.0), c, d);
    const double box_pixel = base.conservative_result.stats.pixel_size;
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 step = 0.1 * box_pixel * glm::dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
        const Pose jittered = glm::translate(Pose(1.0), step) * d;
        REQUIRE(test::exact_pairs(c, Pose(1.0), c, jittered) == test::exact_pairs(c, Pose(1.0), c, d));
        const auto moved = run("two crossing boxes, jittered 0.1 px", c, Pose(1.0), c, jittered);
        CHECK(moved.conservative_result.pairs == base.conservative_result.pairs);
    }
}

TEST_CASE("conservative mode on 1,000 random poses of real mesh pairs: every colliding pair", "[stability][slow]")
{
    static Detector detector(test::context());
    const Mesh* meshes[] = {&test::mesh(test::data("bunny.obj")), &test::mesh(test::model("OFF/Wuson.off")),
                            &test::mesh(test::model("OBJ/spider.obj"))};
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), angle(0.0, 360.0);
    std::size_t truth_total = 0, found_total = 0, false_positives = 0, fast_found = 0, colliding_poses = 0;
    for (int pose = 0; pose < 1000; ++pose) {
        const Mesh& a = *meshes[pose % 3];
        const Mesh& b = *meshes[(pose / 3) % 3];
        const Pose pose_a = test::fit(a, 2.0, {0, 0, 0}, angle(rng), {unit(rng), unit(rng), unit(rng) + 1.5});
        const Pose pose_b = test::fit(b, 2.0, 0.7 * glm::dvec3(unit(rng), unit(rng), unit(rng)), angle(rng),
                                      {unit(rng), unit(rng) + 1.5, unit(rng)});
        const auto truth = test::exact_pairs(a, pose_a, b, pose_b);
        Options options = test::options();
        options.resolution = 64;
        options.mode = Mode::Conservative;
        const Result r = detector.collide(a, pose_a, b, pose_b, options);
        const auto acc = test::accuracy(r.pairs, truth);
        REQUIRE(r.stats.complete());
        truth_total += acc.truth;
        found_total += acc.found;
        false_positives += acc.false_positives;
        colliding_poses += truth.empty() ? 0 : 1;
        options.mode = Mode::Fast;
        fast_found += test::accuracy(detector.collide(a, pose_a, b, pose_b, options).pairs, truth).found;
        if (acc.found != acc.truth) FAIL("pose " << pose << ": " << acc.found << " of " << acc.truth);
    }
    std::printf("[stability] 1000 random poses at 64 px (%zu colliding): %zu true pairs, conservative found %zu, "
                "fast %zu (%.1f%%)\n",
                colliding_poses, truth_total, found_total, fast_found, 100.0 * fast_found / double(truth_total));
    CHECK(colliding_poses > 500);
    CHECK(found_total == truth_total);
    CHECK(false_positives == 0);
}

TEST_CASE("conservative self-collision of a folded cloth in 100 random orientations: every colliding pair",
          "[stability]")
{
    static Detector detector(test::context());
    const Mesh cloth = test::folded_cloth(22);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), angle(0.0, 360.0);
    std::size_t truth_total = 0, found_total = 0, fast_found = 0;
    for (int pose = 0; pose < 100; ++pose) {
        const Pose p = turn(angle(rng), {unit(rng), unit(rng), unit(rng) + 1.5}, {unit(rng), unit(rng), unit(rng)});
        const auto truth = test::exact_self_pairs(cloth, p);
        Options options = test::options();
        options.mode = Mode::Conservative;
        const Result r = detector.collide_self(cloth, p, options);
        const auto acc = test::accuracy(r.pairs, truth);
        REQUIRE(r.stats.complete());
        REQUIRE(acc.false_positives == 0);
        if (acc.found != acc.truth) FAIL("orientation " << pose << ": " << acc.found << " of " << acc.truth);
        truth_total += acc.truth;
        found_total += acc.found;
        options.mode = Mode::Fast;
        fast_found += test::accuracy(detector.collide_self(cloth, p, options).pairs, truth).found;
    }
    std::printf("[stability] folded cloth self-collision, 100 orientations at 128 px: %zu true pairs, conservative "
                "found %zu, fast %zu (%.1f%%)\n",
                truth_total, found_total, fast_found, 100.0 * fast_found / double(truth_total));
    CHECK(found_total == truth_total);
}
