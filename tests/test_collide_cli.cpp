// collide, run as a user runs it: the output and exit status that README.md and
// docs/robustness.md ("Exit codes of collide") promise.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "abcd/detector.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/options.hpp"
#include "abcd/pose.hpp"
#include "abcd/version.hpp"
#include "abcd/volume.hpp"
#include "collide_run.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "shapes.hpp"

namespace {

using abcd::test::collide;
using abcd::test::Run;

const std::string bunny = std::string(ABCD_DATA_DIR) + "/bunny.obj";

bool one_line(const std::string& text) { return !text.empty() && text.find('\n') == text.size() - 1; }

const std::string see_help = "see collide --help\n";

// One line naming the reason; after a usage error (an argument, not a
// file's content) a second that points to --help.
bool reason_line(const std::string& text)
{
    const bool pointer = text.size() > see_help.size() && text.ends_with(see_help);
    return one_line(pointer ? text.substr(0, text.size() - see_help.size()) : text);
}

}  // namespace

TEST_CASE("collide --json prints pairs, segments and stats that match the library", "[cli]")
{
    const Run run = collide(bunny + " " + bunny + " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1 --json");
    REQUIRE(run.status == 0);
    const auto json = nlohmann::json::parse(run.out);
    const auto& pairs = json.at("pairs");
    const auto& segments = json.at("segments");
    REQUIRE(pairs.size() > 50);
    REQUIRE(segments.size() == pairs.size());
    CHECK(json.at("stats").at("collisions") == pairs.size());
    CHECK(json.at("stats").at("complete") == true);

    std::vector<abcd::TrianglePair> listed;
    for (const auto& pair : pairs) listed.push_back({pair.at(0).get<std::uint32_t>(), pair.at(1).get<std::uint32_t>()});
    CHECK(std::is_sorted(listed.begin(), listed.end()));
    CHECK(std::adjacent_find(listed.begin(), listed.end()) == listed.end());
    for (const auto& segment : segments) {
        REQUIRE(segment.size() == 2);
        REQUIRE(segment.at(0).size() == 3);
    }

    // The same query through the API gives the same pairs.
    const abcd::Mesh mesh = abcd::load_mesh(bunny);
    const abcd::Pose pose_b =
        glm::rotate(glm::translate(abcd::Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0));
    abcd::Detector detector(abcd::test::context());
    const auto result = detector.collide(mesh, abcd::Pose(1.0), mesh, pose_b);
    CHECK(result.pairs == listed);
}

TEST_CASE("collide --abuffer and --reduction: both A-buffers and both reductions give the same PCSs and pairs", "[cli]")
{
    for (const char* mode : {"fast", "conservative"}) {
        INFO(mode);
        std::vector<nlohmann::json> outs;
        for (const char* way : {"--abuffer lists --reduction compute", "--abuffer stencil --reduction feedback",
                                "--abuffer lists --reduction feedback", "--abuffer stencil --reduction compute"}) {
            const Run run = collide(bunny + " " + bunny + " --translate-b 0.3,0,0 --resolution 64 --json --mode " +
                                    mode + " " + way);
            REQUIRE(run.status == 0);
            outs.push_back(nlohmann::json::parse(run.out));
        }
        CHECK(outs[0].at("pairs").size() > 100);
        CHECK(outs[0].at("stats").at("passes") == 1);  // lists: every fragment in one pass
        CHECK(outs[1].at("stats").at("passes") > 1);   // stencil routing: a pass per 4 of the deepest pixel
        for (const auto& out : outs) {
            CHECK(out.at("pairs") == outs[0].at("pairs"));
            CHECK(out.at("stats").at("pcs") == outs[0].at("stats").at("pcs"));
            CHECK(out.at("stats").at("fragments") == outs[0].at("stats").at("fragments"));
        }
    }
}

