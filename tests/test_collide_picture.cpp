// collide --picture, --picture-dir and --export, read back as a user would:
// the PNG with libpng, the mesh file with assimp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <png.h>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "abcd/picture.hpp"
#include "collide_run.hpp"
#include "shaded_pixels.hpp"

namespace {

namespace palette = abcd::palette;

using abcd::test::Run;
using abcd::test::scratch;

Run run_collide(const std::string& arguments) { return abcd::test::collide(arguments); }

const std::string bunny = std::string(ABCD_DATA_DIR) + "/bunny.obj";
const std::string quick_start = bunny + " " + bunny + " --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1";

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

Image read_png(const std::string& path)
{
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&image, path.c_str()) != 0);
    image.format = PNG_FORMAT_RGB;
    Image out;
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    out.rgb.resize(PNG_IMAGE_SIZE(image));
    REQUIRE(png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr) != 0);
    return out;
}

std::size_t pixels_of(const Image& image, const glm::vec3& colour)
{
    return abcd::test::shaded_pixels(image.rgb, 3, colour);
}

std::size_t segment_pixels(const Image& image)
{
    std::size_t count = 0;
    for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3)
        if (image.rgb[i] <= 20 && image.rgb[i + 1] <= 20 && image.rgb[i + 2] <= 20) ++count;
    return count;
}

bool close_to(const aiColor4D& c, const glm::vec3& want)
{
    return std::abs(c.r - want.r) < 0.005f && std::abs(c.g - want.g) < 0.005f && std::abs(c.b - want.b) < 0.005f;
}

}  // namespace

TEST_CASE("collide --picture draws both meshes, their colliding triangles and the segments", "[cli][picture]")
{
    const std::string png = scratch(".png");
    const Run run = run_collide(quick_start + " --picture " + png + " --picture-size 320,240 --json");
    REQUIRE(run.status == 0);
    REQUIRE(nlohmann::json::parse(run.out).at("pairs").size() > 50);
    CHECK(run.err.find("wrote " + png + " (320x240, --picture-view ") != std::string::npos);
    const Image image = read_png(png);
    std::remove(png.c_str());
    REQUIRE(image.width == 320);
    REQUIRE(image.height == 240);
    CHECK(pixels_of(image, palette::kBaseA) > 500);
    CHECK(pixels_of(image, palette::kBaseB) > 500);
    CHECK(pixels_of(image, palette::kHighlightA) > 100);
    CHECK(pixels_of(image, palette::kHighlightB) > 100);
    CHECK(segment_pixels(image) > 100);
    CHECK(pixels_of(image, palette::kBackground) > 0);
}

TEST_CASE("collide --picture of meshes far apart highlights nothing", "[cli][picture]")
{
    const std::string png = scratch(".png");
    const Run run = run_collide(bunny + " " + bunny + " --translate-b 20,0,0 --picture " + png +
                                " --picture-size 400,200 --picture-view 0,10");
    REQUIRE(run.status == 0);
    CHECK(run.err.find("(400x200, --picture-view 0,10)") != std::string::npos);
    const Image image = read_png(png);
    std::remove(png.c_str());
    REQUIRE(image.width == 400);
    REQUIRE(image.height == 200);
    CHECK(pixels_of(image, palette::kBaseA) > 100);
    CHECK(pixels_of(image, palette::kBaseB) > 100);
    CHECK(pixels_of(image, palette::kHighlightA) == 0);
    CHECK(pixels_of(image, palette::kHighlightB) == 0);
    CHECK(segment_pixels(image) == 0);
}

TEST_CASE("collide --volume --picture shades each vertex by the volume's gradient", "[cli][picture][volume]")
{
    const std::string png = scratch(".png");
    const Run run = run_collide(quick_start + " --volume --picture " + png + " --picture-size 320,240");
    REQUIRE(run.status == 0);
    const Image image = read_png(png);
    REQUIRE(image.width == 320);
    CHECK(pixels_of(image, palette::kBaseA) > 500);
    CHECK(pixels_of(image, palette::kBaseB) > 500);
    CHECK(segment_pixels(image) == 0);  // the volume's picture has no segments
    std::size_t towards_a = 0;          // shaded from A's grey-blue towards its red
    for (std::size_t p = 0; p + 2 < image.rgb.size(); p += 3) towards_a += image.rgb[p] > image.rgb[p + 1] + 30 ? 1 : 0;
    CHECK(towards_a > 50);
    // Without the gradient, the pairs' picture.
    const Run bare =
        run_collide(quick_start + " --volume --no-volume-gradient --picture " + png + " --picture-size 320,240");
    REQUIRE(bare.status == 0);
    const Image pairs = read_png(png);
    std::remove(png.c_str());
    CHECK(segment_pixels(pairs) > 100);
    CHECK(pixels_of(pairs, palette::kHighlightA) > 100);
}

