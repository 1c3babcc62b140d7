// Tests of abcd::load_mesh (face order, welding, polygons, malformed files)
// and abcd::validate. Files are compared with independent parsers written
// here, not with assimp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

using Tri = std::array<glm::vec3, 3>;

const fs::path kData = ABCD_DATA_DIR;
const fs::path kModels = ABCD_TESTMODELS_DIR;

// A directory of its own under the system's temp directory, removed at the end.
class TempDir {
public:
    TempDir()
    {
        std::random_device rd;
        path_ = fs::temp_directory_path() / ("abcd-test-mesh-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    fs::path write(const std::string& name, const std::string& text) const
    {
        const fs::path p = path_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }

private:
    fs::path path_;
};

Tri triangle(const abcd::Mesh& m, std::size_t i)
{
    const glm::uvec3 t = m.triangles.at(i);
    return {m.positions.at(t.x), m.positions.at(t.y), m.positions.at(t.z)};
}

// Text files give a number with about 7 digits; assimp's parser and strtof may
// round it differently in the last place.
bool near(const glm::vec3& a, const glm::vec3& b, float rel = 1e-6f)
{
    for (int k = 0; k < 3; ++k) {
        if (std::fabs(a[k] - b[k]) > rel * std::max(1.0f, std::fabs(b[k]))) return false;
    }
    return true;
}

bool same_corners(const Tri& a, const Tri& b) { return near(a[0], b[0]) && near(a[1], b[1]) && near(a[2], b[2]); }

double area(const Tri& t)
{
    const glm::dvec3 a(t[0]), b(t[1]), c(t[2]);
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

float to_float(const std::string& s)
{
    char* end = nullptr;
    const float v = std::strtof(s.c_str(), &end);
    REQUIRE(end != s.c_str());
    return v;
}

// An OBJ reader for 'v' and 'f' lines: every face as its list of positions.
struct ObjFile {
    std::vector<glm::vec3> vertices;
    std::vector<std::string> vertex_text;  // "x y z" as written
    std::vector<std::vector<int>> faces;   // 0-based indices into vertices
};

ObjFile parse_obj(const fs::path& path)
{
    ObjFile obj;
    std::ifstream in(path);
    REQUIRE(in);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "v") {
            std::string x, y, z;
            ls >> x >> y >> z;
            obj.vertices.emplace_back(to_float(x), to_float(y), to_float(z));
            obj.vertex_text.push_back(x + " " + y + " " + z);
        } else if (tag == "f") {
            std::vector<int> face;
            std::string corner;
            while (ls >> corner) {
                const int i = std::stoi(corner.substr(0, corner.find('/')));
                face.push_back(i > 0 ? i - 1 : int(obj.vertices.size()) + i);
            }
            obj.faces.push_back(face);
        }
    }
    return obj;
}

// An ASCII STL reader: the 'vertex' lines, three to a facet, every solid in turn.
std::vector<Tri> parse_ascii_stl(const fs::path& path)
{
    std::ifstream in(path);
    REQUIRE(in);
    std::vector<glm::vec3> corners;
    std::string word;
    while (in >> word) {
        if (word == "vertex") {
            std::string x, y, z;
            in >> x >> y >> z;
            corners.emplace_back(to_float(x), to_float(y), to_float(z));
        }
    }
    REQUIRE(corners.size() % 3 == 0);
    std::vector<Tri> tris;
    for (std::size_t i = 0; i < corners.size(); i += 3) tris.push_back({corners[i], corners[i + 1], corners[i + 2]});
    return tris;
}

abcd::Mesh make_mesh(std::vector<glm::vec3> positions, std::vector<glm::uvec3> triangles)
{
    abcd::Mesh m;
    m.positions = std::move(positions);
    m.triangles = std::move(triangles);
    return m;
}

}  // namespace

// --- (a) face order ----------------------------------------------------------