TEST_CASE("collide without --json prints a readable summary", "[cli]")
{
    const Run run = collide(bunny + " " + bunny + " --translate-b 0.3,0,0 --resolution 64 --mode fast");
    REQUIRE(run.status == 0);
    CHECK_THAT(run.out, Catch::Contains("colliding triangle pairs") && Catch::Contains("A-buffer"));
    // Fast mode says it can miss pairs, and how to find them all.
    CHECK_THAT(run.out, Catch::Contains("--mode conservative finds every one"));
    // Conservative mode, the default, does not.
    const Run conservative = collide(bunny + " " + bunny + " --translate-b 0.3,0,0 --resolution 64");
    REQUIRE(conservative.status == 0);
    CHECK_THAT(conservative.out, Catch::Contains("colliding triangle pairs"));
    CHECK_THAT(conservative.out, !Catch::Contains("--mode conservative finds every one"));
    const Run apart = collide(bunny + " " + bunny + " --translate-b 100,0,0");
    REQUIRE(apart.status == 0);
    CHECK_THAT(apart.out, Catch::Contains("no collision"));
}

TEST_CASE("collide --axis skew: the summary says skew, --json gives axis 3 and the library's pairs", "[cli]")
{
    const std::string args = bunny + " " + bunny + " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1 --axis skew";
    const Run summary = collide(args);
    REQUIRE(summary.status == 0);
    CHECK_THAT(summary.out, Catch::Contains("along skew"));
    const Run three = collide(args + " --views 3");
    REQUIRE(three.status == 0);
    CHECK_THAT(three.out, Catch::Contains("3 views") && Catch::Contains("along skew"));
    const Run run = collide(args + " --json");
    REQUIRE(run.status == 0);
    const auto json = nlohmann::json::parse(run.out);
    CHECK(json.at("stats").at("axis") == "skew");
    std::vector<abcd::TrianglePair> listed;
    for (const auto& pair : json.at("pairs"))
        listed.push_back({pair.at(0).get<std::uint32_t>(), pair.at(1).get<std::uint32_t>()});
    const abcd::Mesh mesh = abcd::load_mesh(bunny);
    const abcd::Pose pose_b =
        glm::rotate(glm::translate(abcd::Pose(1.0), {0.4, 0.05, 0.1}), glm::radians(40.0), glm::dvec3(0, 1, 0));
    abcd::Detector detector(abcd::test::context());
    abcd::Options options;
    options.axis = abcd::Axis::Skew;
    CHECK(detector.collide(mesh, abcd::Pose(1.0), mesh, pose_b, options).pairs == listed);
}

TEST_CASE("collide --mode conservative finds at least what fast mode finds", "[cli]")
{
    const std::string args = bunny + " " + bunny + " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1 --json --mode ";
    const Run fast = collide(args + "fast");
    const Run conservative = collide(args + "conservative");
    REQUIRE(fast.status == 0);
    REQUIRE(conservative.status == 0);
    const auto f = nlohmann::json::parse(fast.out).at("pairs");
    const auto c = nlohmann::json::parse(conservative.out).at("pairs");
    CHECK(c.size() > f.size());
    for (const auto& pair : f) CHECK(std::find(c.begin(), c.end(), pair) != c.end());
}

TEST_CASE("collide --self lists pairs ia < ib of one mesh", "[cli]")
{
    // A cloth folded through itself, written as an OBJ file.
    const abcd::Mesh cloth = abcd::test::folded_cloth(22);
    const std::string path = "abcd-cli-test-cloth-" + std::to_string(getpid()) + ".obj";
    {
        std::ofstream obj(path);
        for (const auto& p : cloth.positions) obj << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
        for (const auto& t : cloth.triangles) obj << "f " << t.x + 1 << ' ' << t.y + 1 << ' ' << t.z + 1 << '\n';
    }
    const Run run = collide("--self " + path + " --mode conservative --json");
    std::remove(path.c_str());
    REQUIRE(run.status == 0);
    const auto pairs = nlohmann::json::parse(run.out).at("pairs");
    REQUIRE(pairs.size() > 20);
    for (const auto& pair : pairs) CHECK(pair.at(0).get<unsigned>() < pair.at(1).get<unsigned>());
}

