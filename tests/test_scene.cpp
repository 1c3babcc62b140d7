// Scenes: procedural shapes, scene files (bad ones refused), motions against
// their formulas, tearing, Scene::apply against a fresh World, and the
// bundled scenes of the paper against the exact reference.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/vector_relational.hpp>

#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "abcd/shapes.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

struct Edges {
    std::size_t boundary = 0;  // edges of one triangle
    std::size_t shared = 0;    // edges of two triangles, one each way round
    std::size_t bad = 0;       // more than two triangles, or two the same way round
};

Edges edges(const Mesh& m)
{
    std::map<std::pair<unsigned, unsigned>, int> directed;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    Edges e;
    for (const auto& [edge, count] : directed) {
        const auto back = directed.find({edge.second, edge.first});
        const int reverse = back == directed.end() ? 0 : back->second;
        if (count != 1 || reverse > 1)
            ++e.bad;
        else if (reverse == 0)
            ++e.boundary;
        else if (edge.first < edge.second)
            ++e.shared;
    }
    return e;
}

// Positive for a closed surface whose triangles turn counter-clockwise seen from outside.
double volume(const Mesh& m)
{
    double v = 0.0;
    for (const auto& t : m.triangles)
        v += glm::dot(glm::dvec3(m.positions[t.x]),
                      glm::cross(glm::dvec3(m.positions[t.y]), glm::dvec3(m.positions[t.z]))) /
             6.0;
    return v;
}

glm::dvec3 normal(const Mesh& m, const glm::uvec3& t)
{
    const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
    return glm::cross(b - a, c - a);
}

glm::dvec3 moved(const Pose& pose, glm::dvec3 p) { return glm::dvec3(pose * glm::dvec4(p, 1.0)); }

Mesh copy(const MeshArrays& v)
{
    Mesh m;
    for (std::size_t i = 0; i < v.positions.size(); ++i) m.positions.push_back(glm::vec3(v.positions[i]));
    for (std::size_t i = 0; i < v.triangles.size(); ++i) m.triangles.push_back(v.triangles[i]);
    return m;
}

// Scene files written for one test, removed with it.
struct TempScenes {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("abcd-scene-test-" + std::to_string(getpid()));
    TempScenes() { std::filesystem::create_directories(dir); }
    ~TempScenes() { std::filesystem::remove_all(dir); }
    std::string write(const std::string& name, const std::string& text) const
    {
        const auto path = dir / name;
        std::ofstream(path) << text;
        return path.string();
    }
};

std::string one_object(const std::string& object, const std::string& top = "\"frames\": 10, \"dt\": 0.1")
{
    return "{" + top + ", \"objects\": [" + object + "]}";
}

const std::string scenes = std::string(ABCD_DATA_DIR) + "/scenes/";
const char* bundled[] = {"a_bunnies.json", "b_deforming.json", "c_torn_cloth.json", "d_cloth_self.json", "e_deep.json"};

}  // namespace