TEST_CASE("load_mesh keeps the face order and corner order of an OBJ file", "[mesh]")
{
    const fs::path path = kData / "bunny.obj";
    const ObjFile obj = parse_obj(path);
    REQUIRE(obj.faces.size() == 3674);

    abcd::LoadReport report;
    const abcd::Mesh mesh = abcd::load_mesh(path, &report);
    REQUIRE(mesh.triangles.size() == 3674);
    CHECK(report.meshes == 1);
    CHECK(report.polygons_split == 0);
    CHECK(report.points_and_lines == 0);

    std::size_t mismatches = 0, first_mismatch = 0;
    for (std::size_t i = 0; i < obj.faces.size(); ++i) {
        REQUIRE(obj.faces[i].size() == 3);
        const Tri want = {obj.vertices.at(std::size_t(obj.faces[i][0])), obj.vertices.at(std::size_t(obj.faces[i][1])),
                          obj.vertices.at(std::size_t(obj.faces[i][2]))};
        if (!same_corners(triangle(mesh, i), want)) {
            if (mismatches++ == 0) first_mismatch = i;
        }
    }
    INFO("first mismatching triangle: " << first_mismatch);
    CHECK(mismatches == 0);

    // Welded: one position per distinct vertex the faces use, so that
    // neighbouring triangles share indices.
    std::set<std::string> used;
    for (const auto& f : obj.faces) {
        for (int i : f) used.insert(obj.vertex_text.at(std::size_t(i)));
    }
    CHECK(mesh.positions.size() == used.size());
    REQUIRE_NOTHROW(abcd::validate(mesh, "bunny"));
}

// --- (b) assimp-testmodels -----------------------------------------------------

TEST_CASE("assimp test models load with plausible counts", "[mesh]")
{
    REQUIRE(fs::is_directory(kModels));

    SECTION("the same model as OFF, PLY, STL and OBJ gives the same welded mesh size")
    {
        // OFF/Wuson.off declares 3205 vertices and 3732 triangles; the binary
        // STL stores 3 vertices per facet, 11196 in all.
        std::vector<std::size_t> vertex_counts;
        for (const char* name : {"OFF/Wuson.off", "PLY/Wuson.ply", "STL/Wuson.stl", "OBJ/WusonOBJ.obj"}) {
            INFO(name);
            abcd::LoadReport report;
            const abcd::Mesh mesh = abcd::load_mesh(kModels / name, &report);
            CHECK(mesh.triangles.size() == 3732);
            CHECK(report.meshes == 1);
            CHECK(report.polygons_split == 0);
            CHECK(mesh.positions.size() < 3205);
            CHECK(mesh.positions.size() > 1000);
            vertex_counts.push_back(mesh.positions.size());
        }
        CHECK(std::adjacent_find(vertex_counts.begin(), vertex_counts.end(), std::not_equal_to<>()) ==
              vertex_counts.end());
    }

    SECTION("an STL file is welded")
    {
        const abcd::Mesh mesh = abcd::load_mesh(kModels / "STL/Spider_binary.stl");
        CHECK(mesh.triangles.size() == 1368);
        // Unindexed, 3 * 1368 = 4104 vertices; a closed surface has about half
        // as many vertices as triangles.
        CHECK(mesh.positions.size() < mesh.triangles.size());
        CHECK(mesh.positions.size() > 100);
    }

    SECTION("an ASCII STL keeps its facet order, and matches its binary twin")
    {
        const std::vector<Tri> facets = parse_ascii_stl(kModels / "STL/Spider_ascii.stl");
        REQUIRE(facets.size() == 1368);
        const abcd::Mesh ascii = abcd::load_mesh(kModels / "STL/Spider_ascii.stl");
        const abcd::Mesh binary = abcd::load_mesh(kModels / "STL/Spider_binary.stl");
        REQUIRE(ascii.triangles.size() == facets.size());
        REQUIRE(binary.triangles.size() == facets.size());
        std::size_t bad_ascii = 0, bad_binary = 0;
        for (std::size_t i = 0; i < facets.size(); ++i) {
            if (!same_corners(triangle(ascii, i), facets[i])) ++bad_ascii;
            const Tri b = triangle(binary, i);
            for (int k = 0; k < 3; ++k) {
                if (!near(b[std::size_t(k)], facets[i][std::size_t(k)], 1e-5f)) {
                    ++bad_binary;
                    break;
                }
            }
        }
        CHECK(bad_ascii == 0);
        CHECK(bad_binary == 0);
        CHECK(ascii.positions.size() == binary.positions.size());
    }

    SECTION("several solids are concatenated in file order")
    {
        const fs::path path = kModels / "STL/triangle_with_two_solids.stl";
        const std::vector<Tri> facets = parse_ascii_stl(path);
        REQUIRE(facets.size() == 2);
        abcd::LoadReport report;
        const abcd::Mesh mesh = abcd::load_mesh(path, &report);
        CHECK(report.meshes == 2);
        REQUIRE(mesh.triangles.size() == 2);
        CHECK(same_corners(triangle(mesh, 0), facets[0]));
        CHECK(same_corners(triangle(mesh, 1), facets[1]));
    }

    SECTION("an OBJ file of several objects")
    {
        // The spider of the STL files, in 19 objects.
        abcd::LoadReport report, stl_report;
        const abcd::Mesh mesh = abcd::load_mesh(kModels / "OBJ/spider.obj", &report);
        const abcd::Mesh stl = abcd::load_mesh(kModels / "STL/Spider_binary.stl", &stl_report);
        CHECK(report.meshes == 19);
        CHECK(mesh.triangles.size() == stl.triangles.size());
        CHECK(mesh.positions.size() == stl.positions.size());
        CHECK(report.degenerate_triangles > 0);
        CHECK(report.degenerate_triangles == stl_report.degenerate_triangles);
    }

    SECTION("files of points or lines only hold no triangles")
    {
        for (const char* name : {"OBJ/testpoints.obj", "OBJ/testline.obj", "PLY/points.ply"}) {
            INFO(name);
            CHECK_THROWS_AS(abcd::load_mesh(kModels / name), abcd::Error);
        }
        CHECK_THROWS_WITH(abcd::load_mesh(kModels / "OBJ/testline.obj"),
                          Contains("no triangles") && Contains("testline.obj"));
    }
}