namespace {

struct Refusal {
    std::string arguments, reason;
};

// Each run must exit 2 with one line on stderr naming `reason` (and
// perhaps the pointer to --help), and print nothing on stdout.
template <std::size_t N>
void check_refused(const Refusal (&cases)[N])
{
    for (const Refusal& c : cases) {
        INFO("collide " << c.arguments);
        const Run run = collide(c.arguments);
        CHECK(run.status == 2);
        CHECK(reason_line(run.err));
        CHECK_THAT(run.err, Catch::Contains(c.reason));
        CHECK(run.out.empty());
    }
}

}  // namespace

TEST_CASE("collide: bad input and usage exit 2 with a one-line reason", "[cli]")
{
    const std::string models = ABCD_TESTMODELS_DIR;
    const Refusal cases[] = {
        {"", "A is required"},
        {bunny, "B is required"},
        {"--self " + bunny + " " + bunny, "--self takes one mesh"},
        {"--self " + bunny + " --translate-b 1,0,0", "--self"},
        {"/no/such/file.obj " + bunny, "/no/such/file.obj"},
        {models + "/invalid/malformed.obj " + bunny, "malformed.obj"},
        {models + "/invalid/empty.obj " + bunny, "empty.obj"},
        {bunny + " " + bunny + " --resolution 5000", "resolution"},
        {bunny + " " + bunny + " --eps -1", "eps"},
        {bunny + " " + bunny + " --translate-b 1,2", "translate-b"},
        {bunny + " " + bunny + " --rotate-b 10,0,0,0", "axis"},
        {bunny + " " + bunny + " --mode sideways", "mode"},
        {bunny + " " + bunny + " --repeat 0", "repeat"},
        {bunny + " " + bunny + " --views 2", "views"},
        {bunny + " " + bunny + " --axis diagonal", "axis"},
        {bunny + " " + bunny + " --abuffer routed", "abuffer"},
        {bunny + " " + bunny + " --reduction fast", "reduction"},
        {bunny + " " + bunny + " --no-such-option", "no-such-option"},
        // NaN is refused, not replaced by the default; ranges in plain numbers.
        {bunny + " " + bunny + " --eps nan", "--eps: 'nan' is not a finite number"},
        {bunny + " " + bunny + " --pixel-size nan", "--pixel-size: 'nan' is not a finite number"},
        {bunny + " " + bunny + " --pixel-size 0", "--pixel-size: '0' is not above 0 and at most 1e+18"},
        {bunny + " " + bunny + " --views abc", "--views: 'abc' is not a whole number"},
        {bunny + " " + bunny + " --max-memory-mib 0", "--max-memory-mib: '0' is not from 1 to"},
        // Bad input that only the query notices is still bad input.
        {bunny + " " + bunny + " --translate-b 1e300,0,0", "abcd accepts coordinates within +-1e18"},
    };
    check_refused(cases);
    // An axis of huge components is still a direction.
    CHECK(collide(bunny + " " + bunny + " --rotate-b 40,1e300,1e300,1e300 --json").status == 0);
}

TEST_CASE("collide --version, usage errors point to --help, a mistyped option gets a suggestion", "[cli]")
{
    const Run version = collide("--version");
    CHECK(version.status == 0);
    CHECK(version.out == std::string("collide ") + ABCD_VERSION_STRING + " (abcd " + abcd::version() + ")\n");

    const Run typo = collide(bunny + " " + bunny + " --resolutoin 64");
    CHECK(typo.status == 2);
    CHECK(typo.err == "collide: unknown option '--resolutoin' (did you mean --resolution?)\n" + see_help);
    const Run far = collide(bunny + " " + bunny + " --quux");
    CHECK(far.err == "collide: unknown option '--quux'\n" + see_help);
    const Run extra = collide(bunny + " " + bunny + " " + bunny);
    CHECK_THAT(extra.err,
               Catch::StartsWith("collide: unexpected argument '" + bunny + "'") && Catch::EndsWith(see_help));
    const Run missing = collide("");
    CHECK(missing.err == "collide: A is required (or --scene FILE)\n" + see_help);
    // Bad input in a file is not a usage error: no pointer to --help.
    const Run file = collide("/no/such/file.obj " + bunny);
    CHECK(file.status == 2);
    CHECK(one_line(file.err));
}