TEST_CASE("shapes: the paper's triangle counts, closed shapes closed and facing out", "[scene]")
{
    const Mesh ground = ground_grid();
    CHECK(ground.triangles.size() == 1922);  // the paper's ground of about 1.9K
    CHECK(capsule().triangles.size() == 360);
    CHECK(spike().triangles.size() == 2100);  // the paper's sharp objects of 2.1K
    CHECK(uv_sphere().triangles.size() == 720);
    const Mesh cloth = cloth_patch();
    CHECK(cloth.positions.size() == 22 * 22);
    CHECK(cloth_patch({2.0, 2.0, 29, 29}).triangles.size() == 1568);  // the paper's torn cloth of 1.6K

    struct Closed {
        const char* name;
        Mesh mesh;
        double volume;  // of the smooth shape
    };
    const double pi = 3.141592653589793;
    const Closed closed[] = {
        {"sphere", uv_sphere(), 4.0 / 3.0 * pi * 0.125},
        {"capsule", capsule(), pi * 0.01 * 0.6 + 4.0 / 3.0 * pi * 0.001},
        {"spike", spike(), pi * 0.0004 * 0.4 / 3.0},
        {"coarse capsule", capsule({0.5, 1.0, 3, 1, 1}), 0.0},
    };
    for (const auto& c : closed) {
        INFO(c.name);
        CHECK_NOTHROW(validate(c.mesh, c.name));
        const Edges e = edges(c.mesh);
        CHECK(e.bad == 0);
        CHECK(e.boundary == 0);
        CHECK(e.shared * 2 == c.mesh.triangles.size() * 3);
        CHECK(volume(c.mesh) > 0.0);
        // Inscribed polygons: a little less than the smooth shape (12 segments: 95%).
        if (c.volume > 0.0) {
            CHECK(volume(c.mesh) < c.volume);
            CHECK(volume(c.mesh) > 0.9 * c.volume);
        }
    }
    for (const Mesh* open : {&ground, &cloth}) {
        const Edges e = edges(*open);
        CHECK(e.bad == 0);
        const std::size_t side = open == &ground ? 31 : 21;
        CHECK(e.boundary == 4 * side);
        for (const auto& t : open->triangles) REQUIRE(normal(*open, t).y > 0.0);
    }

    CHECK_THROWS_WITH(ground_grid({4, 4, 0, 3}), Catch::Contains("cells_x=0"));
    CHECK_THROWS_WITH(cloth_patch({1, -1, 4, 4}), Catch::Contains("size_z"));
    CHECK_THROWS_WITH(uv_sphere({0.5, 16, 2}), Catch::Contains("segments=2"));
    CHECK_THROWS_WITH(capsule({0.1, 0.0}), Catch::Contains("length"));
    CHECK_THROWS_WITH(spike({0.02, 0.4, 35, 5000}), Catch::Contains("rings=5000"));
}

TEST_CASE("bad scene files are refused with the file's name and the reason", "[scene]")
{
    TempScenes temp;
    const std::string shape = "\"shape\": {\"type\": \"sphere\"}";
    const struct {
        std::string name, text, reason;
    } cases[] = {
        {"not-json.json", "{\"frames\": 10, \"objects\": [", "not valid JSON"},
        {"no-objects.json", "{\"frames\": 10}", "objects: is required"},
        {"empty-objects.json", "{\"objects\": []}", "non-empty array"},
        {"frames.json", one_object("{" + shape + "}", "\"frames\": 0"), "frames: 0 must be at least 1"},
        {"dt.json", one_object("{" + shape + "}", "\"dt\": -0.1"), "dt: -0.1 must be positive"},
        {"top-key.json", one_object("{" + shape + "}", "\"frame\": 10"), "scene.frame: unknown key"},
        {"shape-type.json", one_object("{\"shape\": {\"type\": \"cube\"}}"), "unknown shape 'cube'"},
        {"negative-count.json", one_object("{\"shape\": {\"type\": \"ground\", \"cells\": [-4, 4]}}"),
         "shape.cells: -4 must be at least 1"},
        {"fraction-count.json", one_object("{\"shape\": {\"type\": \"sphere\", \"rings\": 2.5}}"), "whole number"},
        {"huge-count.json", one_object("{\"shape\": {\"type\": \"spike\", \"rings\": 100000}}"), "rings=100000"},
        {"motion-type.json", one_object("{" + shape + ", \"motion\": {\"type\": \"flying\"}}"),
         "unknown motion 'flying'"},
        {"motion-key.json", one_object("{" + shape + ", \"motion\": {\"type\": \"falling\", \"heigth\": 2}}"),
         "motion.heigth: unknown key (known here: gravity, height, spin, spin_axis, start, type)"},
        {"missing-mesh.json", one_object("{\"name\": \"ghost\", \"mesh\": \"no/such.obj\"}"), "(ghost).mesh"},
        {"mesh-and-shape.json", one_object("{\"mesh\": \"a.obj\", " + shape + "}"), "both a mesh and a shape"},
        {"nothing.json", one_object("{\"name\": \"void\"}"), "needs a mesh"},
        {"position.json", one_object("{" + shape + ", \"position\": \"up\"}"), "position: must be an array of 3"},
        {"rotation-axis.json", one_object("{" + shape + ", \"rotation\": [30, 0, 0, 0]}"), "axis"},
        {"size.json", one_object("{" + shape + ", \"size\": -2}"), "size: -2 must be positive"},
        {"copies.json", one_object("{" + shape + ", \"copies\": {\"count\": 0}}"),
         "copies.count: 0 must be at least 1"},
        {"sine.json", one_object("{" + shape + ", \"deform\": {\"type\": \"sine\", \"amplitude\": 0.1}}"),
         "deform.wavelength: is required"},
        {"deform-type.json", one_object("{" + shape + ", \"deform\": [{\"type\": \"melt\"}]}"),
         "deform[0].type: unknown deformation 'melt'"},
        {"tear-band.json",
         one_object("{\"shape\": {\"type\": \"cloth\"}, \"tear\": {\"from\": [0, 0], \"to\": [1, 0], \"speed\": 1, "
                    "\"opening\": 0.2, \"band\": 0.1}}"),
         "band: must be wider than the opening"},
        {"tear-point.json",
         one_object("{\"shape\": {\"type\": \"cloth\"}, \"tear\": {\"from\": [0, 0], \"to\": [0, 0], \"speed\": 1}}"),
         "a tear needs a line"},
        {"object-not-object.json", one_object("42"), "objects[0]: must be a JSON object"},
        {"infinite.json", one_object("{" + shape + ", \"position\": [0, 1e999, 0]}"), "not valid JSON"},
    };
    for (const auto& c : cases) {
        INFO(c.name << ": " << c.text);
        const std::string path = temp.write(c.name, c.text);
        CHECK_THROWS_AS(Scene::load(path), abcd::Error);
        CHECK_THROWS_WITH(Scene::load(path), Catch::Contains("scene '" + path + "'") && Catch::Contains(c.reason));
    }
    CHECK_THROWS_WITH(Scene::load(temp.dir / "absent.json"),
                      Catch::Contains("absent.json") && Catch::Contains("cannot open"));
    CHECK_THROWS_WITH(Scene::load(temp.dir), Catch::Contains("is a directory"));
    // The object's index and name say which one is wrong.
    const std::string two = temp.write("second.json", "{\"objects\": [{" + shape + "}, {\"name\": \"odd\", " + shape +
                                                          ", \"self_collision\": 1}]}");
    CHECK_THROWS_WITH(Scene::load(two), Catch::Contains("objects[1] (odd).self_collision: must be true or false"));
}