// --- (c) malformed files -------------------------------------------------------

TEST_CASE("every file in models/invalid either loads a valid mesh or throws abcd::Error", "[mesh]")
{
    const fs::path dir = kModels / "invalid";
    REQUIRE(fs::is_directory(dir));
    std::set<std::string> threw, loaded;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        INFO(name);
        try {
            const abcd::Mesh mesh = abcd::load_mesh(entry.path());
            CHECK_NOTHROW(abcd::validate(mesh, name));
            loaded.insert(name);
        } catch (const abcd::Error& e) {
            CHECK(std::string(e.what()).find(name) != std::string::npos);  // the message names the file
            threw.insert(name);
        } catch (const std::exception& e) {
            FAIL("not an abcd::Error: " << e.what());
        }
    }
    CHECK(threw.size() + loaded.size() >= 15);
    // The empty files, the out-of-range indices, the file without a mesh, and
    // the header that claims 353535235358 vertices (see mesh_io.cpp: assimp
    // would allocate 16 GB for it) must all be refused.
    for (const char* name :
         {"empty.3ds", "empty.ase", "empty.lwo", "empty.md5mesh", "empty.obj", "empty.off", "empty.ply", "empty.raw",
          "empty.smd", "empty.x", "emptyIrrMesh.xml", "malformed.obj", "OutOfMemory.off"}) {
        INFO(name);
        CHECK(threw.count(name) == 1);
    }
    CHECK_THROWS_WITH(abcd::load_mesh(dir / "OutOfMemory.off"), Contains("OFF header declares 353535235358"));
}

