// collide --batch (docs/batch.md): many queries in one process give what
// separate collide --json runs give, a bad line is named and skipped, and a
// mesh named by many lines is read once.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "abcd/mesh.hpp"
#include "collide_run.hpp"
#include "shapes.hpp"

namespace {

using abcd::test::Run;

// Standard input (for --batch -) before the environment here.
Run collide(const std::string& arguments, const std::string& input = "/dev/null", const std::string& environment = "")
{
    return abcd::test::collide(arguments, environment, input);
}

std::vector<nlohmann::json> json_lines(const std::string& text)
{
    std::vector<nlohmann::json> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
}

const std::string bunny = std::string(ABCD_DATA_DIR) + "/bunny.obj";

// A folder of its own for a batch file and the meshes it names relatively.
struct Folder {
    std::filesystem::path path;
    Folder() : path(std::filesystem::temp_directory_path() / ("abcd-batch-test-" + std::to_string(getpid())))
    {
        std::filesystem::create_directories(path);
    }
    ~Folder() { std::filesystem::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const
    {
        std::ofstream(path / name) << text;
        return (path / name).string();
    }
};

}  // namespace

TEST_CASE("collide --batch: each line gives the pairs of a separate collide --json run", "[cli][batch]")
{
    const Folder folder;
    // A self-intersecting cloth, named relatively: the batch file's folder is where it is looked for.
    const abcd::Mesh cloth = abcd::test::folded_cloth(22);
    {
        std::ofstream obj(folder.path / "cloth.obj");
        for (const auto& p : cloth.positions) obj << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
        for (const auto& t : cloth.triangles) obj << "f " << t.x + 1 << ' ' << t.y + 1 << ' ' << t.z + 1 << '\n';
    }
    const std::string cloth_path = (folder.path / "cloth.obj").string();
    const std::string batch = folder.write(
        "queries.jsonl", "# line 1: a comment; line 3 is blank\n"
                         "{\"a\": \"" +
                             bunny + "\", \"b\": \"" + bunny +
                             "\", \"pose_b\": {\"rotate\": [40, 0, 1, 0], \"translate\": [0.4, 0.05, 0.1]}}\n"
                             "\n"
                             "{\"a\": \"cloth.obj\", \"self\": true, \"options\": {\"mode\": \"conservative\"}}\n"
                             "{\"a\": \"" +
                             bunny + "\", \"b\": \"" + bunny +
                             "\", \"pose_b\": {\"translate\": [30, 0, 0]}}\n"
                             "{\"a\": \"" +
                             bunny + "\", \"b\": \"" + bunny +
                             "\", \"pose_b\": [1, 0, 0, 0.3, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "
                             "\"options\": {\"resolution\": 64, \"axis\": \"x\", \"eps\": null}}\n");
    // The same queries, a process each.
    const std::vector<std::string> separate = {
        bunny + " " + bunny + " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1",
        "--self " + cloth_path + " --mode conservative",
        bunny + " " + bunny + " --translate-b 30,0,0",
        bunny + " " + bunny + " --translate-b 0.3,0,0 --resolution 64 --axis x",
    };
    const Run run = collide("--batch " + batch);
    REQUIRE(run.status == 0);
    CHECK(run.err.empty());
    const auto lines = json_lines(run.out);
    REQUIRE(lines.size() == separate.size());
    const std::vector<int> line_numbers = {2, 4, 5, 6};
    for (std::size_t q = 0; q < lines.size(); ++q) {
        INFO("query " << q << ": collide " << separate[q]);
        const Run alone = collide(separate[q] + " --json");
        REQUIRE(alone.status == 0);
        const auto expected = nlohmann::json::parse(alone.out);
        const auto& got = lines[q];
        CHECK(got.at("query") == q);
        CHECK(got.at("line") == line_numbers[q]);
        CHECK(got.at("pairs") == expected.at("pairs"));
        CHECK(got.at("pose_b") == expected.at("pose_b"));  // the same matrix, bit for bit
        CHECK(got.at("options") == expected.at("options"));
        CHECK(got.at("self") == expected.at("self"));
        CHECK(got.at("stats").at("collisions") == expected.at("stats").at("collisions"));
    }
    // Pairs there are, where there should be: the comparisons above compare something.
    CHECK(lines[0].at("pairs").size() > 50);
    CHECK(lines[1].at("pairs").size() > 20);
    CHECK(lines[2].at("pairs").empty());
    CHECK(lines[3].at("pairs").size() > 10);
    CHECK(lines[1].at("inputs")[0].at("path") == cloth_path);
    CHECK(lines[1].at("inputs").size() == 1);
    CHECK(lines[3].at("options").at("resolution") == 64);

    // The bunny is read by the first line only; the cloth by its own.
    using Loads = std::vector<bool>;
    const auto loads = [&](std::size_t q) {
        Loads out;
        for (const auto& input : lines[q].at("inputs")) out.push_back(input.at("loaded").get<bool>());
        return out;
    };
    CHECK(loads(0) == Loads{true, false});
    CHECK(loads(1) == Loads{true});
    CHECK(loads(2) == Loads{false, false});
    CHECK(loads(3) == Loads{false, false});
}

TEST_CASE("collide --batch: the command line's options are each line's defaults", "[cli][batch]")
{
    const Folder folder;
    const std::string pair =
        "{\"a\": \"" + bunny + "\", \"b\": \"" + bunny + "\", \"pose_b\": {\"translate\": [0.4, 0, 0]}";
    const std::string batch =
        folder.write("defaults.jsonl", pair + "}\n" + pair + ", \"options\": {\"resolution\": 32}}\n");
    const Run run = collide("--batch " + batch + " --mode conservative --resolution 48");
    REQUIRE(run.status == 0);
    const auto lines = json_lines(run.out);
    REQUIRE(lines.size() == 2);
    CHECK(lines[0].at("options").at("resolution") == 48);
    CHECK(lines[1].at("options").at("resolution") == 32);
    for (const auto& line : lines) CHECK(line.at("options").at("mode") == "conservative");

    // Standard input: the same queries, paths absolute.
    const Run piped = collide("--batch - --mode conservative --resolution 48", batch);
    REQUIRE(piped.status == 0);
    const auto again = json_lines(piped.out);
    REQUIRE(again.size() == 2);
    for (std::size_t q = 0; q < 2; ++q) CHECK(again[q].at("pairs") == lines[q].at("pairs"));
}

TEST_CASE("collide --batch: a bad line is named with its line number and the others still run", "[cli][batch]")
{
    const Folder folder;
    const std::string good =
        "{\"a\": \"" + bunny + "\", \"b\": \"" + bunny + "\", \"pose_b\": {\"translate\": [0.4, 0, 0]}}";
    const std::string batch = folder.write("bad.jsonl",
                                           good +
                                               "\n"
                                               "{\"a\": \"" +
                                               bunny +
                                               "\", \"b\": \n"  // 2: not JSON
                                               "{\"a\": \"" +
                                               bunny + "\", \"b\": \"" + bunny +
                                               "\", \"pose_c\": [1]}\n"  // 3: a mistyped key
                                               "{\"a\": \"missing.obj\", \"b\": \"" +
                                               bunny +
                                               "\"}\n"  // 4: no such file
                                               "{\"a\": \"" +
                                               bunny + "\", \"b\": \"" + bunny +
                                               "\", \"options\": {\"resolution\": 5000}}\n"  // 5
                                               "{\"a\": \"" +
                                               bunny + "\", \"b\": \"" + bunny +
                                               "\", \"options\": {\"resolutoin\": 64}}\n"  // 6
                                               "{\"a\": \"" +
                                               bunny + "\", \"b\": \"" + bunny +
                                               "\", \"pose_b\": {\"rotate\": [40, 0, 0, 0]}}\n"  // 7
                                               "{\"a\": \"" +
                                               bunny + "\", \"self\": true, \"b\": \"" + bunny + "\"}\n"  // 8
                                               + good + "\n");
    const Run run = collide("--batch " + batch);
    CHECK(run.status == 2);
    const auto lines = json_lines(run.out);
    REQUIRE(lines.size() == 9);
    for (std::size_t q = 0; q < lines.size(); ++q) {
        CHECK(lines[q].at("query") == q);
        CHECK(lines[q].at("line") == q + 1);
    }
    const std::vector<std::string> reasons = {"not JSON",
                                              "unknown key 'pose_c'",
                                              "missing.obj': no such file",
                                              "resolution=5000",
                                              "unknown key 'resolutoin' in options",
                                              "pose_b.rotate: the axis is zero",
                                              "takes one mesh"};
    for (std::size_t k = 0; k < reasons.size(); ++k) {
        const auto& line = lines[k + 1];
        INFO("line " << k + 2);
        REQUIRE(line.contains("error"));
        CHECK_THAT(line.at("error").get<std::string>(), Catch::Contains(reasons[k]));
        CHECK_FALSE(line.contains("pairs"));
        CHECK_THAT(run.err, Catch::Contains(batch + ":" + std::to_string(k + 2) + ": " +
                                            line.at("error").get<std::string>() + "\n"));
    }
    CHECK_FALSE(lines[0].contains("error"));
    CHECK_FALSE(lines[8].contains("error"));
    CHECK(lines[0].at("pairs").size() > 10);
    CHECK(lines[8].at("pairs") == lines[0].at("pairs"));
}

TEST_CASE("collide --batch: refuses what a batch does not take, and a file it cannot read", "[cli][batch]")
{
    for (const std::string& extra : {bunny, std::string("--self"), std::string("--translate-b 1,0,0"),
                                     std::string("--repeat 3"), std::string("--scene x.json")}) {
        const Run run = collide("--batch - " + extra);
        INFO(extra);
        CHECK(run.status == 2);
        CHECK_THAT(run.err, Catch::Contains("--batch takes no"));
        CHECK(run.out.empty());
    }
    const Run missing = collide("--batch /no/such/batch.jsonl");
    CHECK(missing.status == 2);
    CHECK_THAT(missing.err, Catch::Contains("/no/such/batch.jsonl"));
    CHECK(missing.out.empty());
}

TEST_CASE("collide --batch: a machine without OpenGL 4.5 exits 1 before any line", "[cli][batch]")
{
    const Folder folder;
    const std::string batch = folder.write("gl.jsonl", "{\"a\": \"" + bunny + "\", \"b\": \"" + bunny + "\"}\n");
    // Mesa caps the version it offers to what this variable says.
    const Run old = collide("--batch " + batch, "/dev/null", "MESA_GL_VERSION_OVERRIDE=4.1 ABCD_PLATFORM=surfaceless");
    CHECK(old.status == 1);
    CHECK_THAT(old.err, Catch::Contains("OpenGL 4.5 core is required"));
    CHECK(old.out.empty());
    CHECK(collide("--batch " + batch).status == 0);
}
