// What the library does at its limits: the accepted coordinate range and its
// ends, misuse of contexts, and the bounds on memory and queries (each loss
// counted in Stats, never silent).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "abcd/world.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "shapes.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

struct BunnyPair {
    const Mesh& mesh = test::mesh(test::data("bunny.obj"));
    Pose b = glm::rotate(glm::translate(Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0));
};

// The same pair scaled by 2^k about the origin: exact in doubles, so the
// true pairs are the same, and every float the GPU sees is the same too.
Result scaled(Detector& detector, const BunnyPair& pair, int k, Options options)
{
    const Pose scale = glm::scale(Pose(1.0), glm::dvec3(std::ldexp(1.0, k)));
    return detector.collide(pair.mesh, scale, pair.mesh, scale * pair.b, options);
}

}  // namespace

TEST_CASE("a scene scaled by powers of two, to the ends of the accepted range, gives the same pairs", "[robustness]")
{
    Detector detector(test::context());
    const BunnyPair pair;
    for (Mode mode : {Mode::Fast, Mode::Conservative}) {
        Options options = test::options();
        options.mode = mode;
        const Result unit = scaled(detector, pair, 0, options);
        REQUIRE(unit.pairs.size() > 500);
        // Posed bunny coordinates reach 4.5: 2^56 puts them near 3e17, inside
        // 1e18; 2^-60 near 1e-19. The old fixed pixel floor lost every pair
        // below about 2^-35.
        for (int k : {56, 40, -35, -60, -100}) {
            INFO((mode == Mode::Fast ? "fast" : "conservative") << ", scale 2^" << k);
            const Result r = scaled(detector, pair, k, options);
            // No bound reached: only fast mode's own sampling can miss pairs.
            CHECK(r.stats.incomplete_reasons().size() == (mode == Mode::Fast ? 1u : 0u));
            CHECK(r.pairs == unit.pairs);
        }
    }
}

TEST_CASE("positions outside the accepted range are refused, naming the mesh and the vertex", "[robustness]")
{
    Detector detector(test::context());
    const BunnyPair pair;
    const Pose huge = glm::scale(Pose(1.0), glm::dvec3(1e20));
    try {
        detector.collide(pair.mesh, Pose(1.0), pair.mesh, huge, test::options());
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::StartsWith("mesh b: vertex 0 is at ("));
        CHECK_THAT(e.what(), Catch::Contains("+-1e18"));
    }
    // Finite floats that the pose leaves finite but past the range.
    Mesh far = test::box_mesh({0, 0, 0}, {1, 1, 1});
    far.positions[3] = {3e38f, 0.0f, 0.0f};
    CHECK_THROWS_AS(detector.collide(far, Pose(1.0), pair.mesh, Pose(1.0)), InputError);
    CHECK_THROWS_AS(detector.collide_self(far, Pose(1.0)), InputError);
    World world(test::context());
    world.add(far);
    world.add(pair.mesh);
    CHECK_THROWS_WITH(world.collide(test::options()), Catch::StartsWith("object 0: vertex 3 is at (3e+38"));
}

TEST_CASE("boxes that only touch (a flat ROI) still get pixels, at any scale", "[robustness]")
{
    Detector detector(test::context());
    // Two unit boxes sharing the face x = 1: the ROI has no extent in x.
    const Mesh a = test::box_mesh({0, 0, 0}, {1, 1, 1});
    const Mesh b = test::box_mesh({1, 0.25f, 0.25f}, {2, 0.75f, 0.75f});
    for (double s : {1.0, 0x1p-70, 0x1p50}) {
        INFO("scale " << s);
        Options options = test::options();
        options.mode = Mode::Conservative;
        const Pose scale = glm::scale(Pose(1.0), glm::dvec3(s));
        const Result r = detector.collide(a, scale, b, scale, options);
        CHECK(r.stats.views == 1);
        CHECK(std::isfinite(r.stats.pixel_size));
        CHECK(r.stats.pixel_size > 0.0);
        CHECK(r.stats.complete());
        // The touching faces are coplanar: the exact test decides, and the
        // contact is seen (conservative mode finds every touching pair).
        CHECK_FALSE(r.pairs.empty());
    }
}