TEST_CASE("load_mesh refuses missing files, directories and dropped faces", "[mesh]")
{
    TempDir tmp;
    CHECK_THROWS_WITH(abcd::load_mesh("/nonexistent/abcd/x.obj"),
                      Contains("/nonexistent/abcd/x.obj") && Contains("no such file"));
    CHECK_THROWS_AS(abcd::load_mesh(fs::temp_directory_path()), abcd::Error);
    CHECK_THROWS_AS(abcd::load_mesh(tmp.write("garbage.xyz", "this is not a mesh\n")), abcd::Error);

    // assimp's OFF reader skips a face of more than 9 corners: refused, not dropped.
    std::string off = "OFF\n10 2 0\n";
    for (int i = 0; i < 10; ++i) {
        off += std::to_string(std::cos(i * 0.628)) + " " + std::to_string(std::sin(i * 0.628)) + " 0\n";
    }
    off += "10 0 1 2 3 4 5 6 7 8 9\n3 0 1 2\n";
    CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("decagon.off", off)), Contains("declares 2 faces"));

    // An index past the vertices (assimp's PLY reader keeps it).
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 9\n";
    CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("bad_index.ply", ply)), Contains("index 9"));

    CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")),
                      Contains("nan.obj") && Contains("NaN"));
}

// --- (d) polygons, degenerate triangles, points and lines ----------------------

TEST_CASE("polygons are split in place and counted", "[mesh]")
{
    TempDir tmp;

    SECTION("a quad between two triangles (OBJ)")
    {
        const fs::path path = tmp.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
                                                    "f 1 2 5\nf 1 2 3 4\nf 1 5 4\n");
        const ObjFile obj = parse_obj(path);
        abcd::LoadReport report;
        const abcd::Mesh mesh = abcd::load_mesh(path, &report);
        CHECK(report.polygons_split == 1);
        REQUIRE(mesh.triangles.size() == 4);
        const auto& v = obj.vertices;
        CHECK(same_corners(triangle(mesh, 0), {v[0], v[1], v[4]}));
        CHECK(same_corners(triangle(mesh, 3), {v[0], v[4], v[3]}));
        // Triangles 1 and 2 are the quad: its corners only, its area.
        for (std::size_t i : {1, 2}) {
            for (const glm::vec3& p : triangle(mesh, i)) CHECK(p.z == 0.0f);
        }
        CHECK(area(triangle(mesh, 1)) + area(triangle(mesh, 2)) == Approx(1.0));
        CHECK(mesh.positions.size() == 5);
    }

    SECTION("a triangle after a quad keeps its corner order (indexed OFF)")
    {
        // assimp's triangulation rotates a triangle whose first corner is the
        // fan corner of the polygon before it (0 4 3 would become 3 0 4).
        const fs::path path = tmp.write("quad.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n"
                                                    "4 0 1 2 3\n3 0 4 3\n3 0 1 4\n");
        abcd::LoadReport report;
        const abcd::Mesh mesh = abcd::load_mesh(path, &report);
        CHECK(report.polygons_split == 1);
        REQUIRE(mesh.triangles.size() == 4);
        const glm::vec3 v0(0, 0, 0), v1(1, 0, 0), v3(0, 1, 0), v4(0, 0, 1);
        CHECK(triangle(mesh, 2) == Tri{v0, v4, v3});
        CHECK(triangle(mesh, 3) == Tri{v0, v1, v4});
        CHECK(area(triangle(mesh, 0)) + area(triangle(mesh, 1)) == Approx(1.0));
    }

    SECTION("a concave polygon is cut into its area, not fanned")
    {
        const fs::path path = kModels / "OBJ/concave_polygon.obj";
        const ObjFile obj = parse_obj(path);
        REQUIRE(obj.faces.size() == 1);
        const std::vector<int>& poly = obj.faces[0];
        REQUIRE(poly.size() == 66);
        // The polygon lies in the plane x = -1.146: its area by the shoelace formula.
        double shoelace = 0;
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const glm::vec3& a = obj.vertices.at(std::size_t(poly[i]));
            const glm::vec3& b = obj.vertices.at(std::size_t(poly[(i + 1) % poly.size()]));
            REQUIRE(a.x == obj.vertices[0].x);
            shoelace += double(a.y) * b.z - double(b.y) * a.z;
        }
        shoelace = std::fabs(shoelace) / 2;

        abcd::LoadReport report;
        const abcd::Mesh mesh = abcd::load_mesh(path, &report);
        CHECK(report.polygons_split == 1);
        REQUIRE(mesh.triangles.size() == 64);
        double sum = 0;
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i) sum += area(triangle(mesh, i));
        CHECK(sum == Approx(shoelace).epsilon(1e-5));
    }

    SECTION("a polygon assimp fails to cut still gives k - 2 triangles in place")
    {
        // Not simple (repeated corners): assimp 5.2 finds no ear after three
        // triangles and silently keeps only those; load_mesh fans it instead.
        const fs::path path = tmp.write("nonsimple.off", "OFF\n7 2 0\n2 3 0\n0 3 0\n0 3 0\n2 2 0\n0 0 0\n"
                                                         "1 0 0\n0 0 0\n7 0 1 2 3 4 5 6\n3 0 3 5\n");
        abcd::LoadReport report;
        const abcd::Mesh mesh = abcd::load_mesh(path, &report);
        CHECK(report.polygons_split == 1);
        REQUIRE(mesh.triangles.size() == 6);
        CHECK(triangle(mesh, 5) == Tri{glm::vec3(2, 3, 0), glm::vec3(2, 2, 0), glm::vec3(1, 0, 0)});
    }
}

