// Caller memory of any layout (MeshArrays), early exit, contact normals, and
// the World's views, filters, user data and per-pair lookup.
#include <catch2/catch.hpp>

#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "abcd/error.hpp"
#include "abcd/shapes.hpp"
#include "abcd/world.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

// A vertex as renderers store it: the position among other attributes.
template <typename Scalar>
struct Vertex {
    Scalar normal[3];
    Scalar position[3];
    float uv[2];
};

// The bunny's positions in an interleaved buffer of Vertex<Scalar>.
template <typename Scalar>
std::vector<Vertex<Scalar>> interleaved(const Mesh& mesh)
{
    std::vector<Vertex<Scalar>> out(mesh.positions.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int k = 0; k < 3; ++k) out[i].position[k] = Scalar(mesh.positions[i][k]), out[i].normal[k] = Scalar(-1);
    return out;
}

// Indices of `Index`, each triangle followed by `pad` unused ones.
template <typename Index>
std::vector<Index> indices(const Mesh& mesh, std::size_t pad)
{
    std::vector<Index> out;
    for (const glm::uvec3& t : mesh.triangles) {
        out.insert(out.end(), {Index(t.x), Index(t.y), Index(t.z)});
        out.insert(out.end(), pad, Index(0xffff));
    }
    return out;
}

struct Scene {
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    Pose near;
    Scene()
    {
        const test::Box box = test::box(bunny);
        near = test::fit(bunny, box.diagonal(), box.centre() + box.diagonal() * glm::dvec3(0.2, 0.03, 0.05), 40.0);
    }
};

}  // namespace

TEST_CASE("raw arrays of every layout give the pairs of the packed path", "[arrays]")
{
    const Scene s;
    const Mesh& bunny = s.bunny;
    REQUIRE(bunny.positions.size() < 65536);  // 16-bit indices hold it
    Detector detector(test::context());
    Options options = test::options();
    options.mode = Mode::Conservative;
    const Result packed = detector.collide(bunny, Pose(1.0), bunny, s.near, options);
    REQUIRE(packed.pairs.size() > 100);
    const std::size_t n = bunny.positions.size(), t = bunny.triangles.size();
    // Before MeshArrays every query made the posed positions in doubles;
    // that is still its one copy on the packed path.
    CHECK(packed.stats.bytes_copied == 2 * n * sizeof(glm::dvec3));

    std::vector<glm::dvec3> doubles(bunny.positions.begin(), bunny.positions.end());
    const auto floats32 = interleaved<float>(bunny);
    const auto doubles64 = interleaved<double>(bunny);
    const auto u16 = indices<std::uint16_t>(bunny, 0);
    const auto u16_padded = indices<std::uint16_t>(bunny, 1);
    const auto u32_padded = indices<std::uint32_t>(bunny, 2);
    const TriangleArray u32(bunny.triangles);

    struct Layout {
        const char* name;
        MeshArrays mesh;
        std::size_t extra_bytes;  // beyond the posed positions
    };
    const Layout layouts[] = {
        {"packed doubles", {PositionArray(std::span<const glm::dvec3>(doubles)), u32}, 0},
        {"floats in an interleaved vertex", {PositionArray(floats32[0].position, n, sizeof(Vertex<float>)), u32}, 0},
        {"doubles in an interleaved vertex", {PositionArray(doubles64[0].position, n, sizeof(Vertex<double>)), u32}, 0},
        {"packed 16-bit indices", {PositionArray(bunny.positions), TriangleArray(u16.data(), t)}, t * 12},
        {"strided 16-bit indices",
         {PositionArray(bunny.positions), TriangleArray(u16_padded.data(), t, 4 * sizeof(std::uint16_t))},
         t * 12},
        {"strided 32-bit indices",
         {PositionArray(bunny.positions), TriangleArray(u32_padded.data(), t, 5 * sizeof(std::uint32_t))},
         t * 12},
    };
    for (const Layout& layout : layouts) {
        INFO(layout.name);
        const Result r = detector.collide(layout.mesh, Pose(1.0), layout.mesh, s.near, options);
        CHECK(r.pairs == packed.pairs);
        CHECK(r.stats.bytes_copied == 2 * (n * sizeof(glm::dvec3) + layout.extra_bytes));
        REQUIRE(r.segments.size() == packed.segments.size());
        for (std::size_t k = 0; k < r.segments.size(); ++k) {
            CHECK(r.segments[k].a == packed.segments[k].a);
            CHECK(r.segments[k].b == packed.segments[k].b);
        }
        CHECK(detector.collide_self(layout.mesh, Pose(1.0), options).pairs ==
              detector.collide_self(bunny, Pose(1.0), options).pairs);
    }
}

