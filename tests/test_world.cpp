// The world API: many objects, poses, deformation and fracture between frames.
#include <catch2/catch.hpp>

#include <functional>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "shapes.hpp"
#include "test_options.hpp"

using namespace abcd;

TEST_CASE("a world collides every overlapping object pair, as the pair API does", "[world]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const test::Box box = test::box(bunny);
    const Pose near =
        test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.2, 0.03, 0.05), 40.0);
    const Pose far = glm::translate(Pose(1.0), {100.0, 0.0, 0.0});

    World world(test::context());
    const ObjectId a = world.add(bunny);
    const ObjectId b = world.add(bunny, near);
    const ObjectId c = world.add(bunny, far);
    REQUIRE(world.size() == 3);
    Frame frame = world.collide(test::options());
    CHECK(frame.box_pairs == 1);
    REQUIRE(frame.collisions.size() == 1);
    CHECK(frame.collisions[0].a == a);
    CHECK(frame.collisions[0].b == b);
    Detector detector(test::context());
    CHECK(frame.collisions[0].result.pairs == detector.collide(bunny, Pose(1.0), bunny, near, test::options()).pairs);

    // A new pose takes effect in the next frame.
    world.set_pose(c, near);
    frame = world.collide(test::options());
    CHECK(frame.box_pairs == 3);
    CHECK(frame.collisions.size() == 3);  // a-b, a-c, and b-c (the same place)
    world.remove(c);
    CHECK(world.collide(test::options()).collisions.size() == 1);
    CHECK_THROWS_AS(world.set_pose(c, Pose(1.0)), abcd::Error);
}

TEST_CASE("a frame's stats hold its queries' work, the world's posing and sweep, and the whole call's time", "[world]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const test::Box box = test::box(bunny);
    World world(test::context());
    for (int k = 0; k < 3; ++k)
        world.add(bunny, test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.1 * k, 0, 0),
                                   20.0 * k));
    const Frame frame = world.collide(test::options());
    REQUIRE(frame.collisions.size() == 3);
    const Stats& s = frame.stats;
    // Every object posed once a frame, in doubles; its packed indices read in place.
    CHECK(s.bytes_copied == 3 * bunny.positions.size() * sizeof(glm::dvec3));
    CHECK(s.total_ms >= s.broadphase_ms + s.gpu_wall_ms + s.narrowphase_ms);
    double query_broadphase_ms = 0.0;
    std::uint64_t pcs = 0, collisions = 0;
    for (const ObjectResult& c : frame.collisions) {
        CHECK(c.result.stats.bytes_copied == 0);  // the frame's posing, not the query's
        CHECK(c.result.stats.total_ms == s.total_ms);
        query_broadphase_ms += c.result.stats.broadphase_ms;
        pcs += c.result.stats.pcs;
        collisions += c.result.stats.collisions;
    }
    CHECK(s.broadphase_ms >= query_broadphase_ms);  // and the world's sweep
    CHECK(s.pcs == pcs);
    CHECK(s.collisions == collisions);

    Detector detector(test::context());
    const Result r = detector.collide(bunny, Pose(1.0), bunny, Pose(1.0), test::options());
    CHECK(r.stats.bytes_copied == 2 * bunny.positions.size() * sizeof(glm::dvec3));
    CHECK(r.stats.total_ms >= r.stats.broadphase_ms + r.stats.gpu_wall_ms + r.stats.narrowphase_ms);
}

