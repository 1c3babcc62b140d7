// The library's drawing: abcd::draw and write_png (pictures rendered on the
// query's context) and debug_draw (lines and triangles for the caller's
// renderer), on the bundled bunny pair and a bundled scene.
#include <catch2/catch.hpp>

#include <epoxy/gl.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <vector>

#include <glm/geometric.hpp>

#include "abcd/debug_draw.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/picture.hpp"
#include "abcd/scene.hpp"
#include "abcd/shapes.hpp"
#include "abcd/volume.hpp"
#include "abcd/world.hpp"
#include "gl_fixture.hpp"
#include "poses.hpp"
#include "shaded_pixels.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

// The quick start's pair: the bunny against a turned, moved copy.
struct BunnyPair {
    const Mesh& mesh = test::mesh(test::data("bunny.obj"));
    Pose pose_b = translation({0.4, 0.05, 0.1}) * rotation(40.0, {0, 1, 0});
    Result result;
    BunnyPair()
    {
        Options options = test::options();
        options.normals = true;
        result = Detector(test::context()).collide(mesh, Pose(1.0), mesh, pose_b, options);
    }
};

std::size_t pixels_of(const Image& image, const glm::vec3& colour)
{
    return test::shaded_pixels(image.rgba, 4, colour);
}

// Counts what debug_draw hands out, and keeps it.
struct Recorder : DebugDraw {
    struct Line {
        glm::dvec3 from, to;
        glm::vec3 colour;
    };
    std::vector<Line> lines;
    std::vector<std::array<glm::dvec3, 3>> triangles;
    std::vector<glm::vec3> triangle_colours;
    void line(const glm::dvec3& from, const glm::dvec3& to, const glm::vec3& colour) override
    {
        lines.push_back({from, to, colour});
    }
    void triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::vec3& colour) override
    {
        triangles.push_back({a, b, c});
        triangle_colours.push_back(colour);
    }
    std::size_t lines_of(const glm::vec3& colour) const
    {
        return std::count_if(lines.begin(), lines.end(), [&](const Line& l) { return l.colour == colour; });
    }
};

bool inside(const glm::dvec3& p, const BoundingBox& box, double slack)
{
    return glm::all(glm::greaterThanEqual(p, box.min - slack)) && glm::all(glm::lessThanEqual(p, box.max + slack));
}

}  // namespace

TEST_CASE("draw renders a query's meshes, its colliding triangles and segments from C++", "[picture]")
{
    const BunnyPair pair;
    REQUIRE(pair.result.pairs.size() > 100);
    const Image image = draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result);
    REQUIRE(image.width == 800);
    REQUIRE(image.height == 600);
    REQUIRE(image.rgba.size() == 800u * 600u * 4u);
    CHECK(pixels_of(image, palette::kBaseA) > 500);
    CHECK(pixels_of(image, palette::kBaseB) > 500);
    CHECK(pixels_of(image, palette::kHighlightA) > 100);
    CHECK(pixels_of(image, palette::kHighlightB) > 100);
    CHECK(pixels_of(image, palette::kBackground) > 0);
    // Every pixel opaque; the top-left corner is background (rows top first).
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) REQUIRE(image.rgba[i] == 255);
    CHECK(image.at(0, 0)[0] == 255);
    // The same call draws the same picture; a given view is the one used.
    CHECK(draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result).rgba == image.rgba);
    PictureOptions side;
    side.azimuth = 90.0;
    side.elevation = 0.0;
    side.width = 320;
    side.height = 200;
    const Image fixed = draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, side);
    CHECK(fixed.azimuth == 90.0);
    CHECK(fixed.elevation == 0.0);
    CHECK(fixed.rgba.size() == 320u * 200u * 4u);
    // Without the result's pairs nothing is highlighted.
    const Image plain = draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, Result{}, side);
    CHECK(pixels_of(plain, palette::kHighlightA) == 0);
    CHECK(pixels_of(plain, palette::kHighlightB) == 0);
    CHECK(pixels_of(plain, palette::kBaseA) > 100);
}

TEST_CASE("draw_self highlights both triangles of each self-colliding pair", "[picture]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    PictureOptions small;
    small.width = 200;
    small.height = 150;
    CHECK(pixels_of(draw_self(test::context(), bunny, Pose(1.0), Result{}, small), palette::kHighlightA) == 0);
    // Both triangles of a pair are the mesh's: the first half's triangles
    // paired with the second half's highlight all of them, in A's colour.
    Result halves;
    const auto n = static_cast<std::uint32_t>(bunny.triangles.size());
    for (std::uint32_t t = 0; t < n / 2; ++t) halves.pairs.push_back({t, t + n / 2});
    small.frame_contact = false;
    const Image image = draw_self(test::context(), bunny, Pose(1.0), halves, small);
    CHECK(pixels_of(image, palette::kHighlightA) > 500);
    CHECK(pixels_of(image, palette::kBaseA) == 0);
    CHECK(pixels_of(image, palette::kHighlightB) == 0);
    Result bad;
    bad.pairs.push_back({0, 99999999});
    CHECK_THROWS_AS(draw_self(test::context(), bunny, Pose(1.0), bad), InputError);
}

