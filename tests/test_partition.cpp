// A-buffer partitioning: cells packed without overlap, nothing bleeding
// from one cell into another, and a World frame in shared A-buffers giving
// what the pair queries give one by one.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/error.hpp"
#include "abcd/world.hpp"
#include "gl/gpu_layout.hpp"
#include "gl_fixture.hpp"
#include "inspect.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/partition.hpp"
#include "pipeline/pcs.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "test_options.hpp"
#include "views.hpp"

using namespace abcd;
using namespace abcd::detail;

TEST_CASE("cells are packed into layouts without overlap, each exactly once", "[partition]")
{
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> side(1, 300);
    for (const int side_limit : {64, 256, 1024}) {
        std::vector<glm::ivec2> sizes;
        for (int i = 0; i < 200; ++i) sizes.emplace_back(side(rng), side(rng));
        sizes.emplace_back(2000, 10);  // larger than every A-buffer: one of its own
        const auto layouts = partition(sizes, side_limit);
        std::vector<int> placed(sizes.size(), 0);
        for (const ABufferLayout& layout : layouts) {
            REQUIRE(layout.cells.size() == layout.corners.size());
            const bool alone = layout.cells.size() == 1;
            CHECK((alone || (layout.width <= side_limit && layout.height <= side_limit)));
            for (std::size_t k = 0; k < layout.cells.size(); ++k) {
                const glm::ivec2 lo = layout.corners[k], hi = lo + sizes[layout.cells[k]];
                ++placed[layout.cells[k]];
                CHECK((lo.x >= 0 && lo.y >= 0 && hi.x <= layout.width && hi.y <= layout.height));
                for (std::size_t m = 0; m < k; ++m) {
                    const glm::ivec2 lo2 = layout.corners[m], hi2 = lo2 + sizes[layout.cells[m]];
                    const bool apart = hi.x <= lo2.x || hi2.x <= lo.x || hi.y <= lo2.y || hi2.y <= lo.y;
                    CHECK(apart);
                }
            }
        }
        CHECK(std::all_of(placed.begin(), placed.end(), [](int n) { return n == 1; }));
        // The layout depends on the sizes alone.
        const auto again = partition(sizes, side_limit);
        REQUIRE(again.size() == layouts.size());
        for (std::size_t s = 0; s < layouts.size(); ++s) {
            CHECK(again[s].cells == layouts[s].cells);
            CHECK(again[s].corners == layouts[s].corners);
        }
    }
    CHECK(partition({}, 64).empty());
}

TEST_CASE("nothing bleeds between cells: triangles reaching past their cell leave no fragment next door", "[partition]")
{
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind));
    PcsReducer reducer;
    // Two 32 x 32 cells side by side, two more above them. Every cell holds
    // one object's triangles only, at one depth, each far larger than its
    // cell: drawn without the cell clip they would cover their neighbours
    // too, and fragments of both objects would meet in every pixel.
    const int side = 32;
    std::vector<Cell> cells;
    std::vector<SurfaceVertex> vertices;
    for (std::uint32_t c = 0; c < 4; ++c) {
        cells.push_back(
            {static_cast<int>(c % 2) * side, static_cast<int>(c / 2) * side, test::window_cell(side, side, 1.0)});
        const std::uint32_t object = (c % 2 == c / 2) ? 0u : kObjectBit;  // a checkerboard of objects
        for (std::uint32_t t = 0; t < 3; ++t) {
            const float d = 0.5f;
            const std::uint32_t id = object | (10 * c + t);
            vertices.push_back({-3.0f * side, -3.0f * side, d, id, c});
            vertices.push_back({5.0f * side, -1.5f * side, d, id, c});
            vertices.push_back({-1.0f * side, 6.0f * side, d, id, c});
        }
    }
    for (const bool conservative : {false, true}) {
        const auto report = abuffer->render(cells, 2 * side, 2 * side, vertices, true, conservative, {});
        REQUIRE(report.cells.size() == 4);
        for (const auto& cell : report.cells) {
            CHECK(cell.fragments == 3u * side * side);  // its own three triangles at each of its pixels
            CHECK(cell.max_depth_complexity == 3u);
        }
        const auto pixels = Inspect::fragments(*abuffer);
        std::size_t foreign = 0;
        for (int y = 0; y < 2 * side; ++y)
            for (int x = 0; x < 2 * side; ++x) {
                const std::uint32_t c = static_cast<std::uint32_t>((y / side) * 2 + x / side);
                for (const Fragment& f : pixels[static_cast<std::size_t>(y) * 2 * side + x])
                    foreign += (f.cell != c || (f.id & ~kObjectBit) / 10 != c) ? 1 : 0;
            }
        CHECK(foreign == 0);
        const CellPairing pairing[4] = {{1.0f, {}}, {1.0f, {}}, {1.0f, {}}, {1.0f, {}}};
        std::vector<glm::uvec3> pcs;
        reducer.reduce(*abuffer, report.max_depth_complexity, pairing, test::options().reduction, pcs);
        CHECK(pcs.empty());
    }
}

namespace {

// Five bunnies in a row, each colliding with its neighbours, and one far
// away: four colliding pairs (and a box pair or two that do not collide),
// the inner bunnies in several cells each.
std::vector<Pose> bunny_row(const Mesh& bunny)
{
    const test::Box box = test::box(bunny);
    std::vector<Pose> poses;
    for (int i = 0; i < 5; ++i)
        poses.push_back(test::fit(bunny, box.diagonal(),
                                  box.centre() + box.diagonal() * glm::dvec3(0.3 * i, 0.02 * i, 0.0), 25.0 * i));
    poses.push_back(glm::translate(Pose(1.0), {100.0, 0.0, 0.0}));
    return poses;
}

}  // namespace