TEST_CASE("a world follows deforming vertices and changing triangles with no rebuild", "[world]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const test::Box box = test::box(bunny);
    const Pose near =
        test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.2, 0.03, 0.05), 40.0);
    World world(test::context());
    const ObjectId a = world.add(bunny);
    const ObjectId b = world.add(bunny, near);
    Options options = test::options();
    options.mode = Mode::Conservative;
    const auto truth = test::exact_pairs(bunny, Pose(1.0), bunny, near);
    REQUIRE(world.collide(options).collisions.at(0).result.pairs == truth);

    // Deformation: pull every vertex of b away, then put it back.
    std::vector<glm::vec3> moved = bunny.positions;
    for (auto& p : moved) p.x += 50.0f;
    world.set_positions(b, moved);
    CHECK(world.collide(options).collisions.empty());
    world.set_positions(b, bunny.positions);
    CHECK(world.collide(options).collisions.at(0).result.pairs == truth);

    // Deformation in place: squash a toward its centre; the result is the exact one.
    std::vector<glm::vec3> squashed = bunny.positions;
    for (auto& p : squashed) p = glm::vec3(box.centre()) + (p - glm::vec3(box.centre())) * glm::vec3(1.0f, 0.6f, 1.0f);
    world.set_positions(a, squashed);
    const Mesh squashed_mesh{squashed, bunny.triangles};
    const auto squashed_truth = test::exact_pairs(squashed_mesh, Pose(1.0), bunny, near);
    REQUIRE(squashed_truth != truth);
    CHECK(world.collide(options).collisions.at(0).result.pairs == squashed_truth);
    world.set_positions(a, bunny.positions);

    // Fracture: drop the first half of b's triangles; indices are the new list's.
    const std::vector<glm::uvec3> kept(bunny.triangles.begin() + bunny.triangles.size() / 2, bunny.triangles.end());
    world.set_triangles(b, kept);
    const Mesh fractured{bunny.positions, kept};
    const auto fractured_truth = test::exact_pairs(bunny, Pose(1.0), fractured, near);
    REQUIRE(fractured_truth.size() < truth.size());
    CHECK(world.collide(options).collisions.at(0).result.pairs == fractured_truth);

    // Bad changes are refused and leave the object as it was.
    std::vector<glm::uvec3> broken = kept;
    broken[0].x = 1u << 30;
    CHECK_THROWS_AS(world.set_triangles(b, broken), abcd::Error);
    CHECK(world.mesh(b).triangles.size() == kept.size());
    CHECK(world.collide(options).collisions.at(0).result.pairs == fractured_truth);
}

TEST_CASE("set_mesh changes positions and triangles at once, where neither alone leaves a valid mesh", "[world]")
{
    // Two triangles over four vertices, crossing a third triangle of object b.
    const Mesh before{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 3, 2}}};
    const Mesh cross{{{0.2f, 0.2f, -0.5f}, {0.3f, 0.3f, 0.5f}, {0.2f, 0.4f, 0.5f}}, {{0, 1, 2}}};
    // The new mesh's first four vertices lie on one line, so the old
    // triangles over them have no area, and its triangle needs a fifth vertex.
    const Mesh after{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {0.25f, 1, 0}}, {{0, 1, 4}}};
    World world(test::context());
    const ObjectId a = world.add(before);
    world.add(cross);
    const Options options = test::options();
    REQUIRE(world.collide(options).collisions.size() == 1);

    // Either order of the two single-array calls is refused midway...
    CHECK_THROWS_AS(world.set_positions(a, after.positions), abcd::InputError);
    CHECK_THROWS_AS(world.set_triangles(a, after.triangles), abcd::InputError);
    CHECK(world.mesh(a).positions.size() == 4);
    // ...where set_mesh takes both together.
    world.set_mesh(a, after);
    REQUIRE(world.mesh(a).positions.size() == 5);
    REQUIRE(world.mesh(a).triangles.size() == 1);
    const Frame frame = world.collide(options);
    REQUIRE(frame.collisions.size() == 1);
    CHECK(frame.collisions[0].result.pairs == test::exact_pairs(after, Pose(1.0), cross, Pose(1.0)));
    CHECK(frame.collisions[0].result.pairs.size() == 1);

    // A bad mesh is refused as a whole and leaves the object as it was.
    Mesh broken = after;
    broken.triangles[0].z = 5;
    CHECK_THROWS_AS(world.set_mesh(a, broken), abcd::InputError);
    CHECK(world.mesh(a).positions.size() == 5);
}

