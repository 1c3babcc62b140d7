// Stencil routing and surface buffering, checked against independent counts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "abuffer.hpp"
#include "gl_fixture.hpp"
#include "pcs.hpp"

using namespace abcd;
using namespace abcd::detail;

namespace {

View cell_view(int width, int height, double depth)
{
    View view;
    view.width = width;
    view.height = height;
    view.depth = depth;
    return view;
}

void add_triangle(std::vector<SurfaceVertex>& out, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, std::uint32_t id)
{
    for (const auto& p : {a, b, c})
        out.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), id});
}

// The CPU's view of one pixel centre against one triangle: inside (closed),
// and whether the centre is so close to an edge (in pixels) that float
// rounding on the GPU may decide either way.
struct Coverage {
    bool inside = false;
    bool ambiguous = false;
};

Coverage cover(const SurfaceVertex* t, double px, double py)
{
    const glm::dvec2 p[3] = {{t[0].x, t[0].y}, {t[1].x, t[1].y}, {t[2].x, t[2].y}};
    double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    if (area == 0.0) return {};
    const double sign = area > 0 ? 1.0 : -1.0;
    Coverage c{true, false};
    for (int e = 0; e < 3; ++e) {
        const glm::dvec2 a = p[e], b = p[(e + 1) % 3];
        const glm::dvec2 d = b - a;
        const double dist = sign * (d.x * (py - a.y) - d.y * (px - a.x)) / std::hypot(d.x, d.y);
        if (std::abs(dist) < 2e-3) c.ambiguous = true;
        if (dist < 0) c.inside = false;
    }
    return c;
}

} // namespace

TEST_CASE("stencil routing puts the n-th fragment of a pixel in sample n-1 over passes", "[abuffer]")
{
    test::context();
    ABuffer abuffer;
    const int K = abuffer.samples();
    REQUIRE(K >= 2);
    const int W = 37, H = 23;
    const int layers = 3 * K + 1; // depth complexity above three times K: four passes
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {-5, -5, l + 0.5}, {3 * W, -5, l + 0.5}, {-5, 3 * H, l + 0.5},
                     static_cast<std::uint32_t>(l) | (l % 2 ? kObjectBit : 0u));

    const auto report = abuffer.render(cell_view(W, H, layers + 1.0), vertices, true, 16);
    CHECK(report.passes == (layers + K - 1) / K);
    CHECK(report.max_count == static_cast<std::uint32_t>(layers));
    CHECK(report.fragments == static_cast<std::uint64_t>(layers) * W * H);
    CHECK(report.overflowed_pixels == 0);

    const auto pixels = abuffer.read_fragments();
    REQUIRE(pixels.size() == static_cast<std::size_t>(W * H));
    std::size_t wrong = 0;
    for (const auto& fragments : pixels) {
        if (fragments.size() != static_cast<std::size_t>(layers)) {
            ++wrong;
            continue;
        }
        for (int n = 0; n < layers; ++n)
            if ((fragments[n].id & ~kObjectBit) != static_cast<std::uint32_t>(n) ||
                fragments[n].lo != Approx(n + 0.5))
                ++wrong;
    }
    CHECK(wrong == 0);

    // The stencil after the last pass: sample i started at i + 2 + K*(P-1)
    // and every fragment decremented it, down to 0 at most.
    const auto stencil = abuffer.read_stencil();
    const int last = report.passes - 1;
    std::size_t bad_stencil = 0;
    for (std::size_t p = 0; p < static_cast<std::size_t>(W * H); ++p)
        for (int i = 0; i < K; ++i)
            if (stencil[p * K + i] != std::max(0, i + 2 + K * last - layers)) ++bad_stencil;
    CHECK(bad_stencil == 0);
}

TEST_CASE("a pass limit loses fragments and says how many pixels", "[abuffer]")
{
    test::context();
    ABuffer abuffer;
    const int K = abuffer.samples();
    const int W = 16, H = 16, layers = 3 * K + 1;
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {-5, -5, l + 0.5}, {3 * W, -5, l + 0.5}, {-5, 3 * H, l + 0.5},
                     static_cast<std::uint32_t>(l));
    const auto report = abuffer.render(cell_view(W, H, layers + 1.0), vertices, true, 2);
    CHECK(report.passes == 2);
    CHECK(report.overflowed_pixels == static_cast<std::uint64_t>(W * H));
    CHECK(report.captured == static_cast<std::uint64_t>(2 * K * W * H));
    const auto pixels = abuffer.read_fragments();
    for (const auto& fragments : pixels) {
        REQUIRE(fragments.size() == static_cast<std::size_t>(2 * K));
        for (int n = 0; n < 2 * K; ++n) REQUIRE(fragments[n].id == static_cast<std::uint32_t>(n));
    }
}

