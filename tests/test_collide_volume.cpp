// collide --volume, run as a user runs it: the intersection volume, its
// bracket and (--json) its gradient, in a pair's output and in --batch lines
// (docs/volume.md, "From the command line"), and the refusal of an open mesh.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "abcd/detector.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/pose.hpp"
#include "abcd/shapes.hpp"
#include "collide_run.hpp"
#include "exact_volume.hpp"
#include "gl_fixture.hpp"
#include "shapes.hpp"

namespace {

using abcd::test::collide;
using abcd::test::Run;

const std::string bunny = std::string(ABCD_DATA_DIR) + "/bunny.obj";
// The bunny against a copy turned and moved into it, as the pair query's tests pose it.
const std::string moved = " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1";

abcd::Pose moved_pose()
{
    return glm::rotate(glm::translate(abcd::Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0));
}

// An OBJ file of its own, removed at the end of the test.
struct ObjFile {
    std::string path = abcd::test::scratch(".obj");
    explicit ObjFile(const abcd::Mesh& mesh)
    {
        std::ofstream obj(path);
        for (const auto& p : mesh.positions) obj << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
        for (const auto& t : mesh.triangles) obj << "f " << t.x + 1 << ' ' << t.y + 1 << ' ' << t.z + 1 << '\n';
    }
    ~ObjFile() { std::remove(path.c_str()); }
};

glm::dvec3 vec(const nlohmann::json& v)
{
    return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}

}  // namespace

TEST_CASE("collide --volume: the bunny against a moved bunny, a bracket that holds the exact volume", "[cli][volume]")
{
    const Run run = collide(bunny + " " + bunny + moved + " --volume");
    REQUIRE(run.status == 0);
    CHECK(run.err.empty());
    // The pair query's summary still comes first.
    CHECK(run.out.find("colliding triangle pairs") != std::string::npos);
    const std::regex line(R"(intersection volume ([0-9.e+-]+), bracket \[([0-9.e+-]+), ([0-9.e+-]+)\] \(relative )"
                          R"(width ([0-9.e+-]+)%\))");
    std::smatch m;
    REQUIRE(std::regex_search(run.out, m, line));
    const double volume = std::stod(m[1]), lower = std::stod(m[2]), upper = std::stod(m[3]), width = std::stod(m[4]);
    const abcd::Mesh mesh = abcd::load_mesh(bunny);
    const double exact = bench::exact_intersection_volume(mesh, abcd::Pose(1.0), mesh, moved_pose());
    INFO("exact " << exact << ", printed " << volume << " in [" << lower << ", " << upper << "]");
    REQUIRE(exact > 0.0);
    // Printed to 6 digits: the bracket, rounded outward by that, holds both.
    const double digits = 1e-5 * upper;
    CHECK(lower - digits <= exact);
    CHECK(exact <= upper + digits);
    CHECK(lower - digits <= volume);
    CHECK(volume <= upper + digits);
    CHECK(lower > 0.0);
    CHECK(std::abs(width / 100.0 - (upper - lower) / volume) < 1e-2 * width / 100.0 + 1e-4);
    CHECK(std::regex_search(run.out, std::regex(R"(volume: resolution 128, 3 views, 1 round)")));
    CHECK(
        std::regex_search(run.out, std::regex(R"(volume time: setup [0-9.]+ ms, GPU [0-9.]+ ms, gradient [0-9.]+ ms, )"
                                              R"(total [0-9.]+ ms)")));
}

