// The transform-feedback reduction against a CPU reduction of the same A-buffer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include "gl_fixture.hpp"
#include "inspect.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/pcs.hpp"
#include "views.hpp"

using namespace abcd;
using namespace abcd::detail;

namespace {

std::vector<glm::uvec2> cpu_reduce(const std::vector<std::vector<Fragment>>& pixels, float eps)
{
    std::vector<glm::uvec2> out;
    for (const auto& fragments : pixels)
        for (std::size_t i = 0; i < fragments.size(); ++i)
            for (std::size_t j = i + 1; j < fragments.size(); ++j) {
                const Fragment& a = fragments[i];
                const Fragment& b = fragments[j];
                if (((a.id ^ b.id) & kObjectBit) == 0) continue;
                if (b.lo > a.hi + eps || b.hi < a.lo - eps) continue;
                out.push_back((a.id & kObjectBit) == 0 ? glm::uvec2(a.id, b.id & ~kObjectBit)
                                                       : glm::uvec2(b.id, a.id & ~kObjectBit));
            }
    return out;
}

void sort_pairs(std::vector<glm::uvec2>& pairs)
{
    std::sort(pairs.begin(), pairs.end(),
              [](const glm::uvec2& l, const glm::uvec2& r) { return l.x != r.x ? l.x < r.x : l.y < r.y; });
}

}  // namespace

TEST_CASE("both reductions over both A-buffers emit exactly the CPU's PCSs", "[pcs]")
{
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    auto reduction = GENERATE(Reduction::TransformFeedback, Reduction::Compute);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind) << (reduction == Reduction::Compute ? ", compute" : ", transform feedback"));
    PcsReducer reducer;
    const int W = 48, H = 40;
    const double depth = 4.0;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> pos(-4.0, W + 4.0), z(0.0, depth), offset(-6.0, 6.0);
    std::vector<SurfaceVertex> vertices;
    for (std::uint32_t t = 0; t < 600; ++t) {
        const double x = pos(rng), y = pos(rng);
        const std::uint32_t id = t | (t % 3 == 0 ? kObjectBit : 0u);
        vertices.push_back({float(x), float(y), float(z(rng)), id});
        vertices.push_back({float(x + offset(rng)), float(y + offset(rng)), float(z(rng)), id});
        vertices.push_back({float(x + offset(rng)), float(y + offset(rng)), float(z(rng)), id});
    }
    for (bool slope : {false, true}) {
        for (float eps : {0.0f, 0.05f, 0.5f}) {
            const auto report = test::render(*abuffer, test::window_cell(W, H, depth), vertices, slope, 64);
            REQUIRE(report.overflowed_pixels == 0);
            std::vector<glm::uvec2> gpu;
            const auto reduced = test::reduce(reducer, *abuffer, report.max_depth_complexity, eps, reduction, gpu);
            auto cpu = cpu_reduce(Inspect::fragments(*abuffer), eps);
            INFO("slope-aware " << slope << ", eps " << eps << ": " << cpu.size() << " PCSs");
            CHECK(reduced.pcs == gpu.size());
            if (reduction == Reduction::TransformFeedback)
                CHECK(reduced.per_round == 128);  // shallow pixels: the small program
            sort_pairs(gpu);
            sort_pairs(cpu);
            if (slope || eps > 0.0f) CHECK(cpu.size() > 10);  // point depths never tie exactly
            CHECK(gpu == cpu);
        }
    }
}

TEST_CASE("a pixel with more PCSs than one invocation emits, and a full output buffer, lose nothing", "[pcs]")
{
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    auto reduction = GENERATE(Reduction::TransformFeedback, Reduction::Compute);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind) << (reduction == Reduction::Compute ? ", compute" : ", transform feedback"));
    PcsReducer reducer;
    const int W = 40, H = 40;
    const int layers = 46;  // 23 x 23 = 529 cross pairs a pixel: more than one round
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l) {
        const std::uint32_t id = static_cast<std::uint32_t>(l) | (l % 2 ? kObjectBit : 0u);
        const float d = 0.01f * static_cast<float>(l);
        vertices.push_back({-5, -5, d, id});
        vertices.push_back({3 * W, -5, d, id});
        vertices.push_back({-5, 3 * H, d, id});
    }
    const auto report = test::render(*abuffer, test::window_cell(W, H, 1.0), vertices, false, 64);
    REQUIRE(report.max_depth_complexity == static_cast<std::uint32_t>(layers));
    std::vector<glm::uvec2> gpu;
    const auto reduced = test::reduce(reducer, *abuffer, report.max_depth_complexity, 1.0f, reduction, gpu);
    // The large variant: 512, or fewer where the GS output limits allow
    // fewer uvec3 points (llvmpipe: 1024 components / 3 = 341).
    GLint max_vertices = 0, max_components = 0;
    glGetIntegerv(GL_MAX_GEOMETRY_OUTPUT_VERTICES, &max_vertices);
    glGetIntegerv(GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS, &max_components);
    const int per_round = std::min({512, max_vertices, max_components / 3});
    if (reduction == Reduction::TransformFeedback) {
        CHECK(reduced.per_round == per_round);
        CHECK(reduced.rounds == (529 + per_round - 1) / per_round);
    }
    CHECK(reduced.regrows >= 1);  // 846,400 PCSs outgrow the first 65,536
    CHECK(gpu.size() == static_cast<std::size_t>(W * H * 529));
    auto cpu = cpu_reduce(Inspect::fragments(*abuffer), 1.0f);
    sort_pairs(gpu);
    sort_pairs(cpu);
    CHECK(gpu == cpu);
}