TEST_CASE("raw arrays are validated like meshes: bad indices, NaN, null data", "[arrays]")
{
    const Scene s;
    const std::size_t t = s.bunny.triangles.size();
    auto bad = indices<std::uint16_t>(s.bunny, 0);
    bad[3 * 7 + 1] = 60000;
    const MeshArrays out_of_range(PositionArray(s.bunny.positions), TriangleArray(bad.data(), t));
    CHECK_THROWS_WITH(validate(out_of_range, "m"), Catch::Contains("triangle 7 has index 60000"));
    auto vertices = interleaved<double>(s.bunny);
    vertices[5].position[1] = std::nan("");
    const MeshArrays nan(PositionArray(vertices[0].position, vertices.size(), sizeof(Vertex<double>)),
                         TriangleArray(s.bunny.triangles));
    CHECK_THROWS_WITH(validate(nan, "m"), Catch::Contains("position 5 is NaN"));
    const MeshArrays null(PositionArray(static_cast<const float*>(nullptr), 3),
                          TriangleArray(static_cast<const std::uint32_t*>(nullptr), 1));
    CHECK_THROWS_AS(validate(null, "m"), InputError);
    Detector detector(test::context());
    CHECK_THROWS_AS(detector.collide(out_of_range, Pose(1.0), s.bunny, s.near), InputError);
}

TEST_CASE("first_contact stops at the first pair; normals are the triangles' planes", "[arrays]")
{
    const Scene s;
    Detector detector(test::context());
    Options options = test::options();
    options.mode = Mode::Conservative;
    const Result full = detector.collide(s.bunny, Pose(1.0), s.bunny, s.near, options);
    REQUIRE(full.pairs.size() > 100);
    CHECK(full.normals.empty());  // only when asked

    Options first = options;
    first.first_contact = true;
    const Result one = detector.collide(s.bunny, Pose(1.0), s.bunny, s.near, first);
    REQUIRE(one.pairs.size() == 1);
    CHECK(one.pairs[0] == full.pairs[0]);  // the lowest pair: deterministic
    CHECK(one.stats.pcs_unique < full.stats.pcs_unique);
    const Pose far = glm::translate(Pose(1.0), {100.0, 0.0, 0.0});
    CHECK(detector.collide(s.bunny, Pose(1.0), s.bunny, far, first).pairs.empty());

    Options normals = options;
    normals.normals = true;
    const Result r = detector.collide(s.bunny, Pose(1.0), s.bunny, s.near, normals);
    CHECK(r.pairs == full.pairs);
    REQUIRE(r.normals.size() == r.pairs.size());
    for (std::size_t k = 0; k < r.pairs.size(); ++k) {
        const glm::uvec3 ta = s.bunny.triangles[r.pairs[k].a], tb = s.bunny.triangles[r.pairs[k].b];
        const auto world_b = [&](std::uint32_t i) {
            return glm::dvec3(s.near * glm::dvec4(glm::dvec3(s.bunny.positions[i]), 1.0));
        };
        const glm::dvec3 a0(s.bunny.positions[ta.x]), a1(s.bunny.positions[ta.y]), a2(s.bunny.positions[ta.z]);
        const glm::dvec3 na = glm::normalize(glm::cross(a1 - a0, a2 - a0));
        const glm::dvec3 nb = glm::normalize(glm::cross(world_b(tb.y) - world_b(tb.x), world_b(tb.z) - world_b(tb.x)));
        CHECK(glm::length(r.normals[k].a - na) < 1e-9);
        CHECK(glm::length(r.normals[k].b - nb) < 1e-9);
        // The segment lies in both planes.
        const glm::dvec3 along = r.segments[k].b - r.segments[k].a;
        CHECK(std::abs(glm::dot(along, r.normals[k].a)) < 1e-6);
        CHECK(std::abs(glm::dot(along, r.normals[k].b)) < 1e-6);
    }
}