TEST_CASE("collide --export writes both meshes with a colour a face, and assimp reads them back", "[cli][picture]")
{
    const std::string ply = scratch(".ply");
    const Run run = run_collide(quick_start + " --export " + ply + " --json");
    REQUIRE(run.status == 0);
    std::set<unsigned> hit_a, hit_b;
    const auto json = nlohmann::json::parse(run.out);
    for (const auto& p : json.at("pairs")) {
        hit_a.insert(p[0].get<unsigned>());
        hit_b.insert(p[1].get<unsigned>());
    }
    REQUIRE(!hit_a.empty());
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(ply, 0);
    REQUIRE(scene != nullptr);
    std::size_t faces = 0, base_a = 0, base_b = 0, high_a = 0, high_b = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* mesh = scene->mMeshes[m];
        REQUIRE(mesh->HasVertexColors(0));
        for (unsigned f = 0; f < mesh->mNumFaces; ++f, ++faces) {
            const aiFace& face = mesh->mFaces[f];
            REQUIRE(face.mNumIndices == 3);
            const aiColor4D c = mesh->mColors[0][face.mIndices[0]];
            for (unsigned k = 1; k < 3; ++k) CHECK(close_to(mesh->mColors[0][face.mIndices[k]], {c.r, c.g, c.b}));
            // A's faces first, in its order, then B's.
            const bool of_a = close_to(c, palette::kBaseA) || close_to(c, palette::kHighlightA);
            CHECK(of_a == (faces < 3674));
            base_a += close_to(c, palette::kBaseA);
            base_b += close_to(c, palette::kBaseB);
            high_a += close_to(c, palette::kHighlightA);
            high_b += close_to(c, palette::kHighlightB);
        }
    }
    std::remove(ply.c_str());
    CHECK(faces == 2 * 3674);
    CHECK(high_a == hit_a.size());
    CHECK(high_b == hit_b.size());
    CHECK(base_a == 3674 - hit_a.size());
    CHECK(base_b == 3674 - hit_b.size());
}

TEST_CASE("collide --scene --picture-dir writes a picture a frame", "[cli][picture]")
{
    const std::string dir = scratch("-frames");
    const Run run = run_collide("--scene " + std::string(ABCD_DATA_DIR) +
                                "/scenes/a_bunnies.json --frames 2 --picture-dir " + dir + " --picture-size 160,120");
    REQUIRE(run.status == 0);
    for (const char* name : {"frame_00000.png", "frame_00001.png"}) {
        const Image image = read_png(dir + "/" + name);
        CHECK(image.width == 160);
        CHECK(image.height == 120);
        CHECK(pixels_of(image, palette::kBaseA) > 0);
    }
    CHECK(!std::filesystem::exists(dir + "/frame_00002.png"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("collide --batch --picture-dir writes a picture a query and names it in the query's line", "[cli][picture]")
{
    const std::string dir = scratch("-queries"), batch = scratch(".jsonl");
    const std::string bunny = std::string(ABCD_DATA_DIR) + "/bunny.obj";
    std::ofstream(batch) << "{\"a\": \"" << bunny << "\", \"b\": \"" << bunny
                         << "\", \"pose_b\": [1,0,0,0.4, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n"
                         << "{\"a\": \"" << bunny << "\", \"b\": \"" << bunny
                         << "\", \"pose_b\": [1,0,0,40, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n"
                         << "{\"a\": \"" << bunny << "\", \"self\": true}\n";
    const Run run = run_collide("--batch " + batch + " --picture-dir " + dir + " --picture-size 160,120");
    REQUIRE(run.status == 0);
    std::istringstream lines(run.out);
    std::vector<nlohmann::json> out;
    for (std::string line; std::getline(lines, line);) out.push_back(nlohmann::json::parse(line));
    REQUIRE(out.size() == 3);
    for (int q = 0; q < 3; ++q) {
        char name[32];
        std::snprintf(name, sizeof name, "/query_%05d.png", q);
        CHECK(out[q]["picture"] == dir + name);
        const Image image = read_png(dir + name);
        CHECK(image.width == 160);
        CHECK(image.height == 120);
        CHECK(pixels_of(image, palette::kBaseA) > 0);
        // Only the touching pair highlights B's triangles.
        CHECK((pixels_of(image, palette::kHighlightB) > 0) == (q == 0));
    }
    std::filesystem::remove_all(dir);
    std::filesystem::remove(batch);
    CHECK(run_collide("--batch " + batch + " --picture x.png").status == 2);
}

TEST_CASE("collide's picture and export options refuse bad paths and values", "[cli][picture]")
{
    const auto refused = [](const std::string& arguments, const std::string& reason) {
        const Run run = run_collide(arguments);
        INFO(arguments << "\n" << run.err);
        CHECK(run.status == 2);
        CHECK(run.err.find(reason) != std::string::npos);
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') <= 2);  // the reason, perhaps "see collide --help"
    };
    refused(quick_start + " --picture /nonexistent-dir/out.png", "cannot write picture '/nonexistent-dir/out.png'");
    refused(quick_start + " --export /nonexistent-dir/out.ply", "cannot write '/nonexistent-dir/out.ply'");
    refused(quick_start + " --export out.nosuchformat", "assimp writes no format of extension '.nosuchformat'");
    refused(quick_start + " --picture out.png --picture-size 10,10", "from 16 to 8192");
    refused(quick_start + " --picture out.png --picture-view 0,95", "elevation");
    refused(quick_start + " --picture-dir somewhere", "--picture-dir needs --scene or --batch");
    refused(quick_start + " --picture-size 100,100", "--picture-size needs --picture FILE");
    refused(quick_start + " --picture-view 10,10", "--picture-view needs --picture FILE");
    refused("--scene " + std::string(ABCD_DATA_DIR) + "/scenes/a_bunnies.json --picture out.png",
            "--scene takes --picture-dir DIR, not --picture");
    refused("--scene " + std::string(ABCD_DATA_DIR) + "/scenes/a_bunnies.json --picture-dir /proc/no/such",
            "--picture-dir '/proc/no/such'");
}