TEST_CASE("draw shades each vertex by the intersection volume's gradient, and a shade by its vertex",
          "[picture][volume]")
{
    const Mesh sphere = uv_sphere({0.5, 16, 24});
    const Pose pose_b = translation({0.6, 0.1, 0.0});
    Detector detector(test::context());
    const VolumeResult volume = detector.intersection_volume(sphere, Pose(1.0), sphere, pose_b);
    REQUIRE(volume.volume > 0.0);
    PictureOptions side;
    side.azimuth = 0.0;
    side.elevation = 20.0;
    side.width = 320;
    side.height = 240;
    const Image image = draw(test::context(), sphere, Pose(1.0), sphere, pose_b, volume, side);
    // The vertices inside the other sphere move the volume: shaded towards
    // the highlights; those far from it keep their base colours.
    CHECK(pixels_of(image, palette::kBaseA) > 100);
    CHECK(pixels_of(image, palette::kBaseB) > 100);
    std::size_t shaded = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        const glm::vec3 c(image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]);
        shaded += c.r > c.g + 30.0f ? 1 : 0;  // towards A's red, away from the grey-blue and the white
    }
    CHECK(shaded > 100);
    CHECK(draw(test::context(), sphere, Pose(1.0), sphere, pose_b, volume, side).rgba == image.rgba);
    // The shades are the hits' colours at their ends: all 0 draws the plain
    // picture, all 1 the picture with every triangle hit.
    const auto picture = [&](std::vector<bool> hit, std::vector<float> shade) {
        const PictureObject objects[2] = {
            {sphere, Pose(1.0), hit, palette::kBaseA, palette::kHighlightA, shade},
            {sphere, pose_b, hit, palette::kBaseB, palette::kHighlightB, shade},
        };
        return draw(test::context(), objects, {}, side).rgba;
    };
    const std::size_t n = sphere.positions.size(), t = sphere.triangles.size();
    CHECK(picture({}, std::vector<float>(n, 0.0f)) == picture({}, {}));
    CHECK(picture({}, std::vector<float>(n, 1.0f)) == picture(std::vector<bool>(t, true), {}));
    CHECK(picture({}, std::vector<float>(n, 1.0f)) != picture({}, {}));
    // Refusals: a shade a vertex, from 0 to 1; a volume without its gradient.
    CHECK_THROWS_WITH(picture({}, std::vector<float>(n - 1, 0.0f)),
                      Catch::Contains("shade has " + std::to_string(n - 1) + " entries for " + std::to_string(n)));
    std::vector<float> wrong(n, 0.5f);
    wrong[7] = 1.5f;
    CHECK_THROWS_WITH(picture({}, wrong), Catch::Contains("shade of vertex 7 is 1.5"));
    VolumeOptions bare;
    bare.gradient = false;
    const VolumeResult alone = detector.intersection_volume(sphere, Pose(1.0), sphere, pose_b, bare);
    CHECK_THROWS_AS(draw(test::context(), sphere, Pose(1.0), sphere, pose_b, alone, side), InputError);
}

TEST_CASE("write_png writes the image's pixels, and says why it cannot", "[picture]")
{
    const BunnyPair pair;
    PictureOptions small;
    small.width = 64;
    small.height = 48;
    const Image image = draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, small);
    const std::string path = (std::filesystem::temp_directory_path() / "abcd_test_picture.png").string();
    write_png(image, path);
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&png, path.c_str()) != 0);
    png.format = PNG_FORMAT_RGBA;
    std::vector<std::uint8_t> back(PNG_IMAGE_SIZE(png));
    REQUIRE(png_image_finish_read(&png, nullptr, back.data(), 0, nullptr) != 0);
    CHECK(png.width == 64);
    CHECK(png.height == 48);
    CHECK(back == image.rgba);
    std::filesystem::remove(path);
    CHECK_THROWS_WITH(write_png(image, "/nonexistent/dir/x.png"), Catch::Contains("/nonexistent/dir/x.png"));
    Image broken = image;
    broken.rgba.pop_back();
    CHECK_THROWS_AS(write_png(broken, path), InputError);
}