TEST_CASE("a world reads views of caller memory in place, deformed or not", "[arrays][world]")
{
    const Scene s;
    World owned(test::context()), viewed(test::context());
    auto vertices = interleaved<double>(s.bunny);
    const auto u16 = indices<std::uint16_t>(s.bunny, 0);
    const MeshArrays view(PositionArray(vertices[0].position, vertices.size(), sizeof(Vertex<double>)),
                          TriangleArray(u16.data(), u16.size() / 3));
    Options options = test::options();
    options.mode = Mode::Conservative;
    owned.add(s.bunny);
    owned.add(s.bunny, s.near);
    const ObjectId a = viewed.add_view(view);
    viewed.add_view(view, s.near);
    const Frame reference = owned.collide(options);
    Frame frame = viewed.collide(options);
    REQUIRE(frame.collisions.size() == 1);
    CHECK(frame.collisions[0].result.pairs == reference.collisions.at(0).result.pairs);
    CHECK(viewed.mesh(a).positions.data == vertices[0].position);  // not copied in

    // Moved in place, with no call: the next frame sees it.
    for (auto& v : vertices) v.position[0] += 100.0;
    frame = viewed.collide(options);
    CHECK(frame.collisions.empty());
    for (auto& v : vertices) v.position[0] -= 100.0;
    CHECK(viewed.collide(options).collisions.size() == 1);

    // Broken in place, after the world checked it: refused at the next
    // frame, naming the object, instead of read out of bounds.
    auto changing = u16;
    viewed.set_view(a, MeshArrays(view.positions, TriangleArray(changing.data(), changing.size() / 3)));
    CHECK(viewed.collide(options).collisions.size() == 1);
    changing[10] = 65000;
    CHECK_THROWS_WITH(viewed.collide(options), Catch::Contains("object 0") && Catch::Contains("65000"));
    CHECK_THROWS_AS(viewed.set_view(a, MeshArrays(view.positions, TriangleArray(changing.data(), changing.size() / 3))),
                    InputError);
    // set_positions makes it an owned object again: no longer read in place.
    changing[10] = u16[10];
    viewed.set_positions(a, s.bunny.positions);
    CHECK(viewed.mesh(a).positions.data != vertices[0].position);
    changing[10] = 65000;
    CHECK(viewed.collide(options).collisions.size() == 1);
}

TEST_CASE("world filters: groups and masks, a pair filter, user data, per-pair results", "[arrays][world]")
{
    const Scene s;
    World world(test::context());
    const ObjectId a = world.add(s.bunny);
    const ObjectId b = world.add(s.bunny, s.near);
    const ObjectId c = world.add(s.bunny, s.near * glm::translate(Pose(1.0), {0.01, 0.0, 0.0}));
    int body_a = 1, body_c = 3;
    world.set_user_data(a, &body_a);
    world.set_user_data(c, &body_c);
    CHECK(world.user_data(a) == &body_a);
    CHECK(world.user_data(b) == nullptr);
    CHECK(world.user_data(c) == &body_c);
    CHECK_THROWS_AS(world.user_data(99), InputError);

    Frame frame = world.collide(test::options());
    CHECK(frame.box_pairs == 3);
    CHECK(frame.filtered_pairs == 0);
    REQUIRE(frame.collisions.size() == 3);
    const ObjectResult* bc = frame.find(c, b);  // either order
    REQUIRE(bc != nullptr);
    CHECK(bc->a == b);
    CHECK(bc->b == c);
    CHECK(frame.find(b, c) == bc);
    CHECK(frame.find(a, a) == nullptr);  // no self-collision asked
    CHECK(frame.find(a, 99) == nullptr);

    // b and c in group 2, which a's mask leaves out: only b-c are queried.
    world.set_filter(a, {1, ~2u});
    world.set_filter(b, {2, ~0u});
    world.set_filter(c, {2, ~0u});
    CHECK(world.filter(a).mask == ~2u);
    frame = world.collide(test::options());
    CHECK(frame.box_pairs == 1);
    CHECK(frame.filtered_pairs == 2);
    REQUIRE(frame.collisions.size() == 1);
    CHECK(frame.find(b, c) != nullptr);
    // The filter takes both sides: b's mask without group 2 keeps b and c apart too.
    world.set_filter(b, {2, 1u});
    frame = world.collide(test::options());
    CHECK(frame.collisions.empty());
    CHECK(frame.filtered_pairs == 3);

    // A pair filter on top (all filters back to the default first).
    for (const ObjectId id : {a, b, c}) world.set_filter(id, {});
    std::vector<std::pair<ObjectId, ObjectId>> asked;
    world.set_pair_filter([&](ObjectId x, ObjectId y) {
        asked.emplace_back(x, y);
        return !(x == a && y == c);
    });
    frame = world.collide(test::options());
    CHECK(asked.size() == 3);
    for (const auto& [x, y] : asked) CHECK(x < y);
    CHECK(frame.filtered_pairs == 1);
    CHECK(frame.find(a, c) == nullptr);
    CHECK(frame.find(a, b) != nullptr);
    world.set_pair_filter({});
    CHECK(world.collide(test::options()).collisions.size() == 3);

    // first_contact in a world: at most one pair per object pair.
    Options first = test::options();
    first.first_contact = true;
    for (const ObjectResult& r : world.collide(first).collisions) CHECK(r.result.pairs.size() == 1);
}