TEST_CASE("motions give the poses of their formulas at each frame", "[scene]")
{
    TempScenes temp;
    const std::string path = temp.write("motions.json", R"({
      "frames": 20, "dt": 0.1,
      "objects": [
        {"name": "still", "shape": {"type": "sphere"}, "position": [1, 2, 3], "rotation": [90, 0, 0, 1]},
        {"name": "drop", "shape": {"type": "sphere"}, "position": [0, 0.5, 0],
         "motion": {"type": "falling", "height": 1.0, "gravity": 10, "spin": 90, "start": 0.1}},
        {"name": "turn", "shape": {"type": "sphere"}, "position": [2, 0, 0],
         "motion": {"type": "rotating", "axis": [0, 2, 0], "speed": 45, "centre": [1, 0, 0]}},
        {"name": "slide", "shape": {"type": "sphere"}, "position": [0, 0, 0],
         "motion": {"type": "linear", "velocity": [1, 0, -2], "duration": 0.3, "start": 0.2}},
        {"name": "row", "shape": {"type": "sphere"}, "position": [0, 3, 0],
         "motion": {"type": "falling", "height": 0.2}, "copies": {"count": 3, "step": [1, 0, 0], "delay": 0.5}}
      ]})");
    Scene scene = Scene::load(path);
    CHECK(scene.name() == "motions");
    CHECK(scene.frames() == 20);
    CHECK(scene.dt() == 0.1);
    REQUIRE(scene.size() == 7);
    const glm::dvec3 o(0.0), x(1.0, 0.0, 0.0);

    auto at = [&](int f) { return scene.frame(f); };
    // Static: placed, turned 90 degrees about z, never changing.
    CHECK(glm::length(moved(at(7)[0].pose, x) - glm::dvec3(1, 3, 3)) < 1e-12);
    CHECK_FALSE(at(7)[0].deformed);
    CHECK(at(0)[0].deformed);
    CHECK(at(0)[0].retopologized);

    // Falling from 1 m above its rest at 0.5 m, clock from t = 0.1, lands at t = 0.1 + sqrt(0.2).
    CHECK(moved(at(1)[1].pose, o).y == Approx(1.5));
    CHECK(moved(at(3)[1].pose, o).y == Approx(1.5 - 0.5 * 10 * 0.2 * 0.2));
    CHECK(moved(at(3)[1].pose, x).x == Approx(std::cos(glm::radians(18.0))));
    CHECK(moved(at(3)[1].pose, x).z == Approx(-std::sin(glm::radians(18.0))));  // counter-clockwise about +y
    CHECK(moved(at(10)[1].pose, o).y == 0.5);                                   // at rest, exactly
    const double landed = 90.0 * std::sqrt(0.2);
    CHECK(moved(at(10)[1].pose, x).x == Approx(std::cos(glm::radians(landed))));

    // Rotating about the y axis through (1, 0, 0) at 45 degrees a second.
    const double a = glm::radians(45.0 * 1.2);
    const glm::dvec3 turned = moved(at(12)[2].pose, o);
    CHECK(turned.x == Approx(1.0 + std::cos(a)));
    CHECK(turned.z == Approx(-std::sin(a)));

    // Linear: nothing before 0.2 s, then 1 m/s along x for 0.3 s.
    CHECK(moved(at(1)[3].pose, o) == o);
    CHECK(moved(at(4)[3].pose, o).x == Approx(0.2));
    CHECK(moved(at(4)[3].pose, o).z == Approx(-0.4));
    CHECK(moved(at(15)[3].pose, o).x == Approx(0.3));

    // Copies: one step apart, each half a second after the one before.
    const auto row = at(3);
    CHECK(row[4].name == "row[0]");
    CHECK(row[6].name == "row[2]");
    CHECK(moved(row[4].pose, o) == glm::dvec3(0.0, 3.0, 0.0));  // landed after 0.2 s
    CHECK(moved(row[5].pose, o).x == 1.0);
    CHECK(moved(row[5].pose, o).y == Approx(3.2));  // not started
    CHECK(moved(row[6].pose, o).x == 2.0);
    CHECK_THROWS_AS(scene.frame(-1), abcd::Error);
}