TEST_CASE("draw refuses bad options and meshes with errors that name them", "[picture]")
{
    const BunnyPair pair;
    PictureOptions o;
    o.width = 8;
    CHECK_THROWS_WITH(draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, o),
                      Catch::Contains("width=8"));
    o = {};
    o.azimuth = 10.0;
    CHECK_THROWS_WITH(draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, o),
                      Catch::Contains("set both"));
    o.elevation = 91.0;
    CHECK_THROWS_AS(draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, o), InputError);
    const std::vector<glm::vec3> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<glm::uvec3> bad = {{0, 1, 3}};
    PictureObject object;
    object.mesh = MeshView{points, bad};
    CHECK_THROWS_WITH(draw(test::context(), {&object, 1}, {}), Catch::Contains("picture object 0"));
    // A result of other meshes names a triangle these lack.
    Result other;
    other.pairs.push_back({0, 1u << 30});
    CHECK_THROWS_AS(draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, other), InputError);
}

TEST_CASE("draw gives an adopted context's GL state back, including what only a picture sets", "[picture]")
{
    const BunnyPair pair;
    {
        const Context own = Context::create();
        const Context adopted = Context::adopt_current();
        glDepthFunc(GL_GREATER);
        glDepthMask(GL_FALSE);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(3.0f, 5.0f);
        glPixelStorei(GL_PACK_ALIGNMENT, 8);
        glEnable(GL_CULL_FACE);
        glViewport(1, 2, 30, 40);
        PictureOptions small;
        small.width = 32;
        small.height = 32;
        const Image image = draw(adopted, pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, small);
        GLint func = 0, alignment = 0, viewport[4] = {};
        GLboolean mask = GL_TRUE;
        GLfloat factor = 0.0f, units = 0.0f;
        glGetIntegerv(GL_DEPTH_FUNC, &func);
        glGetBooleanv(GL_DEPTH_WRITEMASK, &mask);
        glGetFloatv(GL_POLYGON_OFFSET_FACTOR, &factor);
        glGetFloatv(GL_POLYGON_OFFSET_UNITS, &units);
        glGetIntegerv(GL_PACK_ALIGNMENT, &alignment);
        glGetIntegerv(GL_VIEWPORT, viewport);
        CHECK(func == GL_GREATER);
        CHECK(mask == GL_FALSE);
        CHECK(glIsEnabled(GL_POLYGON_OFFSET_FILL) == GL_TRUE);
        CHECK(factor == 3.0f);
        CHECK(units == 5.0f);
        CHECK(alignment == 8);
        CHECK(glIsEnabled(GL_CULL_FACE) == GL_TRUE);
        CHECK((viewport[0] == 1 && viewport[1] == 2 && viewport[2] == 30 && viewport[3] == 40));
        CHECK(glGetError() == GL_NO_ERROR);
        // And the caller's state changed nothing in the picture.
        test::context().make_current();
        CHECK(draw(test::context(), pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, pair.result, small).rgba ==
              image.rgba);
    }
    test::context().make_current();
}

TEST_CASE("a result says its region of interest and the cells the A-buffer rendered", "[picture]")
{
    const BunnyPair pair;
    const Result& r = pair.result;
    REQUIRE(r.roi.has_value());
    REQUIRE(static_cast<int>(r.cells.size()) == r.stats.views);
    CHECK(r.cells.front().width == r.stats.width);
    CHECK(r.cells.front().height == r.stats.height);
    CHECK(r.cells.front().pixel_size == r.stats.pixel_size);
    for (const ViewCell& c : r.cells) {
        // The view volume holds the ROI: every corner of it projects into the cell.
        for (int corner = 0; corner < 8; ++corner) {
            const glm::dvec3 p((corner & 1) ? r.roi->max.x : r.roi->min.x, (corner & 2) ? r.roi->max.y : r.roi->min.y,
                               (corner & 4) ? r.roi->max.z : r.roi->min.z);
            const glm::dvec3 d = p - c.origin;
            CHECK(glm::dot(d, c.u) >= 0.0);
            CHECK(glm::dot(d, c.u) <= c.pixel_size * c.width);
            CHECK(glm::dot(d, c.v) >= 0.0);
            CHECK(glm::dot(d, c.v) <= c.pixel_size * c.height);
            CHECK(glm::dot(d, c.w) >= 0.0);
            CHECK(glm::dot(d, c.w) <= c.depth);
        }
    }
    // Every segment lies in the ROI.
    for (const Segment& s : r.segments) {
        CHECK(inside(s.a, *r.roi, 1e-9));
        CHECK(inside(s.b, *r.roi, 1e-9));
    }
    // Meshes apart: no ROI, no cells.
    const Result apart = Detector(test::context())
                             .collide(pair.mesh, Pose(1.0), pair.mesh, translation({10.0, 0.0, 0.0}), test::options());
    CHECK_FALSE(apart.roi.has_value());
    CHECK(apart.cells.empty());
}