TEST_CASE("collide --volume --json: the library's volume, a gradient a vertex, wrenches from it", "[cli][volume]")
{
    const Run run = collide(bunny + " " + bunny + moved + " --volume --volume-resolution 64 --json");
    REQUIRE(run.status == 0);
    const auto json = nlohmann::json::parse(run.out);
    CHECK(json.at("pairs").size() > 50);  // the pair query's fields are still there
    const auto& v = json.at("volume");
    const double volume = v.at("volume"), lower = v.at("lower"), upper = v.at("upper");
    CHECK(lower <= volume);
    CHECK(volume <= upper);
    CHECK(v.at("relative_width").get<double>() == Approx((upper - lower) / volume));
    CHECK(v.at("options").at("resolution") == 64);
    CHECK(v.at("options").at("gradient") == true);
    CHECK(v.at("options").at("about_a").is_null());
    CHECK(v.at("stats").at("resolution") == 64);
    CHECK(v.at("stats").at("views") == 3);
    CHECK(v.at("stats").at("fragments").get<std::uint64_t>() > 0);
    CHECK(v.at("stats").at("boundary_samples").get<std::uint64_t>() > 0);
    CHECK(v.at("stats").at("precision_met") == true);
    REQUIRE(v.at("roi").is_object());
    CHECK(vec(v.at("roi").at("min")).x < vec(v.at("roi").at("max")).x);

    // The same query through the API: the same volume and bracket, and the
    // gradients at every vertex, in the mesh's order.
    const abcd::Mesh mesh = abcd::load_mesh(bunny);
    abcd::Detector detector(abcd::test::context());
    abcd::VolumeOptions options;
    options.resolution = 64;
    const abcd::VolumeResult direct = detector.intersection_volume(mesh, abcd::Pose(1.0), mesh, moved_pose(), options);
    CHECK(volume == Approx(direct.volume).epsilon(1e-12));
    CHECK(lower == Approx(direct.lower).epsilon(1e-12));
    CHECK(upper == Approx(direct.upper).epsilon(1e-12));
    for (const char* key : {"gradient_a", "gradient_b"}) {
        INFO(key);
        const auto& gradient = v.at(key);
        REQUIRE(gradient.size() == mesh.positions.size());
        for (const auto& g : gradient) REQUIRE(g.size() == 3);
    }
    CHECK(vec(v.at("gradient_b").at(7)).x == Approx(direct.gradient_b[7].x).epsilon(1e-9).margin(1e-12));

    // The force is minus the sum of the gradients (volume.hpp's Wrench).
    for (const char* side : {"a", "b"}) {
        INFO(side);
        glm::dvec3 sum(0.0);
        for (const auto& g : v.at(std::string("gradient_") + side)) sum += vec(g);
        const glm::dvec3 force = vec(v.at(std::string("wrench_") + side).at("force"));
        REQUIRE(glm::length(sum) > 0.0);
        CHECK(glm::length(force + sum) < 1e-6 * glm::length(sum));
        CHECK(v.at(std::string("wrench_") + side).at("torque").size() == 3);
    }
}

TEST_CASE("collide --volume --no-volume-gradient: the bracket alone; far apart: a volume of 0", "[cli][volume]")
{
    const Run bare = collide(bunny + " " + bunny + moved + " --volume --no-volume-gradient --json");
    REQUIRE(bare.status == 0);
    const auto v = nlohmann::json::parse(bare.out).at("volume");
    CHECK(v.at("gradient_a").empty());
    CHECK(v.at("gradient_b").empty());
    CHECK(v.at("options").at("gradient") == false);
    CHECK(v.at("upper").get<double>() > 0.0);

    const Run apart = collide(bunny + " " + bunny + " --translate-b 30,0,0 --volume");
    REQUIRE(apart.status == 0);
    CHECK(apart.out.find("intersection volume 0: the bounding boxes do not overlap") != std::string::npos);
    const Run apart_json = collide(bunny + " " + bunny + " --translate-b 30,0,0 --volume --json");
    REQUIRE(apart_json.status == 0);
    const auto none = nlohmann::json::parse(apart_json.out).at("volume");
    CHECK(none.at("upper") == 0.0);
    CHECK(none.at("roi").is_null());
}

TEST_CASE("collide --volume-precision raises the resolution until the bracket is that narrow", "[cli][volume]")
{
    const Run run =
        collide(bunny + " " + bunny + moved + " --volume --volume-resolution 16 --volume-precision 0.2 --json");
    REQUIRE(run.status == 0);
    const auto v = nlohmann::json::parse(run.out).at("volume");
    INFO(v.at("stats").dump());
    CHECK(v.at("stats").at("rounds").get<int>() > 1);
    CHECK(v.at("stats").at("resolution").get<int>() > 16);
    CHECK(v.at("stats").at("precision_met") == true);
    CHECK(v.at("relative_width").get<double>() <= 0.2);
}