TEST_CASE("a size scales a mesh file to that box diagonal, as the tests' fit() does", "[scene]")
{
    // Scene e is the deep interpenetration of the accuracy figures at frame 0.
    Scene scene = Scene::load(scenes + "e_deep.json");
    const auto objects = scene.frame(0);
    const test::MeshPair deep = test::deep_interpenetration();
    REQUIRE(objects.size() == 2);
    CHECK(objects[0].pose == deep.pose_a);
    CHECK(objects[1].pose == deep.pose_b);
    CHECK(copy(objects[0].mesh).positions == deep.a.positions);
    CHECK(copy(objects[1].mesh).triangles == deep.b.triangles);
}

TEST_CASE("deformations: a travelling sine wave and a fold, as their formulas say", "[scene]")
{
    TempScenes temp;
    const std::string path = temp.write("deform.json", R"({
      "frames": 10, "dt": 0.5,
      "objects": [
        {"name": "wave", "shape": {"type": "cloth", "size": [2, 2], "vertices": [5, 5]},
         "deform": {"type": "sine", "amplitude": 0.1, "wavelength": 2, "speed": 0.5}},
        {"name": "crease", "shape": {"type": "cloth", "size": [2, 2], "vertices": [5, 5]},
         "deform": {"type": "fold", "point": [0.25, 0], "towards": [1, 0], "radius": 0, "from": 90, "to": 180, "speed": 90}},
        {"name": "bend", "shape": {"type": "cloth", "size": [2, 2], "vertices": [5, 5]},
         "deform": {"type": "fold", "point": [0, 0], "towards": [1, 0], "radius": 0.1, "from": 180, "to": 180}}
      ]})");
    Scene scene = Scene::load(path);
    const Mesh flat = cloth_patch({2.0, 2.0, 5, 5});
    const double pi = 3.141592653589793;
    for (int f : {0, 3}) {
        const auto objects = scene.frame(f);
        const double t = 0.5 * f;
        for (std::size_t i = 0; i < flat.positions.size(); ++i) {
            const glm::vec3 p = flat.positions[i];
            const glm::vec3 q = objects[0].mesh.positions[i];
            CHECK(q.x == p.x);
            CHECK(q.y == Approx(0.1 * std::sin(pi * (p.x - 0.5 * t))).margin(1e-6));
        }
        CHECK(objects[0].deformed);
    }
    // The crease turns 90 degrees a second from 90: a second later it lies flat back over.
    auto crease = scene.frame(2);
    for (std::size_t i = 0; i < flat.positions.size(); ++i) {
        const glm::vec3 p = flat.positions[i], q = crease[1].mesh.positions[i];
        const glm::vec3 expect = p.x <= 0.25f ? p : glm::vec3(0.25f - (p.x - 0.25f), 0.0f, p.z);
        CHECK(glm::length(q - expect) < 1e-6f);
    }
    CHECK(crease[1].deformed);
    CHECK_FALSE(scene.frame(3)[1].deformed);  // the fold stopped at 180
    // A bend of radius r at 180 degrees: half a turn of the cylinder, then back over at height 2r.
    const auto bend = scene.frame(0)[2];
    for (std::size_t i = 0; i < flat.positions.size(); ++i) {
        const glm::vec3 p = flat.positions[i], q = bend.mesh.positions[i];
        if (p.x <= 0.0f) continue;
        INFO("x = " << p.x);
        CHECK(q.x == Approx(-(p.x - 0.1 * pi)).margin(1e-6));
        CHECK(q.y == Approx(0.2).margin(1e-6));
        CHECK(q.z == p.z);
    }
}