TEST_CASE("a detector on a context that is not current, or is gone, throws instead of answering", "[robustness]")
{
    const BunnyPair pair;
    Detector detector(test::context());
    // Another thread has no current context.
    std::string message;
    std::thread other([&] {
        try {
            detector.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b);
        } catch (const Error& e) {
            message = e.what();
        }
    });
    other.join();
    CHECK_THAT(message, Catch::Contains("Detector::collide: its Context is not current on this thread"));

    {
        Context own = Context::create();  // current now, instead of the shared one
        CHECK_THROWS_WITH(detector.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b), Catch::Contains("not current"));
        Detector mine(own);
        CHECK_FALSE(mine.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b, test::options()).pairs.empty());
        test::context().make_current();
        CHECK_THROWS_WITH(mine.collide_self(pair.mesh, Pose(1.0)), Catch::Contains("not current"));
        CHECK_THROWS_WITH(World(own), Catch::Contains("World: its Context is not current"));
        own.make_current();
        World world(own);
        world.add(pair.mesh);
        test::context().make_current();
        CHECK_THROWS_WITH(world.collide(), Catch::Contains("World::collide"));
        own.make_current();
        CHECK_NOTHROW(world.collide(test::options()));
        // `own` is destroyed at the end of this block, with mine and world.
    }
    test::context().make_current();
    CHECK_FALSE(detector.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b, test::options()).pairs.empty());
}

TEST_CASE("a detector whose context was destroyed says so", "[robustness]")
{
    const BunnyPair pair;
    std::optional<Context> own(Context::create());
    Detector detector(*own);
    own.reset();
    test::context().make_current();
    CHECK_THROWS_WITH(detector.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b),
                      Catch::Contains("its Context was destroyed"));
}

TEST_CASE("the PCS buffer stops at its memory share, counts what it dropped, and keeps exact pairs", "[robustness]")
{
    Detector detector(test::context());
    // The two halves of one square, 20 times over (as assimp's box_longline.obj
    // does with a 1000-corner polygon): 40 coplanar triangles a pixel, and
    // PCSs quadratic in them, with B on A.
    Mesh box;
    box.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (int i = 0; i < 20; ++i) box.triangles.insert(box.triangles.end(), {{0, 1, 2}, {0, 2, 3}});
    const Pose b(1.0);
    Options options = test::options();
    options.resolution = 16;
    std::vector<std::string> warnings;
    set_log_handler([&](LogLevel level, std::string_view text) {
        if (level == LogLevel::Warning) warnings.emplace_back(text);
    });
    const Result full = detector.collide(box, Pose(1.0), box, b, options);
    REQUIRE(full.stats.complete());
    REQUIRE_FALSE(full.pairs.empty());
    options.max_memory_mib = 1;  // 1/8 of it: 87,381 PCSs
    const Result bounded = detector.collide(box, Pose(1.0), box, b, options);
    set_log_handler({});
    REQUIRE(full.stats.pcs > 90000);
    CHECK(bounded.stats.pcs <= 87381);
    CHECK(bounded.stats.pcs_dropped > 0);
    CHECK_FALSE(bounded.stats.complete());
    CHECK(std::includes(full.pairs.begin(), full.pairs.end(), bounded.pairs.begin(), bounded.pairs.end()));
    CHECK(std::count_if(warnings.begin(), warnings.end(),
                        [](const std::string& w) { return w.find("PCSs dropped") != std::string::npos; }) == 1);
}

TEST_CASE("a cell whose first layer alone passes max_memory_mib is not rendered, and says so", "[robustness]")
{
    Detector detector(test::context());
    const BunnyPair pair;
    for (ABufferKind kind : {ABufferKind::Lists, ABufferKind::Stencil}) {
        Options options = test::options();
        options.abuffer = kind;
        options.resolution = 4096;
        options.max_memory_mib = 1;
        set_log_handler([](LogLevel, std::string_view) {});
        const Result r = detector.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b, options);
        set_log_handler({});
        CHECK(r.stats.cells_skipped == 1);
        CHECK(r.stats.fragments == 0);
        CHECK_FALSE(r.stats.complete());
        CHECK(r.pairs.empty());
    }
}

TEST_CASE("a world runs at most max_queries queries a frame and counts the rest", "[robustness][world]")
{
    World world(test::context());
    const Mesh ball = test::sphere_mesh({0, 0, 0}, 1.0f, 8, 16);
    for (int i = 0; i < 6; ++i) world.add(ball, glm::translate(Pose(1.0), {0.3 * i, 0.0, 0.0}));
    world.set_self_collision(0, true);
    Options options = test::options();
    const Frame all = world.collide(options);
    REQUIRE(all.stats.complete());
    REQUIRE(all.box_pairs == 15);
    options.max_queries = 4;
    set_log_handler([](LogLevel, std::string_view) {});
    const Frame some = world.collide(options);
    const Frame again = world.collide(options);
    set_log_handler({});
    CHECK(some.box_pairs == 15);
    CHECK(some.stats.queries_skipped == 16 - 4);
    CHECK_FALSE(some.stats.complete());
    // Those it ran are answered in full, and the same ones every time.
    REQUIRE(some.collisions.size() == again.collisions.size());
    for (std::size_t k = 0; k < some.collisions.size(); ++k) {
        const auto& c = some.collisions[k];
        CHECK(c.a == again.collisions[k].a);
        CHECK(c.b == again.collisions[k].b);
        const auto it = std::find_if(all.collisions.begin(), all.collisions.end(),
                                     [&](const ObjectResult& o) { return o.a == c.a && o.b == c.b; });
        REQUIRE(it != all.collisions.end());
        CHECK(it->result.pairs == c.result.pairs);
    }
    options.max_queries = 0;
    CHECK_THROWS_AS(world.collide(options), InputError);
}