TEST_CASE("collide --volume refuses an open mesh with the library's message, naming a boundary edge", "[cli][volume]")
{
    abcd::Mesh open = abcd::test::box_mesh({0, 0, 0}, {1, 1, 1});
    open.triangles.pop_back();
    const ObjFile open_obj(open), box_obj(abcd::test::box_mesh({0.5f, 0.5f, 0.5f}, {1.5f, 1.5f, 1.5f}));
    // The pair query takes an open mesh; the volume does not.
    REQUIRE(collide(open_obj.path + " " + box_obj.path).status == 0);
    const Run run = collide(open_obj.path + " " + box_obj.path + " --volume");
    CHECK(run.status == 2);
    CHECK(run.out.empty());  // nothing of the pair query's report either
    INFO(run.err);
    CHECK(run.err.starts_with("collide: "));
    CHECK(run.err.find("mesh 'a'") != std::string::npos);
    CHECK(run.err.find("3 boundary edges in one triangle only") != std::string::npos);
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    // As B, and in --json: the same refusal.
    const Run as_b = collide(box_obj.path + " " + open_obj.path + " --volume --json");
    CHECK(as_b.status == 2);
    CHECK(as_b.out.empty());
    CHECK(as_b.err.find("mesh 'b'") != std::string::npos);
    CHECK(as_b.err.find("boundary edges") != std::string::npos);
}

TEST_CASE("collide --volume: options it does not fit are usage errors", "[cli][volume]")
{
    for (const auto& [arguments, reason] : std::vector<std::pair<std::string, std::string>>{
             {bunny + " " + bunny + " --volume-resolution 64", "--volume-resolution needs --volume"},
             {bunny + " " + bunny + " --no-volume-gradient", "--no-volume-gradient needs --volume"},
             {"--self " + bunny + " --volume", "--volume needs two meshes A and B, not --self"},
             {bunny + " " + bunny + " --volume --volume-resolution 4", "is not from 8 to 4096"},
             {bunny + " " + bunny + " --volume --volume-resolution 256 --volume-max-resolution 128",
              "max_resolution=128 is outside 256..4096"},
         }) {
        INFO("collide " << arguments);
        const Run run = collide(arguments);
        CHECK(run.status == 2);
        CHECK(run.err.find(reason) != std::string::npos);
        INFO(run.err);
    }
    // --volume-resolution alone past the default bound raises the bound with it.
    const Run high =
        collide(bunny + " " + bunny + moved + " --volume --volume-resolution 1200 --no-volume-gradient --json");
    REQUIRE(high.status == 0);
    CHECK(nlohmann::json::parse(high.out).at("volume").at("options").at("max_resolution") == 1200);
}

TEST_CASE("collide --batch: a line's \"volume\" asks for the volume, and the record's options feed back",
          "[cli][batch][volume]")
{
    const std::string b_moved = "\"a\": \"" + bunny + "\", \"b\": \"" + bunny +
                                "\", \"pose_b\": {\"rotate\": [40, 0, 1, 0], \"translate\": [0.4, 0.05, 0.1]}";
    const std::string file = abcd::test::scratch(".jsonl");
    {
        std::ofstream out(file);
        out << "{" << b_moved << "}\n"
            << "{" << b_moved << ", \"volume\": true}\n"
            << "{" << b_moved << ", \"volume\": {\"resolution\": 32, \"gradient\": false}}\n"
            << "{" << b_moved << ", \"volume\": {\"resolutoin\": 32}}\n"
            << "{\"a\": \"" << bunny << "\", \"self\": true, \"volume\": true}\n";
    }
    const Run run = collide("--batch " + file);
    CHECK(run.status == 2);  // the bad lines
    std::vector<nlohmann::json> lines;
    std::istringstream in(run.out);
    for (std::string text; std::getline(in, text);) lines.push_back(nlohmann::json::parse(text));
    REQUIRE(lines.size() == 5);
    CHECK_FALSE(lines[0].contains("volume"));
    REQUIRE(lines[1].contains("volume"));
    CHECK(lines[1].at("pairs").size() > 50);
    CHECK(lines[1].at("volume").at("stats").at("resolution") == 128);
    CHECK(lines[1].at("volume").at("gradient_a").size() == abcd::load_mesh(bunny).positions.size());
    CHECK(lines[2].at("volume").at("stats").at("resolution") == 32);
    CHECK(lines[2].at("volume").at("gradient_a").empty());
    CHECK(lines[3].at("error").get<std::string>().find("unknown key 'resolutoin' in volume") != std::string::npos);
    CHECK(lines[4].at("error").get<std::string>().find("\"volume\" needs two") != std::string::npos);

    // --volume makes it every line's default, with the --volume-* options;
    // a record's "volume"."options" fed back runs the same query.
    {
        std::ofstream out(file);
        out << "{" << b_moved << "}\n"
            << "{" << b_moved << ", \"volume\": false}\n"
            << "{" << b_moved << ", \"volume\": " << lines[2].at("volume").at("options").dump() << "}\n";
    }
    const Run defaults = collide("--batch " + file + " --volume --volume-resolution 48");
    std::remove(file.c_str());
    REQUIRE(defaults.status == 0);
    std::vector<nlohmann::json> again;
    std::istringstream in2(defaults.out);
    for (std::string text; std::getline(in2, text);) again.push_back(nlohmann::json::parse(text));
    REQUIRE(again.size() == 3);
    CHECK(again[0].at("volume").at("stats").at("resolution") == 48);
    CHECK_FALSE(again[1].contains("volume"));
    CHECK(again[2].at("volume").at("volume") == lines[2].at("volume").at("volume"));
    CHECK(again[2].at("volume").at("upper") == lines[2].at("volume").at("upper"));
}