TEST_CASE("tearing: the cut follows the front, vertices split, the sheet stays valid and comes apart", "[scene]")
{
    TempScenes temp;
    // 9 x 9 vertices over 2 x 2 m: the line z = 0 is a row of vertices, 8 edges long.
    const std::string path = temp.write("tear.json", R"({
      "frames": 30, "dt": 0.1,
      "objects": [
        {"name": "sheet", "shape": {"type": "cloth", "size": [2, 2], "vertices": [9, 9]},
         "tear": {"from": [-1, 0], "to": [1, 0], "speed": 1, "start": 0.5, "opening": 0.1, "band": 0.5}}
      ]})");
    Scene scene = Scene::load(path);
    const Mesh rest = cloth_patch({2.0, 2.0, 9, 9});

    Mesh before = copy(scene.frame(4)[0].mesh);  // the front has not left yet
    CHECK(before.triangles == rest.triangles);
    CHECK(before.positions == rest.positions);
    CHECK_FALSE(scene.frame(5)[0].retopologized);

    std::size_t last_vertices = rest.positions.size();
    int changes = 0;
    for (int f = 6; f <= 30; ++f) {
        const auto object = scene.frame(f)[0];
        const Mesh m = copy(object.mesh);
        INFO("frame " << f);
        REQUIRE_NOTHROW(validate(m, "sheet"));
        CHECK(m.triangles.size() == rest.triangles.size());
        for (const auto& t : m.triangles) REQUIRE(normal(m, t).y > 0.0);  // nothing folds over
        CHECK(m.positions.size() >= last_vertices);
        CHECK(object.retopologized == (m.positions.size() != last_vertices));
        CHECK(object.deformed);  // the front moves, and the gap with it
        changes += object.retopologized;
        last_vertices = m.positions.size();
    }
    // Eight edges cut, one a frame or so; every vertex of the row split in two.
    CHECK(changes >= 4);
    CHECK_FALSE(scene.frame(31)[0].deformed);  // the front stopped one band past the end
    const Mesh torn = copy(scene.frame(30)[0].mesh);
    CHECK(torn.positions.size() == rest.positions.size() + 9);

    // The two halves share no vertex any more, and are 0.1 m apart along the line.
    std::vector<unsigned> group(torn.positions.size());
    std::iota(group.begin(), group.end(), 0u);
    auto root = [&](unsigned i) {
        while (group[i] != i) i = group[i] = group[group[i]];
        return i;
    };
    for (const auto& t : torn.triangles) {
        group[root(t.y)] = root(t.x);
        group[root(t.z)] = root(t.x);
    }
    std::size_t halves = 0;
    for (unsigned i = 0; i < group.size(); ++i) halves += root(i) == i;
    CHECK(halves == 2);
    for (std::size_t k = 0; k < 9; ++k) {
        const glm::vec3 a = torn.positions[4 + 9 * k];                  // the row's vertex in the rest numbering
        const glm::vec3 b = torn.positions[rest.positions.size() + k];  // its copy
        CHECK(a.x == b.x);
        CHECK(std::abs(a.z - b.z) == Approx(0.1).margin(1e-6));
    }
}