TEST_CASE("collide --json records what produced it: version, mode, options, inputs", "[cli]")
{
    const Run run = collide(bunny + " " + bunny +
                            " --translate-b 0.4,0.05,0.1 --json --mode conservative "
                            "--pixel-size 0.05 --abuffer stencil --max-passes 7");
    REQUIRE(run.status == 0);
    const auto j = nlohmann::json::parse(run.out);
    CHECK(j.at("version") == ABCD_VERSION_STRING);
    CHECK(j.at("library_version") == abcd::version());
    CHECK(j.at("mode") == "conservative");
    const auto& o = j.at("options");
    CHECK(o.at("mode") == "conservative");
    CHECK(o.at("pixel_size") == 0.05);
    CHECK(o.at("eps").is_null());  // chosen by the library: stats says what it chose
    CHECK(j.at("stats").at("eps").get<double>() > 0.0);
    CHECK(o.at("abuffer") == "stencil");
    CHECK(o.at("max_passes") == 7);
    CHECK(o.at("resolution") == abcd::Options{}.resolution);
    REQUIRE(j.at("inputs").size() == 2);
    CHECK(j.at("inputs")[0].at("path") == bunny);
    CHECK(j.at("inputs")[1].at("triangles") == 3674);
    CHECK(j.at("pose_b").size() == 16);
    CHECK(j.at("pose_b")[3] == 0.4);  // row-major: row 0, column 3
    CHECK(j.at("self") == false);
}

TEST_CASE("collide: a flag and a --json key for every option of the tables", "[cli]")
{
    // Each table row is a flag --name ('-' for '_'), its help line the
    // row's; collide spells these itself or sets them.
    const std::set<std::string> own = {"gpu_timings", "gradient", "about_a", "about_b"};
    const Run help = collide("--help");
    REQUIRE(help.status == 0);
    const auto flag = [](std::string prefix, std::string name) {
        std::replace(name.begin(), name.end(), '_', '-');
        return "\n  --" + prefix + name + " ";
    };
    std::set<std::string> names, volume_names;
    abcd::Options::for_each_option([&](const auto& row) {
        names.insert(row.name);
        if (own.count(row.name)) return;
        INFO(row.name);
        CHECK_THAT(help.out, Catch::Contains(flag("", row.name)));
        CHECK_THAT(help.out, Catch::Contains(row.help));
    });
    abcd::VolumeOptions::for_each_option([&](const auto& row) {
        volume_names.insert(row.name);
        if (own.count(row.name)) return;
        INFO(row.name);
        CHECK_THAT(help.out, Catch::Contains(flag("volume-", row.name)));
        CHECK_THAT(help.out, Catch::Contains(std::string("--volume: ") + row.help));
    });
    CHECK_THAT(help.out, Catch::Contains("\n  --no-volume-gradient "));
    CHECK_THAT(help.out, Catch::Contains("\n  --slope-aware BOOLEAN=1 "));  // on by default: true|false
    CHECK_THAT(help.out, Catch::Contains("\n  --mode TEXT:{fast,conservative}=conservative"));
    CHECK_THAT(help.out, Catch::Contains("\n  --views INT:INT from 1 to 3:{1,3}=1"));

    const Run run = collide(bunny + " " + bunny + " --translate-b 0.4,0.05,0.1 --volume --json");
    REQUIRE(run.status == 0);
    const auto j = nlohmann::json::parse(run.out);
    std::set<std::string> keys, volume_keys;
    for (const auto& item : j.at("options").items()) keys.insert(item.key());
    for (const auto& item : j.at("volume").at("options").items()) volume_keys.insert(item.key());
    CHECK(keys == names);
    CHECK(volume_keys == volume_names);
    CHECK(j.at("options").at("gpu_timings") == true);  // collide's reports print the GPU stages' times
}