TEST_CASE("debug_draw hands each colliding triangle, segment, normal, the ROI and the cells to the caller", "[picture]")
{
    const BunnyPair pair;
    const Result& r = pair.result;
    Recorder out;
    DebugDrawOptions all;
    all.normals = true;
    all.cells = true;
    debug_draw(out, pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, r, all);
    std::set<std::uint32_t> of_a, of_b;
    for (const TrianglePair& p : r.pairs) of_a.insert(p.a), of_b.insert(p.b);
    CHECK(out.triangles.size() == of_a.size() + of_b.size());
    CHECK(std::count(out.triangle_colours.begin(), out.triangle_colours.end(), palette::kHighlightA) ==
          static_cast<std::ptrdiff_t>(of_a.size()));
    // Each triangle handed out is one of A's colliding ones, in world coordinates.
    const auto& t0 = out.triangles.front();
    const glm::uvec3 c0 = pair.mesh.triangles[*of_a.begin()];
    CHECK(t0[0] == glm::dvec3(pair.mesh.positions[c0[0]]));
    REQUIRE(out.lines_of(palette::kSegment) == r.segments.size());
    for (std::size_t k = 0; k < r.segments.size(); ++k) {
        const auto& l = out.lines[k];
        CHECK(l.from == r.segments[k].a);
        CHECK(l.to == r.segments[k].b);
    }
    CHECK(out.lines_of(palette::kHighlightA) == r.pairs.size());  // a normal a pair for each mesh
    CHECK(out.lines_of(palette::kHighlightB) == r.pairs.size());
    CHECK(out.lines_of(palette::kRoi) == 12);
    for (const auto& l : out.lines)
        if (l.colour == palette::kRoi) CHECK((inside(l.from, *r.roi, 0.0) && inside(l.to, *r.roi, 0.0)));
    // A cell: its 12 edges and its grid, within the bound.
    std::size_t grid = 0;
    for (const ViewCell& c : r.cells) grid += 12 + std::min(c.width + c.height - 2, 256 + 2);
    CHECK(out.lines_of(palette::kCell) >= 12 * r.cells.size());
    CHECK(out.lines_of(palette::kCell) <= grid);

    // The defaults: triangles, segments and the ROI only.
    Recorder plain;
    debug_draw(plain, pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, r);
    CHECK(plain.triangles.size() == out.triangles.size());
    CHECK(plain.lines.size() == r.segments.size() + 12);
    // A result of other meshes is refused, before anything is drawn.
    Recorder none;
    Result other;
    other.pairs.push_back({1u << 30, 0});
    CHECK_THROWS_AS(debug_draw(none, pair.mesh, Pose(1.0), pair.mesh, pair.pose_b, other), InputError);
    CHECK(none.lines.empty());
}

TEST_CASE("World::draw and World::debug_draw show a bundled scene's frame", "[picture][world]")
{
    World world(test::context());
    Scene scene = Scene::load(test::data("scenes/b_deforming.json"));
    scene.apply(40, world);
    const Frame frame = world.collide(test::options());
    REQUIRE(frame.collisions.size() > 2);
    PictureOptions o;
    o.width = 400;
    o.height = 300;
    const Image image = world.draw(frame, o);
    CHECK(pixels_of(image, palette::kHighlightA) + pixels_of(image, palette::kHighlightB) > 50);
    CHECK(pixels_of(world.draw(Frame{}, o), palette::kHighlightA) == 0);

    Recorder out;
    world.debug_draw(frame, out);
    std::size_t segments = 0, triangles = 0;
    for (const ObjectResult& c : frame.collisions) {
        segments += c.result.segments.size();
        std::set<std::uint32_t> a, b;
        for (const TrianglePair& p : c.result.pairs) a.insert(p.a), (c.a == c.b ? a : b).insert(p.b);
        triangles += a.size() + b.size();
    }
    CHECK(out.lines_of(palette::kSegment) == segments);
    CHECK(out.lines_of(palette::kRoi) == 12 * frame.collisions.size());
    CHECK(out.triangles.size() == triangles);

    // A frame that names an object the world no longer has.
    world.remove(frame.collisions.back().b);
    CHECK_THROWS_AS(world.draw(frame, o), InputError);
    CHECK_THROWS_AS(world.debug_draw(frame, out), InputError);
}