TEST_CASE("validate_closed accepts closed outward meshes and names what makes another not one", "[mesh]")
{
    for (const Mesh& closed : {uv_sphere(), capsule(), spike()}) CHECK_NOTHROW(validate_closed(closed, "shape"));
    // Real meshes: the bundled bunny is closed; the Wuson is open, the
    // spider open and inconsistently wound.
    CHECK_NOTHROW(validate_closed(test::mesh(test::data("bunny.obj")), "bunny"));
    CHECK_THROWS_WITH(validate_closed(test::mesh(test::model("OFF/Wuson.off")), "Wuson"),
                      Catch::Contains("412 boundary edges"));
    CHECK_THROWS_WITH(validate_closed(test::mesh(test::model("OBJ/spider.obj")), "spider"),
                      Catch::Contains("72 boundary edges") && Catch::Contains("10 edges that two triangles run"));
    // A cube, then broken four ways.
    const std::vector<glm::vec3> corners = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const std::vector<glm::uvec3> cube = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                          {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
    CHECK_NOTHROW(validate_closed(MeshView{corners, cube}, "cube"));
    std::vector<glm::uvec3> open(cube.begin(), cube.end() - 1);
    CHECK_THROWS_WITH(validate_closed(MeshView{corners, open}, "open"),
                      Catch::Contains("mesh 'open'") && Catch::Contains("3 boundary edges") &&
                          Catch::Contains("vertices 0 and 3, triangle 1)"));
    std::vector<glm::uvec3> flipped = cube;
    std::swap(flipped[3].y, flipped[3].z);
    CHECK_THROWS_WITH(validate_closed(MeshView{corners, flipped}, "flipped"),
                      Catch::Contains("3 edges that two triangles run in the same direction") &&
                          Catch::Contains("inconsistent orientation"));
    std::vector<glm::uvec3> fin = cube;
    fin.push_back({0, 2, 4});  // a fin inside, on edges 0-2 and 0-4 of the faces
    CHECK_THROWS_WITH(validate_closed(MeshView{corners, fin}, "fin"),
                      Catch::Contains("1 boundary edges") &&
                          Catch::Contains("2 non-manifold edges in more than two triangles") &&
                          Catch::Contains("vertices 0 and 2, triangles 0, 1, 12"));
    std::vector<glm::uvec3> inverted = cube;
    for (glm::uvec3& t : inverted) std::swap(t.y, t.z);
    CHECK_THROWS_WITH(validate_closed(MeshView{corners, inverted}, "inverted"), Catch::Contains("inside out"));
    // A triangle with a repeated index bounds nothing and is left out; the
    // bad index still fails as validate() says.
    std::vector<glm::uvec3> sliver = cube;
    sliver.push_back({1, 1, 2});
    CHECK_NOTHROW(validate_closed(MeshView{corners, sliver}, "cube"));
    sliver.push_back({1, 2, 99});
    CHECK_THROWS_WITH(validate_closed(MeshView{corners, sliver}, "cube"), Catch::Contains("index 99"));
    const std::vector<glm::uvec3> both_sides = {{0, 1, 2}, {0, 2, 1}};
    CHECK_THROWS_WITH(validate_closed(MeshView{corners, both_sides}, "flat"), Catch::Contains("encloses no volume"));
}