TEST_CASE("collide --first-contact gives the first pair only, --normals each pair's planes", "[cli]")
{
    const std::string args = bunny + " " + bunny + " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1 --json";
    const auto full = nlohmann::json::parse(collide(args).out);
    const auto first = nlohmann::json::parse(collide(args + " --first-contact").out);
    REQUIRE(full.at("pairs").size() > 1);
    REQUIRE(first.at("pairs").size() == 1);
    CHECK(first.at("pairs")[0] == full.at("pairs")[0]);
    CHECK(first.at("options").at("first_contact") == true);
    CHECK_FALSE(full.contains("normals"));
    const auto normals = nlohmann::json::parse(collide(args + " --normals").out);
    CHECK(normals.at("pairs") == full.at("pairs"));
    REQUIRE(normals.at("normals").size() == full.at("pairs").size());
    for (const auto& n : normals.at("normals")) {
        REQUIRE(n.size() == 2);
        for (const auto& v : n) {
            const double x = v[0], y = v[1], z = v[2];
            CHECK(std::sqrt(x * x + y * y + z * z) == Approx(1.0));
        }
    }
}

TEST_CASE("collide: warns when a mesh loads with degenerate triangles (far from the origin)", "[cli]")
{
    // The bunny (10 units across) 1e7 units away: float steps there are 1, longer than most of its edges.
    const abcd::Mesh near = abcd::load_mesh(bunny);
    const std::string far = "abcd-cli-far-bunny-" + std::to_string(getpid()) + ".obj";
    {
        std::ofstream out(far);
        out.precision(17);
        for (const glm::vec3& p : near.positions)
            out << "v " << 1e7 + p.x << " " << 1e7 + p.y << " " << 1e7 + p.z << "\n";
        for (const glm::uvec3& t : near.triangles) out << "f " << t.x + 1 << " " << t.y + 1 << " " << t.z + 1 << "\n";
    }
    const Run run = collide(far + " " + bunny);
    std::remove(far.c_str());
    CHECK(run.status == 0);
    CHECK_THAT(run.err, Catch::Contains(far + ": ") &&
                            Catch::Contains(" of 3674 triangles are degenerate (zero area)") &&
                            Catch::Contains("far from the origin"));
    CHECK(collide(bunny + " " + bunny + " --translate-b 0.4,0,0").err.empty());
}

TEST_CASE("collide: a machine without OpenGL 4.5 gets a clear error naming what it found", "[cli]")
{
    // Mesa caps the version it offers to what this variable says.
    const Run old = collide(bunny + " " + bunny, "MESA_GL_VERSION_OVERRIDE=4.1 ABCD_PLATFORM=surfaceless");
    CHECK(old.status == 1);
    CHECK(one_line(old.err));
    CHECK_THAT(old.err, Catch::Contains("OpenGL 4.5 core is required") && Catch::Contains("4.1"));
    // A bad ABCD_PLATFORM is the caller's input: 2, like every other.
    const Run wrong = collide(bunny + " " + bunny, "ABCD_PLATFORM=sideways");
    CHECK(wrong.status == 2);
    CHECK_THAT(wrong.err, Catch::Contains("ABCD_PLATFORM"));
}

TEST_CASE("collide --exit-status gates a script on whether anything collides", "[cli]")
{
    const Run touching = collide(bunny + " " + bunny + " --translate-b 0.4,0,0 --exit-status");
    CHECK(touching.status == 0);
    CHECK_THAT(touching.out, Catch::Contains("colliding"));
    const Run apart = collide(bunny + " " + bunny + " --translate-b 40,0,0 --exit-status");
    CHECK(apart.status == 3);
    CHECK(collide(bunny + " " + bunny + " --translate-b 40,0,0").status == 0);  // opt-in
    CHECK(collide("--scene x.json --exit-status").status == 2);                 // pair queries only
}