TEST_CASE("degenerate triangles keep their index and are counted", "[mesh]")
{
    TempDir tmp;
    const fs::path path = tmp.write("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                                                      "f 1 2 3\nf 1 2 4\nf 1 1 3\nf 2 3 1\n");
    abcd::LoadReport report;
    const abcd::Mesh mesh = abcd::load_mesh(path, &report);
    REQUIRE(mesh.triangles.size() == 4);
    CHECK(report.degenerate_triangles == 2);
    CHECK(triangle(mesh, 1) == Tri{glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(2, 0, 0)});  // collinear
    CHECK(mesh.triangles[2].x == mesh.triangles[2].y);                                            // repeated corner
    CHECK(triangle(mesh, 3) == Tri{glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 0)});

    // Only degenerate triangles: nothing to collide with.
    CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")),
                      Contains("flat.obj") && Contains("degenerate"));
}

TEST_CASE("what assimp misreads without an error is refused with the file and line", "[mesh]")
{
    TempDir tmp;
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

    SECTION("OBJ: a number of more than 20 integer digits (assimp reads 0), out of range, not a number")
    {
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("digits.obj", "v 0 0 0\nv 123456789012345678901 0 0\n"
                                                                  "v 0 1 0\nf 1 2 3\n")),
                          Contains("digits.obj") && Contains("line 2") && Contains("assimp reads it as 0"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("far.obj", "v 0 0 0\nv 1 0 0\nv 0 2e18 0\nf 1 2 3\n")),
                          Contains("far.obj") && Contains("line 3") && Contains("outside +-1e18"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("w.obj", "v 0 0 0\nv 1 0 0\nv 0 1e18 0 0.5\nf 1 2 3\n")),
                          Contains("line 3") && Contains("outside +-1e18"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("hex.obj", "v 0 0 0\nv 0x10 0 0\nv 0 1 0\nf 1 2 3\n")),
                          Contains("line 2") && Contains("'0x10' is 16 but assimp reads it as 0"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n")),
                          Contains("line 3") && Contains("infinite"));
        // Long but exact numbers, comments, colours and w load as assimp reads them.
        const abcd::Mesh mesh = abcd::load_mesh(
            tmp.write("fine.obj", "# v 1e30 0 0\nv 0.000000000000000000001 0 0 # a comment\n"
                                  "v 1000000000000000000 0 0 1e1\nv 0 1.2345678901234567890123 0 0.5 0.5 0.5\n"
                                  "vn 0 0 1e30\nf 1 2 3\n"));
        REQUIRE(mesh.positions.size() == 3);
        CHECK(mesh.positions[1].x == 1e17f);
    }

    SECTION("ASCII PLY: a face that declares more corners than its line gives, a missing line")
    {
        const std::string header = "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
                                   "property float y\nproperty float z\nelement face 2\n"
                                   "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("corners.ply", header + "3 0 1 2\n255 0 1 2\n")),
                          Contains("corners.ply") && Contains("line 15") &&
                              Contains("face 1 declares 255 vertex_indices but gives 3"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("short.ply", header + "3 0 1 2\n")),
                          Contains("short.ply") && Contains("declares 2 face elements but the file ends after 1"));
        CHECK(abcd::load_mesh(tmp.write("good.ply", header + "3 0 1 2\n\n3 2 1 0\n")).triangles.size() == 2);
    }

    SECTION("OFF: a negative index (assimp reads vertex 0), one past the vertices, a missing corner")
    {
        const std::string header = "OFF\n# four corners\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("negative.off", header + "3 0 1 2\n3 0 -5 3\n")),
                          Contains("negative.off") && Contains("line 9") && Contains("'-5'") &&
                              Contains("negative index as vertex 0"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("past.off", header + "3 0 1 4\n3 0 1 3\n")),
                          Contains("line 8") && Contains("face index 4 is past the 4 vertices"));
        CHECK_THROWS_WITH(abcd::load_mesh(tmp.write("missing.off", header + "3 0 1 2\n3 0 1\n")),
                          Contains("line 9") && Contains("declares 3 corners but gives 2"));
        CHECK(abcd::load_mesh(tmp.write("good.off", header + "3 0 1 2\n3 0 1 3 0.5 0.5 0.5\n")).triangles.size() == 2);
    }

    SECTION("far from the origin, float storage makes triangles degenerate, and the report says how many")
    {
        // The bunny (10 units across) 1e7 units away: float steps there are 1, longer than most of its edges.
        const abcd::Mesh bunny = abcd::load_mesh(std::string(ABCD_DATA_DIR) + "/bunny.obj");
        std::ostringstream far;
        far.precision(17);
        for (const glm::vec3& p : bunny.positions)
            far << "v " << 1e7 + p.x << " " << 1e7 + p.y << " " << 1e7 + p.z << "\n";
        for (const glm::uvec3& t : bunny.triangles) far << "f " << t.x + 1 << " " << t.y + 1 << " " << t.z + 1 << "\n";
        abcd::LoadReport report;
        const abcd::Mesh moved = abcd::load_mesh(tmp.write("far_bunny.obj", far.str()), &report);
        CHECK(moved.triangles.size() == bunny.triangles.size());
        CHECK(report.degenerate_triangles > bunny.triangles.size() / 2);
        CHECK(report.degenerate_triangles < bunny.triangles.size());
    }
}