TEST_CASE("Scene::apply brings a World to the state of one built fresh at that frame", "[scene]")
{
    // Scene c has every kind of change: poses (falling), positions (a
    // ripple) and triangles (the tear).
    Scene scene = Scene::load(scenes + "c_torn_cloth.json");
    World world(test::context());
    auto same = [&](int f) {
        Scene fresh_scene = Scene::load(scenes + "c_torn_cloth.json");
        World fresh(test::context());
        fresh_scene.apply(f, fresh);
        INFO("frame " << f);
        REQUIRE(fresh.size() == world.size());
        for (ObjectId id = 0; id < world.size(); ++id) {
            const Mesh a = copy(world.mesh(id)), b = copy(fresh.mesh(id));
            REQUIRE(a.positions == b.positions);
            REQUIRE(a.triangles == b.triangles);
        }
        const Frame x = world.collide(test::options()), y = fresh.collide(test::options());
        CHECK(x.box_pairs == y.box_pairs);
        REQUIRE(x.collisions.size() == y.collisions.size());
        for (std::size_t k = 0; k < x.collisions.size(); ++k) {
            CHECK(x.collisions[k].a == y.collisions[k].a);
            CHECK(x.collisions[k].b == y.collisions[k].b);
            CHECK(x.collisions[k].result.pairs == y.collisions[k].result.pairs);
        }
        return x;
    };
    std::size_t colliding = 0;
    for (int f = 0; f <= 40; ++f) {
        scene.apply(f, world);
        if (f % 20 == 0) colliding += same(f).collisions.size();
    }
    CHECK(colliding > 0);
    const std::size_t torn = world.mesh(0).positions.size();
    scene.apply(12, world);  // back in time: fewer vertices again
    CHECK(world.mesh(0).positions.size() < torn);
    same(12);
    scene.apply(70, world);  // a jump forward
    same(70);
}

TEST_CASE("every bundled scene loads with the paper's counts and runs its first frames", "[scene]")
{
    const struct {
        const char* file;
        std::size_t objects;
        std::map<std::string, std::size_t> triangles;  // object name prefix -> triangles
    } expected[] = {
        {"a_bunnies.json", 12, {{"ground", 1922}, {"bunny", 3674}}},
        {"b_deforming.json", 22, {{"capsule", 360}, {"cloth", 880}, {"sphere", 720}, {"bunny", 3674}}},
        {"c_torn_cloth.json", 41, {{"cloth", 1568}, {"spike", 2100}}},
        {"d_cloth_self.json", 1, {{"cloth", 882}}},
        {"e_deep.json", 2, {{"bunny", 3674}, {"wuson", 3732}}},
    };
    for (const auto& e : expected) {
        INFO(e.file);
        Scene scene = Scene::load(scenes + e.file);
        CHECK(scene.size() == e.objects);
        CHECK(scene.frames() >= 60);
        CHECK(scene.frames() <= 100);
        CHECK_FALSE(scene.description().empty());
        std::size_t self = 0;
        for (const auto& object : scene.frame(0)) {
            const auto it = std::find_if(e.triangles.begin(), e.triangles.end(),
                                         [&](const auto& named) { return object.name.rfind(named.first, 0) == 0; });
            REQUIRE(it != e.triangles.end());
            CHECK(object.mesh.triangles.size() == it->second);
            self += object.self_collision;
        }
        CHECK(self == (std::string(e.file) == "d_cloth_self.json" ? 1u : 0u));
        World world(test::context());
        for (int f = 0; f < 3; ++f) {
            scene.apply(f, world);
            CHECK(world.collide(test::options()).stats.complete());
        }
        CHECK(world.size() == e.objects);
    }
    CHECK(Scene::load(scenes + "d_cloth_self.json").frame(0)[0].mesh.positions.size() == 22 * 22);
}