TEST_CASE("pixels deeper than llvmpipe's loop budget lose no PCS (fragment lists, both reductions)", "[pcs]")
{
    // 600 fragments a pixel, 300 of each object, all within eps: 90,000 PCSs
    // a pixel, past the 65,535 loop iterations after which llvmpipe ends a
    // shader's loops without a word.
    test::context();
    auto reduction = GENERATE(Reduction::TransformFeedback, Reduction::Compute);
    const auto lists = ABuffer::make(ABufferKind::Lists);
    PcsReducer reducer;
    const int W = 3, H = 2, layers = 600;
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l) {
        const std::uint32_t id = static_cast<std::uint32_t>(l) | (l % 2 ? kObjectBit : 0u);
        const float d = 0.001f * static_cast<float>(l);
        vertices.push_back({-5, -5, d, id});
        vertices.push_back({50, -5, d, id});
        vertices.push_back({-5, 50, d, id});
    }
    const auto report = test::render(*lists, test::window_cell(W, H, 1.0), vertices, false, 1);
    REQUIRE(report.fragments == static_cast<std::uint64_t>(W * H * layers));
    REQUIRE(report.max_depth_complexity == static_cast<std::uint32_t>(layers));
    std::vector<glm::uvec2> gpu;
    const auto reduced = test::reduce(reducer, *lists, report.max_depth_complexity, 1.0f, reduction, gpu);
    CHECK(reduced.by_compute);  // asked for, or the lists are too deep for the geometry shader
    CHECK(gpu.size() == static_cast<std::size_t>(W * H * 300 * 300));
    auto cpu = cpu_reduce(Inspect::fragments(*lists), 1.0f);
    sort_pairs(gpu);
    sort_pairs(cpu);
    CHECK(gpu == cpu);
}

TEST_CASE("runs deeper than llvmpipe's loop budget are sorted and swept in chunks (fragment lists)", "[pcs]")
{
    // One pixel with 9,000 fragments: past 4,096, list_sort.comp counts a
    // run 4,096 slots at a time and the compute reduction sweeps 4,096 slots
    // an invocation, so that no loop nears the 65,535 iterations after
    // which llvmpipe ends it without a word.
    test::context();
    const auto lists = ABuffer::make(ABufferKind::Lists);
    PcsReducer reducer;
    const int layers = 9000;
    const auto pixel_of = [&](const std::vector<SurfaceVertex>& vertices) {
        const auto report = test::render(*lists, test::window_cell(1, 1, 1.0), vertices, false, 1);
        REQUIRE(report.max_depth_complexity == static_cast<std::uint32_t>(layers));
        return report;
    };
    // Depths in a shuffled order, so that sorting has work to do.
    std::vector<int> order(layers);
    for (int l = 0; l < layers; ++l) order[static_cast<std::size_t>(l)] = l;
    std::shuffle(order.begin(), order.end(), std::mt19937(5));

    SECTION("two objects: each fragment pairs with the other object's within eps")
    {
        std::vector<SurfaceVertex> vertices;
        for (const int l : order) {
            const std::uint32_t id = static_cast<std::uint32_t>(l) | (l % 2 ? kObjectBit : 0u);
            const float d = 1e-4f * static_cast<float>(l);
            vertices.push_back({-5, -5, d, id});
            vertices.push_back({9, -5, d, id});
            vertices.push_back({-5, 9, d, id});
        }
        const auto report = pixel_of(vertices);
        const auto pixels = Inspect::fragments(*lists);
        REQUIRE(pixels.size() == 1);
        REQUIRE(pixels[0].size() == static_cast<std::size_t>(layers));
        // Object 0's fragments first, then object 1's, each in depth order.
        for (std::size_t f = 1; f < pixels[0].size(); ++f) {
            const Fragment &a = pixels[0][f - 1], &b = pixels[0][f];
            const bool same = ((a.id ^ b.id) & kObjectBit) == 0;
            REQUIRE((same ? a.lo < b.lo : (a.id & kObjectBit) == 0));
        }
        std::vector<glm::uvec2> gpu;
        test::reduce(reducer, *lists, report.max_depth_complexity, 2.5e-4f, Reduction::Compute, gpu);
        auto cpu = cpu_reduce(pixels, 2.5e-4f);
        sort_pairs(gpu);
        sort_pairs(cpu);
        CHECK(cpu.size() > 4000);
        CHECK(gpu == cpu);
    }
    SECTION("self-collision: sweeps longer than 4,096 fragments, most pairs adjacent")
    {
        // Every triangle shares vertex 0 but every 1000th, which shares
        // none: those pair with all the others, all within eps.
        std::vector<glm::uvec3> triangles;
        std::vector<SurfaceVertex> vertices;
        for (const int l : order) {
            const auto t = static_cast<std::uint32_t>(triangles.size());
            const std::uint32_t first = l % 1000 == 0 ? 3 * t + 1 : 0;
            triangles.push_back({first, 3 * t + 2, 3 * t + 3});
            const float d = 1e-4f * static_cast<float>(l);
            vertices.push_back({-5, -5, d, t});
            vertices.push_back({9, -5, d, t});
            vertices.push_back({-5, 9, d, t});
        }
        const auto report = pixel_of(vertices);
        std::vector<glm::uvec2> gpu;
        test::reduce(reducer, *lists, report.max_depth_complexity, 1.0f, Reduction::Compute, gpu, triangles);
        std::vector<glm::uvec2> cpu;
        for (std::uint32_t a = 0; a < triangles.size(); ++a)
            for (std::uint32_t b = a + 1; b < triangles.size(); ++b)
                if (triangles[a].x != triangles[b].x || triangles[a].x != 0) cpu.emplace_back(a, b);
        sort_pairs(gpu);
        sort_pairs(cpu);
        CHECK(cpu.size() == 9 * (layers - 9) + 36);
        CHECK(gpu == cpu);
    }
}