TEST_CASE("a degenerate needle through a triangle collides as the segment it is, with a zero normal", "[robustness]")
{
    Detector detector(test::context());
    Mesh plate;
    plate.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    plate.triangles = {{0, 1, 2}};
    Mesh needle;  // two triangles: a proper one away from the plate, and a collinear one through it
    needle.positions = {{0, 0, -1}, {0, 0, 0.5f}, {0, 0, 1}, {3, 3, 3}, {4, 3, 3}, {3, 4, 3}};
    needle.triangles = {{0, 1, 2}, {3, 4, 5}};
    Options options = test::options();
    options.normals = true;
    const Result r = detector.collide(plate, Pose(1.0), needle, Pose(1.0), options);
    REQUIRE(r.pairs.size() == 1);
    CHECK(r.pairs[0].b == 0);
    REQUIRE(r.normals.size() == 1);
    CHECK(r.normals[0].a == glm::dvec3(0, 0, 1));
    CHECK(r.normals[0].b == glm::dvec3(0.0));
    CHECK(r.stats.complete());
}

TEST_CASE("max_passes is validated to 1..kMaxPasses, and the stencil runs at most 254/K passes whatever it asks",
          "[robustness]")
{
    Options options = test::options();
    for (const int bad : {0, -1, Options::kMaxPasses + 1}) {
        options.max_passes = bad;
        CHECK_THROWS_WITH(options.validate(), Catch::Contains("max_passes=" + std::to_string(bad)));
    }
    options.max_passes = Options::kMaxPasses;
    CHECK_NOTHROW(options.validate());
    // The bunny pair in one pixel: thousands of fragments deep, past what
    // the stencil can route, so the passes stop at 254/K and say so.
    Detector detector(test::context());
    const BunnyPair pair;
    options.abuffer = ABufferKind::Stencil;
    options.mode = Mode::Conservative;
    options.resolution = 1;
    const Result r = detector.collide(pair.mesh, Pose(1.0), pair.mesh, pair.b, options);
    CHECK(r.stats.max_depth_complexity > 254u);
    CHECK(r.stats.passes == 254 / detector.samples());
    CHECK(r.stats.overflowed_pixels > 0);
    CHECK_FALSE(r.stats.complete());
}

TEST_CASE("Stats::add merges each field by its rule in the field table, and for_each_field names them all",
          "[robustness]")
{
    Stats a, b;
    a.views = 1, b.views = 2;
    a.max_depth_complexity = 7, b.max_depth_complexity = 3;
    b.point_sampled = true;
    b.resolution = 64, b.width = 64, b.height = 32, b.axis = 2, b.eps = 0.5;
    a.total_ms = 1.5, b.total_ms = 2.0;
    a.add(b);
    CHECK(a.views == 3);
    CHECK(a.max_depth_complexity == 7);
    CHECK(a.point_sampled);
    CHECK(a.resolution == 64);  // none of its own: the other's
    CHECK(a.width == 64);
    CHECK(a.height == 32);
    CHECK(a.axis == 2);
    CHECK(a.eps == 0.5);
    CHECK(a.total_ms == 3.5);
    Stats c;
    c.resolution = 16, c.axis = 0;
    c.add(b);
    CHECK(c.resolution == 16);  // its own stands
    CHECK(c.axis == 0);         // 0 is x, not "none yet"
    std::vector<std::string> names;
    for_each_field(a, [&](const char* name, const auto&) { names.push_back(name); });
    std::size_t members = 0;
    for_each_member([&](const char*, auto, Merge) { ++members; });
    CHECK(names.size() == members + 2);  // and complete, incomplete
    CHECK(names.front() == "views");
    CHECK(names[names.size() - 2] == "complete");
    CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
    std::string axis;
    for_each_field(a, [&](const char* name, const auto& value) {
        if constexpr (std::is_convertible_v<decltype(value), std::string>)
            if (std::string(name) == "axis") axis = value;
    });
    CHECK(axis == "z");
}