TEST_CASE("every pixel captures exactly the triangles whose closed area holds its centre", "[abuffer]")
{
    test::context();
    ABuffer abuffer;
    const int W = 64, H = 48;
    const double depth = 10.0;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> pos(-8.0, W + 8.0), z(-1.0, depth + 1.0), size(0.05, 1.0);
    std::vector<SurfaceVertex> vertices;
    // Small, sliver, pixel-aligned and huge triangles, some crossing the cell
    // border, some partly outside the depth range.
    for (std::uint32_t t = 0; t < 400; ++t) {
        const double s = t % 10 == 0 ? 200.0 : std::pow(size(rng), 3) * 30.0 + 0.02;
        const glm::dvec3 a{pos(rng), pos(rng), z(rng)};
        glm::dvec3 b = a + glm::dvec3(s * (size(rng) - 0.5) * 2, s * (size(rng) - 0.5) * 2, z(rng) - a.z);
        glm::dvec3 c = a + glm::dvec3(s * (size(rng) - 0.5) * 2, s * (size(rng) - 0.5) * 2, z(rng) - a.z);
        if (t % 7 == 0) c = a + (b - a) * 0.5 + glm::dvec3(0.01, -0.02, 0.3); // sliver
        if (t % 13 == 0) { // vertices on pixel centres and edges
            b = glm::dvec3(std::floor(b.x) + 0.5, std::floor(b.y), b.z);
            c = glm::dvec3(std::floor(c.x), std::floor(c.y) + 0.5, c.z);
        }
        add_triangle(vertices, a, b, c, t | (t % 2 ? kObjectBit : 0u));
    }
    // Two of the 400 share an edge exactly, so centres on it go to both.
    add_triangle(vertices, {3, 3, 1}, {40, 30, 2}, {3, 30, 3}, 400);
    add_triangle(vertices, {3, 3, 1}, {40, 3, 2}, {40, 30, 2}, 401 | kObjectBit);

    const auto report = abuffer.render(cell_view(W, H, depth), vertices, false, 64);
    REQUIRE(report.overflowed_pixels == 0);
    const auto pixels = abuffer.read_fragments();
    const auto counts = abuffer.read_counts();

    std::size_t mismatched = 0, ambiguous_pixels = 0, covered_pixels = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            std::vector<std::uint32_t> expected;
            bool ambiguous = false;
            for (std::size_t t = 0; t < vertices.size(); t += 3) {
                const Coverage c = cover(&vertices[t], x + 0.5, y + 0.5);
                if (c.ambiguous) ambiguous = true;
                if (!c.inside) continue;
                // Depth at the centre (no slope widening), inside the ROI.
                const glm::dvec3 p0{vertices[t].x, vertices[t].y, vertices[t].depth};
                const glm::dvec3 p1{vertices[t + 1].x, vertices[t + 1].y, vertices[t + 1].depth};
                const glm::dvec3 p2{vertices[t + 2].x, vertices[t + 2].y, vertices[t + 2].depth};
                const glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
                const double d = p0.z - (n.x * (x + 0.5 - p0.x) + n.y * (y + 0.5 - p0.y)) / n.z;
                if (std::abs(d) < 1e-3 || std::abs(d - depth) < 1e-3) ambiguous = true;
                if (d < 0.0 || d > depth) continue;
                expected.push_back(vertices[t].id);
            }
            const auto& got_fragments = pixels[y * W + x];
            std::vector<std::uint32_t> got;
            for (const auto& f : got_fragments) got.push_back(f.id);
            // Arrival order is primitive order: the captured list must be sorted
            // by triangle index, as the CPU's list is.
            std::vector<std::uint32_t> got_sorted = got, expected_sorted = expected;
            auto by_index = [](std::uint32_t l, std::uint32_t r) { return (l & ~kObjectBit) < (r & ~kObjectBit); };
            std::sort(got_sorted.begin(), got_sorted.end(), by_index);
            std::sort(expected_sorted.begin(), expected_sorted.end(), by_index);
            covered_pixels += expected.empty() ? 0 : 1;
            if (counts[y * W + x] != got.size()) ++mismatched;  // counter and routing disagree: never allowed
            else if (got != got_sorted || got_sorted != expected_sorted) {
                if (ambiguous) ++ambiguous_pixels;
                else ++mismatched;
            }
        }
    INFO("pixels with fragments " << covered_pixels << ", centre-on-edge pixels that differ " << ambiguous_pixels);
    CHECK(covered_pixels > W * H / 2);
    CHECK(mismatched == 0);
    CHECK(ambiguous_pixels <= 10);
}