TEST_CASE("conservative mode on the bundled scenes: every colliding pair, no false positive", "[scene][accuracy]")
{
    // A few frames spread over each run; each must hold collisions, so that
    // the comparison is not empty.
    const std::map<std::string, std::vector<int>> frames = {
        {"a_bunnies.json", {20, 45, 79}},    {"b_deforming.json", {10, 50, 89}}, {"c_torn_cloth.json", {15, 40, 70}},
        {"d_cloth_self.json", {20, 40, 59}}, {"e_deep.json", {0, 30, 59}},
    };
    Options options = test::options();
    options.mode = Mode::Conservative;
    for (const char* file : bundled) {
        Scene scene = Scene::load(scenes + file);
        World world(test::context());
        for (const int f : frames.at(file)) {
            scene.apply(f, world);
            const Frame frame = world.collide(options);
            const auto objects = scene.frame(f);

            using Key = std::pair<ObjectId, ObjectId>;
            std::map<Key, std::vector<TrianglePair>> truth, found;
            for (const auto& c : frame.collisions) found[{c.a, c.b}] = c.result.pairs;
            std::vector<test::Box> boxes;
            for (const auto& o : objects) {
                test::Box b{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
                for (const auto& p : test::world_positions(o.mesh, o.pose)) {
                    b.lo = glm::min(b.lo, p);
                    b.hi = glm::max(b.hi, p);
                }
                boxes.push_back(b);
            }
            for (ObjectId i = 0; i < objects.size(); ++i) {
                if (objects[i].self_collision) {
                    auto pairs = test::exact_self_pairs(objects[i].mesh, objects[i].pose);
                    if (!pairs.empty()) truth[{i, i}] = std::move(pairs);
                }
                for (ObjectId j = i + 1; j < objects.size(); ++j) {
                    // Boxes apart: no triangle of one can meet one of the other.
                    if (glm::any(glm::lessThan(boxes[i].hi, boxes[j].lo)) ||
                        glm::any(glm::lessThan(boxes[j].hi, boxes[i].lo)))
                        continue;
                    auto pairs = test::exact_pairs(objects[i].mesh, objects[i].pose, objects[j].mesh, objects[j].pose);
                    if (!pairs.empty()) truth[{i, j}] = std::move(pairs);
                }
            }
            std::size_t true_pairs = 0;
            for (const auto& [key, pairs] : truth) true_pairs += pairs.size();
            std::printf("[scene] %-18s frame %2d: %2zu colliding object pairs, %5zu true triangle pairs, %5llu found, "
                        "%6llu PCSs, %7.1f ms\n",
                        file, f, truth.size(), true_pairs, static_cast<unsigned long long>(frame.stats.collisions),
                        static_cast<unsigned long long>(frame.stats.pcs), frame.stats.total_ms);
            INFO(file << " frame " << f);
            CHECK(frame.stats.complete());
            CHECK(true_pairs > 0);
            CHECK(found.size() == truth.size());
            for (const auto& [key, pairs] : truth) {
                INFO("objects " << objects[key.first].name << " x " << objects[key.second].name);
                REQUIRE(found.count(key) == 1);
                const test::Accuracy acc = test::accuracy(found.at(key), pairs);
                CHECK(acc.false_positives == 0);
                CHECK(acc.found == acc.truth);
            }
            for (const auto& [key, pairs] : found) {
                INFO("objects " << objects[key.first].name << " x " << objects[key.second].name);
                CHECK(truth.count(key) == 1);  // else every pair found there is a false positive
            }
        }
    }
}