TEST_CASE("collide takes every option a --batch line takes", "[cli]")
{
    const Run run =
        collide(bunny + " " + bunny +
                " --translate-b 0.4,0,0 --json --mode fast --edge-pixels 3 --pixel-budget 4096 --slope-aware false");
    REQUIRE(run.status == 0);
    const auto options = nlohmann::json::parse(run.out)["options"];
    CHECK(options["edge_pixels"] == 3.0);
    CHECK(options["pixel_budget"] == 4096);
    CHECK(options["slope_aware"] == false);
    CHECK(collide(bunny + " " + bunny + " --pixel-budget 100").status == 2);
}

TEST_CASE("collide --pose-a, --pose-b, --scale-a and --scale-b pose both meshes as the library does", "[cli]")
{
    const abcd::Mesh& mesh = abcd::test::mesh(bunny);
    const abcd::Pose pose_a = abcd::translation({0.1, -0.2, 0.3}) * abcd::rotation(30.0, {1, 0, 0});
    const abcd::Pose pose_b = abcd::translation({0.4, 0.05, 0.1}) * abcd::rotation(40.0, {0, 1, 0});
    abcd::Pose scale_a(1.0), scale_b(1.0);
    scale_a[0][0] = scale_a[1][1] = scale_a[2][2] = 1.5;
    scale_b[0][0] = 0.8, scale_b[1][1] = 1.0, scale_b[2][2] = 1.2;
    const auto rows = [](const abcd::Pose& p) {
        std::string text;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) {
                char number[32];
                std::snprintf(number, sizeof number, "%.17g", p[c][r]);
                if (!text.empty()) text += ',';
                text += number;
            }
        return text;
    };
    const Run run = collide(bunny + " " + bunny + " --json --pose-a " + rows(pose_a) + " --scale-a 1.5 --pose-b " +
                            rows(pose_b) + " --scale-b 0.8,1,1.2");
    REQUIRE(run.status == 0);
    const auto out = nlohmann::json::parse(run.out);
    const abcd::Result expected =
        abcd::Detector(abcd::test::context()).collide(mesh, pose_a * scale_a, mesh, pose_b * scale_b, abcd::Options{});
    REQUIRE(!expected.pairs.empty());
    REQUIRE(out["pairs"].size() == expected.pairs.size());
    for (std::size_t k = 0; k < expected.pairs.size(); ++k) {
        CHECK(out["pairs"][k][0] == expected.pairs[k].a);
        CHECK(out["pairs"][k][1] == expected.pairs[k].b);
    }
    const abcd::Pose composed = pose_a * scale_a;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) CHECK(out["pose_a"][4 * r + c].get<double>() == composed[c][r]);
    // --pose-b is B's whole pose; --self is posed by -a.
    CHECK(collide(bunny + " " + bunny + " --pose-b " + rows(pose_b) + " --rotate-b 10,0,1,0").status == 2);
    CHECK(collide(bunny + " --self --scale-b 2").status == 2);
    CHECK(collide(bunny + " --self --json --scale-a 2").status == 0);
    CHECK(collide(bunny + " " + bunny + " --scale-a 0").status == 2);
    CHECK(collide(bunny + " " + bunny + " --scale-a -1,1,1").status == 2);
    CHECK(collide(bunny + " " + bunny + " --pose-a 1,2,3").status == 2);
    const Run projective = collide(bunny + " " + bunny + " --pose-a 1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1");
    CHECK(projective.status == 2);
    CHECK_THAT(projective.err, Catch::Contains("not affine"));
    CHECK(collide("--scene x.json --pose-a " + rows(pose_a)).status == 2);
}