TEST_CASE("a world reports self-collision for the objects marked for it", "[world]")
{
    const Mesh cloth = test::folded_cloth(22);
    World world(test::context());
    const ObjectId id = world.add(cloth);
    CHECK(world.collide(test::options()).collisions.empty());  // not marked
    world.set_self_collision(id, true);
    Options options = test::options();
    options.mode = Mode::Conservative;
    const Frame frame = world.collide(options);
    REQUIRE(frame.collisions.size() == 1);
    CHECK(frame.collisions[0].a == id);
    CHECK(frame.collisions[0].b == id);
    CHECK(frame.collisions[0].result.pairs == test::exact_self_pairs(cloth, Pose(1.0)));
}

TEST_CASE("a pair filter that changes the world gets an abcd::Error, and the world stays usable", "[world]")
{
    World world(test::context());
    const Mesh box = test::box_mesh({0, 0, 0}, {1, 1, 1});
    const ObjectId a = world.add(box, Pose(1.0));
    const ObjectId b = world.add(box, glm::translate(Pose(1.0), {0.5, 0.5, 0.5}));
    const std::vector<std::function<void()>> changes = {
        [&] { world.remove(b); },
        [&] { world.set_view(b, box.view()); },
        [&] { world.add(box, Pose(1.0)); },
        [&] { world.set_pose(a, Pose(1.0)); },
        [&] { world.set_positions(a, box.positions); },
        [&] { world.set_pair_filter({}); },
        [&] { world.collide(test::options()); },
    };
    for (std::size_t k = 0; k < changes.size(); ++k) {
        INFO("change " << k);
        int calls = 0;
        world.set_pair_filter([&](ObjectId, ObjectId) {
            ++calls;
            CHECK_THROWS_WITH(changes[k](), Catch::Contains("during World::collide"));
            return true;
        });
        const Frame frame = world.collide(test::options());
        CHECK(calls == 1);
        REQUIRE(frame.collisions.size() == 1);
        CHECK(world.size() == 2);
    }
    // Reading it is fine.
    world.set_pair_filter([&](ObjectId x, ObjectId) { return world.mesh(x).triangles.size() == 12; });
    CHECK(world.collide(test::options()).collisions.size() == 1);
}

namespace {

// Frame 40 of the bundled deforming scene, where many objects touch, put
// into `world` and collided whole.
Frame deforming_frame(World& world)
{
    Scene scene = Scene::load(test::data("scenes/b_deforming.json"));
    scene.apply(40, world);
    return world.collide(test::options());
}

// That `part` of a frame holds exactly the collisions of `whole` that
// `belongs` picks, in order and pair for pair; how many that is.
template <class Belongs>
std::size_t check_part(const Frame& part, const Frame& whole, Belongs belongs)
{
    std::vector<const ObjectResult*> expected;
    for (const ObjectResult& c : whole.collisions)
        if (belongs(c)) expected.push_back(&c);
    REQUIRE(part.collisions.size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
        CHECK(part.collisions[k].a == expected[k]->a);
        CHECK(part.collisions[k].b == expected[k]->b);
        CHECK(part.collisions[k].result.pairs == expected[k]->result.pairs);
    }
    return expected.size();
}

}  // namespace

TEST_CASE("collide_object gives exactly the frame's collisions that involve one object", "[world]")
{
    World world(test::context());
    const Frame whole = deforming_frame(world);
    REQUIRE(whole.collisions.size() > 2);
    std::size_t checked = 0;
    for (ObjectId id = 0; id < world.size(); ++id) {
        INFO("object " << id);
        const Frame mine = world.collide_object(id, test::options());
        checked += check_part(mine, whole, [&](const ObjectResult& c) { return c.a == id || c.b == id; });
    }
    CHECK(checked == 2 * whole.collisions.size() - [&] {
        std::size_t selves = 0;
        for (const ObjectResult& c : whole.collisions) selves += c.a == c.b ? 1 : 0;
        return selves;
    }());
    CHECK_THROWS_AS(world.collide_object(9999, test::options()), Error);
}