TEST_CASE("points and lines are counted, not kept", "[mesh]")
{
    TempDir tmp;
    const fs::path path = tmp.write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\n"
                                                 "p 4\nl 1 4\nf 1 2 3\nl 2 4 3\n");
    abcd::LoadReport report;
    const abcd::Mesh mesh = abcd::load_mesh(path, &report);
    REQUIRE(mesh.triangles.size() == 1);
    CHECK(report.points_and_lines == 4);  // one point, three line segments
    CHECK(mesh.positions.size() == 3);    // the point's vertex is not among them
}

TEST_CASE("welding merges +0 and -0 and identical positions only", "[mesh]")
{
    TempDir tmp;
    const fs::path path = tmp.write("zeros.obj", "v 0 0 0\nv -0 -0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\n"
                                                 "v 1 0 0.0000001\nf 1 3 4\nf 2 5 3\nf 2 6 5\n");
    const abcd::Mesh mesh = abcd::load_mesh(path);
    REQUIRE(mesh.triangles.size() == 3);
    CHECK(mesh.positions.size() == 5);  // -0 joins 0; 1 0 1e-7 stays apart from 1 0 0
    CHECK(mesh.triangles[0].x == mesh.triangles[1].x);
    CHECK(mesh.triangles[0].y == mesh.triangles[1].z);
    CHECK(mesh.triangles[2].y != mesh.triangles[0].y);
}