TEST_CASE("a frame in shared A-buffers finds what each pair finds alone", "[partition][world]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const auto poses = bunny_row(bunny);
    World world(test::context());
    for (const Pose& pose : poses) world.add(bunny, pose);
    Detector detector(test::context());

    for (const Mode mode : {Mode::Fast, Mode::Conservative}) {
        for (const int views : {1, 3}) {
            Options options = test::options();
            options.mode = mode;
            options.views = views;
            options.resolution = 64;
            const Frame frame = world.collide(options);
            CHECK(frame.box_pairs >= 4);
            // Every cell of the frame in one A-buffer: a cell per box pair and view.
            CHECK(frame.stats.views == static_cast<int>(frame.box_pairs) * views);
            CHECK(frame.stats.abuffers == 1);
            CHECK(frame.stats.complete() == (mode == Mode::Conservative));
            CHECK(frame.stats.point_sampled == (mode == Mode::Fast));
            REQUIRE(frame.collisions.size() == 4);
            for (const ObjectResult& hit : frame.collisions) {
                CAPTURE(hit.a, hit.b, views, mode == Mode::Fast);
                REQUIRE(hit.b == hit.a + 1);
                // Cell-local coordinates: the same fragments as alone.
                const Result alone = detector.collide(bunny, poses[hit.a], bunny, poses[hit.b], options);
                CHECK(hit.result.pairs == alone.pairs);
                CHECK(hit.result.stats.pcs == alone.stats.pcs);
                if (mode == Mode::Conservative)
                    CHECK(hit.result.pairs == test::exact_pairs(bunny, poses[hit.a], bunny, poses[hit.b]));
            }
        }
    }
}

TEST_CASE("small layouts and a small memory bound split the frame, and change no result", "[partition][world]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const auto poses = bunny_row(bunny);
    World world(test::context());
    for (const Pose& pose : poses) world.add(bunny, pose);
    world.set_self_collision(2, true);

    Options options = test::options();
    options.mode = Mode::Conservative;
    options.resolution = 64;
    const Frame one = world.collide(options);
    CHECK(one.stats.abuffers == 1);
    const int cells = static_cast<int>(one.box_pairs) + 1;  // and one self-collision cell
    CHECK(one.stats.views == cells);
    REQUIRE(one.collisions.size() == 4);  // the bunny does not intersect itself

    // A-buffers of one cell each.
    options.abuffer_side = 64;
    const Frame apart = world.collide(options);
    CHECK(apart.stats.abuffers == cells);
    options.abuffer_side = 1024;
    const double mib = 1024.0 * 1024.0;
    if (options.abuffer == ABufferKind::Lists) {
        // Memory for at most three quarters of the frame's fragments: the first render
        // of all cells must split.
        options.max_memory_mib =
            std::max(1, static_cast<int>(0.75 * double(one.stats.fragments) * gpu::kListFragmentBytes / mib));
        REQUIRE(options.max_memory_mib * mib < double(one.stats.fragments) * gpu::kListFragmentBytes);
    } else {
        // Memory for the layers of one 128 x 128 cell but not of more: the
        // first render of all cells (each 64 x 64 at most) must split.
        options.max_memory_mib = 1 + static_cast<int>(128 * 128 * 4 * gpu::kFragmentBytes * 16 / mib);
    }
    const Frame split = world.collide(options);
    CHECK(split.stats.abuffers > 1);
    CHECK(split.stats.complete());
    for (const Frame* frame : {&apart, &split}) {
        REQUIRE(frame->collisions.size() == one.collisions.size());
        for (std::size_t k = 0; k < one.collisions.size(); ++k) {
            CHECK(frame->collisions[k].a == one.collisions[k].a);
            CHECK(frame->collisions[k].b == one.collisions[k].b);
            CHECK(frame->collisions[k].result.pairs == one.collisions[k].result.pairs);
        }
    }
}

TEST_CASE("cells sized from the ROI's extent get pixels of one size", "[partition]")
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const auto poses = bunny_row(bunny);
    Detector detector(test::context());
    Options options = test::options();
    options.pixel_size = 0.02;
    for (int i = 0; i + 1 < 3; ++i) {
        const Result r = detector.collide(bunny, poses[i], bunny, poses[i + 1], options);
        // The ROI is the boxes' overlap; its longest side over the pixel size.
        auto world_box = [&](const Pose& pose) {
            glm::dvec3 lo(1e300), hi(-1e300);
            for (const auto& p : bunny.positions) {
                const glm::dvec3 q(pose * glm::dvec4(glm::dvec3(p), 1.0));
                lo = glm::min(lo, q);
                hi = glm::max(hi, q);
            }
            return std::pair{lo, hi};
        };
        const auto [lo_a, hi_a] = world_box(poses[i]);
        const auto [lo_b, hi_b] = world_box(poses[i + 1]);
        const glm::dvec3 extent = glm::min(hi_a, hi_b) - glm::max(lo_a, lo_b);
        CHECK(r.stats.resolution == static_cast<int>(std::ceil(std::max({extent.x, extent.y, extent.z}) / 0.02)));
        CHECK(r.stats.pixel_size == Approx(0.02).epsilon(0.05));  // the grown ROI's pixels: a little larger
    }
    options.pixel_size = -1.0;
    CHECK_THROWS_AS(detector.collide(bunny, poses[0], bunny, poses[1], options), abcd::Error);
}