TEST_CASE("collide --scene prints a table of the scene's frames, or one JSON object a frame", "[cli][scene]")
{
    const std::string scenes = std::string(ABCD_DATA_DIR) + "/scenes/";
    const Run table = collide("--scene " + scenes + "d_cloth_self.json --frames 4");
    REQUIRE(table.status == 0);
    CHECK_THAT(table.out, Catch::Contains("renderer: ") && Catch::Contains("| frame |   PCSs | collisions |"));
    std::istringstream lines(table.out);
    std::vector<int> rows;
    const std::regex row(R"(^\| +([0-9]+) \|.*)");
    std::smatch match;
    for (std::string line; std::getline(lines, line);)
        if (std::regex_match(line, match, row)) rows.push_back(std::stoi(match[1]));
    CHECK(rows == std::vector<int>{0, 1, 2, 3});

    // Scene e collides from its first frame: one object pair, its triangle pairs counted.
    const Run json = collide("--scene " + scenes + "e_deep.json --frames 3 --json --mode conservative");
    REQUIRE(json.status == 0);
    std::istringstream objects(json.out);
    int frame = 0;
    for (std::string line; std::getline(objects, line); ++frame) {
        INFO(line);
        const auto j = nlohmann::json::parse(line);
        CHECK(j.at("frame") == frame);
        CHECK(j.at("time").get<double>() == Approx(frame / 30.0));
        CHECK(j.at("pcs").get<std::uint64_t>() >= j.at("collisions").get<std::uint64_t>());
        CHECK(j.at("collisions").get<std::uint64_t>() > 400);
        REQUIRE(j.at("object_pairs").size() == 1);
        CHECK(j.at("object_pairs")[0].at("names") == nlohmann::json({"bunny", "wuson"}));
        CHECK(j.at("object_pairs")[0].at("collisions") == j.at("collisions"));
        CHECK(j.at("gpu_ms").get<double>() ==
              Approx(j.at("stats").at("gpu_surface_ms").get<double>() + j.at("stats").at("gpu_pcs_ms").get<double>()));
        CHECK(j.at("stats").at("complete") == true);
        CHECK_FALSE(j.at("stats").at("renderer").get<std::string>().empty());
        // Each line says what produced it.
        CHECK(j.at("run").at("version") == ABCD_VERSION_STRING);
        CHECK(j.at("run").at("mode") == "conservative");
        CHECK(j.at("run").at("options").at("views") == 1);
        CHECK(j.at("run").at("scene").at("path") == scenes + "e_deep.json");
        CHECK(j.at("run").at("scene").at("objects") == 2);
    }
    CHECK(frame == 3);

    // The header names the option that sets the cells: here the pixel size.
    const Run sized = collide("--scene " + scenes + "e_deep.json --frames 1 --pixel-size 0.01");
    REQUIRE(sized.status == 0);
    CHECK_THAT(sized.out, Catch::Contains("options: mode conservative, pixel size 0.01, eps"));
    CHECK_THAT(sized.out, !Catch::Contains("resolution 128"));
}

TEST_CASE("collide --scene: bad scene files and usage exit 2 with a one-line reason", "[cli][scene]")
{
    const std::string scenes = std::string(ABCD_DATA_DIR) + "/scenes/";
    const std::string bad = "abcd-cli-test-scene-" + std::to_string(getpid()) + ".json";
    std::ofstream(bad) << "{\"objects\": [{\"shape\": {\"type\": \"cube\"}}]}";
    const Refusal cases[] = {
        {"--scene /no/such/scene.json", "/no/such/scene.json"},
        {"--scene " + bad, "unknown shape 'cube'"},
        {"--scene " + scenes + "d_cloth_self.json --frames 0", "frames"},
        {"--scene " + scenes + "d_cloth_self.json " + bunny, "--scene takes no mesh files"},
        {"--scene " + scenes + "d_cloth_self.json --self", "--self"},
        {"--scene " + scenes + "d_cloth_self.json --translate-b 1,0,0", "--translate-b"},
        {"--scene " + scenes + "d_cloth_self.json --repeat 3", "--repeat"},
        {"--scene " + scenes + "d_cloth_self.json --resolution 5000", "resolution"},
        {bunny + " " + bunny + " --frames 3", "--frames needs --scene"},
    };
    check_refused(cases);
    std::remove(bad.c_str());
}