TEST_CASE("node transforms of a scene graph are applied (Collada)", "[mesh]")
{
    TempDir tmp;
    // Node a translates by (10, 0, 0), its child b scales by 2 and holds the
    // geometry; node c instances it again, and only the first instance counts.
    const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g"><mesh>
      <source id="pos"><float_array id="pos-a" count="12">0 0 0 1 0 0 0 1 0 0 0 1</float_array>
        <technique_common><accessor source="#pos-a" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="2"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2 0 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="s">
      <node id="a"><translate>10 0 0</translate>
        <node id="b"><scale>2 2 2</scale><instance_geometry url="#g"/></node>
      </node>
      <node id="c"><translate>0 0 -5</translate><instance_geometry url="#g"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
    const abcd::Mesh mesh = abcd::load_mesh(tmp.write("scene.dae", dae));
    REQUIRE(mesh.triangles.size() == 2);
    // Z_UP is kept (no rotation to Y-up): the file's axes.
    CHECK(triangle(mesh, 0) == Tri{glm::vec3(10, 0, 0), glm::vec3(12, 0, 0), glm::vec3(10, 2, 0)});
    CHECK(triangle(mesh, 1) == Tri{glm::vec3(10, 0, 0), glm::vec3(10, 2, 0), glm::vec3(10, 0, 2)});
}

// --- (e) validate ----------------------------------------------------------------

TEST_CASE("validate accepts good meshes and names the mesh and the element otherwise", "[mesh]")
{
    const std::vector<glm::vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();

    SECTION("a good mesh, degenerate triangles among good ones included")
    {
        CHECK_NOTHROW(abcd::validate(make_mesh(square, {{0, 1, 2}, {0, 2, 3}}), "square"));
        CHECK_NOTHROW(abcd::validate(make_mesh(square, {{0, 0, 1}, {0, 1, 2}}), "square"));
    }
    SECTION("NaN")
    {
        auto p = square;
        p[2].y = nan;
        CHECK_THROWS_WITH(abcd::validate(make_mesh(p, {{0, 1, 3}}), "my mesh"),
                          Contains("my mesh") && Contains("position 2") && Contains("NaN"));
    }
    SECTION("infinity")
    {
        auto p = square;
        p[3].z = -inf;
        CHECK_THROWS_WITH(abcd::validate(make_mesh(p, {{0, 1, 2}}), "b.stl"),
                          Contains("'b.stl'") && Contains("position 3") && Contains("infinite"));
    }
    SECTION("an index out of range: the first offending triangle")
    {
        CHECK_THROWS_WITH(abcd::validate(make_mesh(square, {{0, 1, 2}, {0, 900, 3}, {4, 0, 1}}), "a.obj"),
                          Contains("mesh 'a.obj': triangle 1 has index 900 but there are 4 vertices"));
    }
    SECTION("no triangles")
    {
        CHECK_THROWS_WITH(abcd::validate(make_mesh(square, {}), "empty"),
                          Contains("'empty'") && Contains("no triangles"));
        CHECK_THROWS_WITH(abcd::validate(abcd::MeshView{}, "nothing"), Contains("'nothing'"));
    }
    SECTION("every triangle degenerate")
    {
        const std::vector<glm::vec3> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
        CHECK_THROWS_WITH(abcd::validate(make_mesh(line, {{0, 1, 2}, {1, 2, 3}, {0, 0, 3}}), "stick"),
                          Contains("'stick'") && Contains("degenerate"));
        // Nearly collinear is not degenerate.
        const std::vector<glm::vec3> thin = {{0, 0, 0}, {1, 0, 0}, {2, 1e-6f, 0}};
        CHECK_NOTHROW(abcd::validate(make_mesh(thin, {{0, 1, 2}}), "thin"));
    }
}