TEST_CASE("collide --scene --volume: each frame's colliding pairs' volumes, brackets that hold the exact ones",
          "[cli][scene][volume]")
{
    // Two default spheres (720 triangles, closed), centres 0.5 apart and
    // parting at 1 m/s: 0.5, 0.6 and 0.7 apart at frames 0 to 2.
    const std::string scene = abcd::test::scratch(".json");
    std::ofstream(scene) << R"({"name": "spheres", "frames": 3, "dt": 0.1, "objects": [
        {"name": "left", "shape": {"type": "sphere"}, "position": [0, 0, 0]},
        {"name": "right", "shape": {"type": "sphere"}, "position": [0.5, 0, 0],
         "motion": {"type": "linear", "velocity": [1, 0, 0]}}]})";
    const Run json = collide("--scene " + scene + " --volume --volume-resolution 64 --json");
    const Run table = collide("--scene " + scene + " --volume");
    std::remove(scene.c_str());
    REQUIRE(json.status == 0);
    const abcd::Mesh sphere = abcd::uv_sphere({});
    std::istringstream lines(json.out);
    int frames = 0;
    double previous = INFINITY;
    for (std::string text; std::getline(lines, text); ++frames) {
        const auto frame = nlohmann::json::parse(text);
        INFO("frame " << frames);
        REQUIRE(frame.at("object_pairs").size() == 1);
        const auto& v = frame.at("object_pairs").at(0).at("volume");
        const double exact = bench::exact_intersection_volume(sphere, abcd::Pose(1.0), sphere,
                                                              abcd::translation({0.5 + 0.1 * frames, 0.0, 0.0}));
        CHECK(v.at("lower").get<double>() <= exact);
        CHECK(exact <= v.at("upper").get<double>());
        CHECK(v.at("stats").at("resolution") == 64);
        CHECK(v.at("gradient_b").size() == sphere.positions.size());
        CHECK(exact < previous);  // parting: less each frame
        previous = exact;
        CHECK(frame.at("run").at("volume_options").at("resolution") == 64);
    }
    CHECK(frames == 3);
    REQUIRE(table.status == 0);
    CHECK(table.out.find("| volume ms |") != std::string::npos);
    CHECK(table.out.find("volume: resolution 128, gradient, summed over") != std::string::npos);

    // A scene with an open object among the colliding ones (the ground) is
    // refused at the first frame where it collides, naming the object.
    const Run open = collide("--scene " + std::string(ABCD_DATA_DIR) + "/scenes/a_bunnies.json --frames 10 --volume");
    CHECK(open.status == 2);
    CHECK(open.err.find("frame 6: mesh 'object 0' is not a closed") != std::string::npos);
    CHECK(open.err.find("boundary edges") != std::string::npos);
}