TEST_CASE("collide_sets gives exactly the frame's collisions between two sets of objects", "[world]")
{
    World world(test::context());
    const Frame whole = deforming_frame(world);
    const auto n = static_cast<ObjectId>(world.size());
    REQUIRE(n > 3);
    // Evens against the first half (some in both, so pairs inside the overlap
    // and self-collisions of objects in both count once), and a set against itself.
    std::vector<ObjectId> evens, low, all;
    for (ObjectId id = 0; id < n; ++id) {
        if (id % 2 == 0) evens.push_back(id);
        if (id < n / 2) low.push_back(id);
        all.push_back(id);
    }
    const auto in = [](const std::vector<ObjectId>& set, ObjectId id) {
        return std::find(set.begin(), set.end(), id) != set.end();
    };
    struct Case {
        std::vector<ObjectId> first, second;
    };
    std::size_t seen = 0;
    for (const Case& c : {Case{evens, low}, Case{low, evens}, Case{all, all}, Case{evens, evens}, Case{{}, all}}) {
        const Frame mine = world.collide_sets(c.first, c.second, test::options());
        seen += check_part(mine, whole, [&](const ObjectResult& r) {
            return (in(c.first, r.a) && in(c.second, r.b)) || (in(c.first, r.b) && in(c.second, r.a));
        });
    }
    CHECK(seen > whole.collisions.size());  // the cases are not all empty
    const ObjectId twice[] = {1, 1};
    CHECK(world.collide_sets(twice, all, test::options()).collisions.size() ==
          world.collide_object(1, test::options()).collisions.size());
    const ObjectId unknown[] = {9999};
    CHECK_THROWS_AS(world.collide_sets(unknown, all, test::options()), Error);
}

TEST_CASE("a contact callback sees each colliding object pair as it is found, and can stop the frame", "[world]")
{
    World world(test::context());
    const Frame whole = deforming_frame(world);
    REQUIRE(whole.collisions.size() > 2);
    std::vector<std::pair<ObjectId, ObjectId>> seen;
    std::size_t pairs = 0;
    std::vector<Stats> stats_seen;
    const Frame streamed = world.collide(test::options(), [&](ObjectId a, ObjectId b, const Result& r) {
        seen.emplace_back(a, b);
        pairs += r.pairs.size();
        stats_seen.push_back(r.stats);
        return true;
    });
    CHECK(!streamed.stopped);
    REQUIRE(seen.size() == whole.collisions.size());
    std::size_t whole_pairs = 0;
    for (std::size_t k = 0; k < seen.size(); ++k) {
        CHECK(seen[k] == std::pair(whole.collisions[k].a, whole.collisions[k].b));  // the frame's order
        whole_pairs += whole.collisions[k].result.pairs.size();
        // The callback's result carries its query's stats, as the frame's
        // does (only times differ).
        const Stats& in_call = stats_seen[k];
        const Stats& in_frame = streamed.collisions[k].result.stats;
        CHECK(in_call.collisions == streamed.collisions[k].result.pairs.size());
        CHECK(in_call.fragments > 0);
        CHECK(in_call.fragments == in_frame.fragments);
        CHECK(in_call.pcs == in_frame.pcs);
        CHECK(in_call.views == in_frame.views);
        CHECK(in_call.samples == in_frame.samples);
        CHECK(in_call.total_ms > 0.0);
        CHECK(in_call.total_ms <= in_frame.total_ms);
    }
    CHECK(pairs == whole_pairs);
    // "Does anything touch?": stop at the first.
    int calls = 0;
    const Frame first = world.collide(test::options(), [&](ObjectId, ObjectId, const Result&) {
        ++calls;
        return false;
    });
    CHECK(calls == 1);
    CHECK(first.stopped);
    REQUIRE(!first.collisions.empty());
    CHECK(first.collisions.front().result.pairs == whole.collisions.front().result.pairs);
    // The world is usable again, and the callback may read it.
    CHECK(world
              .collide(test::options(),
                       [&](ObjectId a, ObjectId, const Result&) { return world.mesh(a).triangles.size() > 0; })
              .collisions.size() == whole.collisions.size());
}