TEST_CASE("long runs are sorted a block of slots an invocation, short ones a slot (fragment lists)", "[pcs]")
{
    // A row of pixels holding runs of 1 to 211 fragments (list_sort.comp
    // files runs of 64 or more 8 slots an invocation, where a block of 8
    // slots lies in one run, and the slots of the blocks across two runs one
    // an invocation), both objects, depths shuffled and some tied: each run
    // must come out exactly as a sort on the CPU orders it.
    test::context();
    const auto lists = ABuffer::make(ABufferKind::Lists);
    PcsReducer reducer;
    const std::vector<int> lengths = {1, 63, 64, 65, 7, 130, 8, 211, 72, 3};
    const int width = static_cast<int>(lengths.size());
    std::mt19937 rng(17);
    std::vector<SurfaceVertex> vertices;
    std::vector<std::vector<Fragment>> expected(lengths.size());
    std::uint32_t id = 0;
    for (int x = 0; x < width; ++x) {
        std::vector<int> order(static_cast<std::size_t>(lengths[static_cast<std::size_t>(x)]));
        for (std::size_t l = 0; l < order.size(); ++l) order[l] = static_cast<int>(l);
        std::shuffle(order.begin(), order.end(), rng);
        for (const int l : order) {
            // A triangle over pixel x's centre alone; every fourth depth tied
            // with the one before, so that IDs break ties.
            const std::uint32_t tagged = id++ | (l % 3 == 0 ? kObjectBit : 0u);
            const float d = 0.001f * static_cast<float>(l - (l % 4 == 3 ? 1 : 0));
            const auto fx = static_cast<float>(x);
            vertices.push_back({fx + 0.2f, 0.2f, d, tagged});
            vertices.push_back({fx + 1.2f, 0.2f, d, tagged});
            vertices.push_back({fx + 0.2f, 1.2f, d, tagged});
            expected[static_cast<std::size_t>(x)].push_back({tagged, d, d, 0});
        }
    }
    for (auto& run : expected)
        std::sort(run.begin(), run.end(), [](const Fragment& a, const Fragment& b) {
            const bool a_second = (a.id & kObjectBit) != 0, b_second = (b.id & kObjectBit) != 0;
            if (a_second != b_second) return b_second;
            return a.lo != b.lo ? a.lo < b.lo : a.id < b.id;
        });
    const auto report = test::render(*lists, test::window_cell(width, 1, 1.0), vertices, false, 1);
    REQUIRE(report.max_depth_complexity == 211);
    const auto pixels = Inspect::fragments(*lists);
    REQUIRE(pixels.size() == lengths.size());
    for (std::size_t x = 0; x < pixels.size(); ++x) {
        INFO("pixel " << x << ", " << lengths[x] << " fragments");
        REQUIRE(pixels[x].size() == expected[x].size());
        for (std::size_t f = 0; f < pixels[x].size(); ++f) {
            CHECK(pixels[x][f].id == expected[x][f].id);
            CHECK(pixels[x][f].lo == expected[x][f].lo);
        }
    }
    // The sweeps too: the compute reduction's pairs are the CPU's.
    std::vector<glm::uvec2> gpu;
    test::reduce(reducer, *lists, report.max_depth_complexity, 0.0025f, Reduction::Compute, gpu);
    auto cpu = cpu_reduce(pixels, 0.0025f);
    sort_pairs(gpu);
    sort_pairs(cpu);
    CHECK(cpu.size() > 500);
    CHECK(gpu == cpu);
}
