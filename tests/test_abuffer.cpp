// Stencil routing and surface buffering, checked against independent counts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "gl_fixture.hpp"
#include "inspect.hpp"
#include "pipeline/abuffer.hpp"
#include "pipeline/fragment_lists.hpp"
#include "pipeline/pcs.hpp"
#include "pipeline/stencil_routing.hpp"
#include "pipeline/triangle_setup.hpp"
#include "poses.hpp"
#include "reference.hpp"
#include "views.hpp"

using namespace abcd;
using namespace abcd::detail;

namespace {

void add_triangle(std::vector<SurfaceVertex>& out, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c, std::uint32_t id)
{
    for (const auto& p : {a, b, c})
        out.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), id});
}

// The CPU's view of one pixel centre against one prepared triangle, in
// double precision: certainly inside (every edge and the ROI's depth bounds
// at least `tol` away), and possibly inside (within `tol` of them), where
// float rounding on the GPU may decide either way.
struct Coverage {
    bool certain = false;
    bool possible = false;
};

Coverage cover(const SurfaceVertex* t, double px, double py, double depth_max)
{
    const double tol = 2e-3;  // pixels, and depth units relative to the ROI's depth
    const glm::dvec3 p[3] = {{t[0].x, t[0].y, t[0].depth}, {t[1].x, t[1].y, t[1].depth}, {t[2].x, t[2].y, t[2].depth}};
    const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    if (area == 0.0) return {};
    const double sign = area > 0 ? 1.0 : -1.0;
    double nearest = std::numeric_limits<double>::max();
    for (int e = 0; e < 3; ++e) {
        const glm::dvec3 a = p[e], b = p[(e + 1) % 3];
        nearest = std::min(nearest, sign * ((b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)) /
                                        std::hypot(b.x - a.x, b.y - a.y));
    }
    const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double d = p[0].z - (n.x * (px - p[0].x) + n.y * (py - p[0].y)) / n.z;
    const double depth_tol = tol * (1.0 + depth_max);
    const double inside_depth = std::min(d, depth_max - d);
    return {nearest > tol && inside_depth > depth_tol, nearest > -tol && inside_depth > -depth_tol};
}

// The same for conservative coverage: the pixel square meets the triangle
// (separating axes, as the shader does), and the triangle's depth range over
// the pixel (its whole range if edge-on) meets the ROI's.
Coverage touch(const SurfaceVertex* t, double px, double py, double depth_max)
{
    // The shader grows the square by the slack: up to sqrt(2) times that along a normal.
    const double tol = 1.5 * kConservativeSlack;
    const glm::dvec3 p[3] = {{t[0].x, t[0].y, t[0].depth}, {t[1].x, t[1].y, t[1].depth}, {t[2].x, t[2].y, t[2].depth}};
    const glm::dvec2 c{px, py};
    glm::dvec2 lo(1e300), hi(-1e300);
    for (const auto& v : p) {
        lo = glm::min(lo, glm::dvec2(v));
        hi = glm::max(hi, glm::dvec2(v));
    }
    // The largest separation along any axis (negative: overlap).
    double gap = std::max({lo.x - (c.x + 0.5), (c.x - 0.5) - hi.x, lo.y - (c.y + 0.5), (c.y - 0.5) - hi.y});
    for (int e = 0; e < 3; ++e) {
        const glm::dvec2 d = glm::dvec2(p[(e + 1) % 3]) - glm::dvec2(p[e]);
        const double length = std::hypot(d.x, d.y);
        if (length == 0.0) continue;
        const glm::dvec2 n{-d.y / length, d.x / length};
        const double reach = 0.5 * (std::abs(n.x) + std::abs(n.y));
        double t0 = 1e300, t1 = -1e300;
        for (const auto& v : p) {
            t0 = std::min(t0, glm::dot(n, glm::dvec2(v) - c));
            t1 = std::max(t1, glm::dot(n, glm::dvec2(v) - c));
        }
        gap = std::max({gap, t0 - reach, -reach - t1});
    }
    const double zmin = std::min({p[0].z, p[1].z, p[2].z}), zmax = std::max({p[0].z, p[1].z, p[2].z});
    const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    // The depth interval over the pixel: the shader's (widened by its slack
    // for "possible", not for "certain").
    auto depth_gap = [&](double reach) {
        double z0 = zmin, z1 = zmax;
        if (std::abs(area) > 1e-6 * glm::dot(hi - lo, hi - lo)) {
            const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
            const glm::dvec2 g{-n.x / n.z, -n.y / n.z};
            const double d = p[0].z + g.x * (px - p[0].x) + g.y * (py - p[0].y);
            const double r = reach * (std::abs(g.x) + std::abs(g.y));
            z0 = std::clamp(d - r, zmin, zmax);
            z1 = std::clamp(d + r, zmin, zmax);
        }
        return std::max(z0 - depth_max, -z1);
    };
    const double depth_tol = tol * (1.0 + depth_max);
    return {gap < -tol && depth_gap(0.5) < -depth_tol,
            gap < tol && depth_gap(0.5 + 2 * kConservativeSlack) < depth_tol};
}

struct CpuCheck {
    std::size_t mismatched = 0;  ///< pixels whose fragments are not what the CPU allows
    std::size_t ambiguous = 0;   ///< pixels with a centre within float rounding of an edge (allowed either way)
    std::size_t covered = 0;     ///< pixels the CPU finds any fragment at
    int passes = 0;
};

// Fragments by triangle ID: primitive order where the test's IDs grow with
// the primitive.
bool by_id(const Fragment& l, const Fragment& r) { return l.id < r.id; }

// The order of a run of the fragment lists: object 0's fragments, then
// object 1's, each by depth (the interval's lower end), ties by ID.
bool in_list_order(const std::vector<Fragment>& run)
{
    return std::is_sorted(run.begin(), run.end(), [](const Fragment& l, const Fragment& r) {
        const bool l1 = (l.id & kObjectBit) != 0, r1 = (r.id & kObjectBit) != 0;
        if (l1 != r1) return r1;
        return l.lo < r.lo || (l.lo == r.lo && l.id < r.id);
    });
}

// Renders `vertices` and checks every pixel's captured fragments against a
// double-precision rasterization of pixel centres (no slope widening): each
// triangle certainly over the centre is there, nothing that cannot be over it
// is, in primitive (arrival) order for stencil routing, in their own order
// for the lists (in_list_order), and the counter agrees with the layers.
CpuCheck against_cpu(ABuffer& abuffer, const View& view, const std::vector<SurfaceVertex>& vertices,
                     bool conservative = false)
{
    const auto report = test::render(abuffer, view, vertices, false, 63, conservative);
    REQUIRE(report.overflowed_pixels == 0);
    const auto pixels = Inspect::fragments(abuffer);
    const auto counts = abuffer.read_counts();
    const int W = view.width, H = view.height;
    // Per pixel, the triangles possibly over its centre in primitive order
    // (each triangle visits only the pixels of its bounding box).
    struct Candidate {
        std::uint32_t id;
        bool certain;
    };
    std::vector<std::vector<Candidate>> candidates(static_cast<std::size_t>(W) * H);
    std::vector<char> ambiguous(candidates.size(), 0);
    for (std::size_t t = 0; t < vertices.size(); t += 3) {
        double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
        for (std::size_t k = t; k < t + 3; ++k) {
            lo_x = std::min(lo_x, double(vertices[k].x));
            lo_y = std::min(lo_y, double(vertices[k].y));
            hi_x = std::max(hi_x, double(vertices[k].x));
            hi_y = std::max(hi_y, double(vertices[k].y));
        }
        const int x0 = std::max(0, int(std::floor(lo_x)) - 1), x1 = std::min(W - 1, int(std::ceil(hi_x)) + 1);
        const int y0 = std::max(0, int(std::floor(lo_y)) - 1), y1 = std::min(H - 1, int(std::ceil(hi_y)) + 1);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const Coverage c = conservative ? touch(&vertices[t], x + 0.5, y + 0.5, view.depth / view.pixel)
                                                : cover(&vertices[t], x + 0.5, y + 0.5, view.depth / view.pixel);
                if (!c.possible) continue;
                candidates[y * W + x].push_back({vertices[t].id, c.certain});
                if (!c.certain) ambiguous[y * W + x] = 1;
            }
    }
    std::map<std::uint32_t, std::size_t> primitive_of;
    for (std::size_t t = 0; t < vertices.size(); t += 3) primitive_of[vertices[t].id] = t / 3;
    CpuCheck check;
    check.passes = report.passes;
    for (std::size_t p = 0; p < candidates.size(); ++p) {
        auto got = pixels[p];
        bool ok = counts[p] == got.size();
        // The lists hold a pixel in their own order: check it, then compare
        // in primitive order.
        if (abuffer.kind() == ABufferKind::Lists) {
            ok = ok && in_list_order(got);
            std::sort(got.begin(), got.end(), [&](const Fragment& l, const Fragment& r) {
                return primitive_of.at(l.id) < primitive_of.at(r.id);
            });
        }
        bool any = false;
        std::size_t next = 0;  // position in `got`
        for (const Candidate& c : candidates[p]) {
            any = any || c.certain;
            const bool present = next < got.size() && got[next].id == c.id;
            if (present) ++next;
            if (c.certain && !present) ok = false;
        }
        ok = ok && next == got.size();  // nothing that cannot be there, nothing out of order
        check.covered += any ? 1 : 0;
        check.ambiguous += ambiguous[p];
        check.mismatched += ok ? 0 : 1;
    }
    return check;
}

// Bytes of every buffer and texture alive in the current context, from GL's
// own sizes: each texture's level 0 by its extent, samples and component
// bits. Names count up from 1, so a young context holds none past 65,535.
std::uint64_t gl_bytes()
{
    std::uint64_t bytes = 0;
    for (GLuint name = 1; name < 65536; ++name) {
        if (glIsBuffer(name)) {
            GLint64 size = 0;
            glGetNamedBufferParameteri64v(name, GL_BUFFER_SIZE, &size);
            bytes += static_cast<std::uint64_t>(size);
        }
        if (glIsTexture(name)) {
            const auto level = [&](GLenum what) {
                GLint value = 0;
                glGetTextureLevelParameteriv(name, 0, what, &value);
                return static_cast<std::uint64_t>(value);
            };
            std::uint64_t bits = 0;
            for (GLenum size : {GL_TEXTURE_RED_SIZE, GL_TEXTURE_GREEN_SIZE, GL_TEXTURE_BLUE_SIZE, GL_TEXTURE_ALPHA_SIZE,
                                GL_TEXTURE_DEPTH_SIZE, GL_TEXTURE_STENCIL_SIZE})
                bits += level(size);
            bytes += level(GL_TEXTURE_WIDTH) * level(GL_TEXTURE_HEIGHT) * level(GL_TEXTURE_DEPTH) *
                     std::max<std::uint64_t>(level(GL_TEXTURE_SAMPLES), 1) * bits / 8;
        }
    }
    check_errors("summing the context's storage");
    return bytes;
}

// The quick-start pair (the bunny, and a copy turned and moved), posed, with
// their ROI; surface(view) gives both meshes' triangles in it for that view.
struct BunnyPair {
    std::vector<glm::dvec3> a, b;
    Aabb roi;
    std::vector<SurfaceVertex> surface(const View& view) const
    {
        const Mesh& bunny = test::mesh(test::data("bunny.obj"));
        std::vector<SurfaceVertex> vertices;
        append_surface(a, bunny.triangles, roi, view, 0, vertices);
        append_surface(b, bunny.triangles, roi, view, kObjectBit, vertices);
        return vertices;
    }
};

BunnyPair bunny_pair()
{
    const Mesh& bunny = test::mesh(test::data("bunny.obj"));
    const Pose pose_b =
        test::fit(bunny, test::box(bunny).diagonal(), test::box(bunny).centre() + glm::dvec3(0.3, 0.05, 0.1), 40.0);
    BunnyPair pair{test::world_positions(bunny, Pose(1.0)), test::world_positions(bunny, pose_b), {}};
    pair.roi = *overlap(bounds(pair.a), bounds(pair.b));
    return pair;
}

}  // namespace

TEST_CASE("stencil routing puts the n-th fragment of a pixel in sample n-1 over passes", "[abuffer]")
{
    test::context();
    StencilRouting abuffer;
    const int K = abuffer.samples();
    REQUIRE(K >= 2);
    const int W = 37, H = 23;
    const int layers = 3 * K + 1;  // depth complexity above three times K: four passes
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {-5, -5, l + 0.5}, {3 * W, -5, l + 0.5}, {-5, 3 * H, l + 0.5},
                     static_cast<std::uint32_t>(l) | (l % 2 ? kObjectBit : 0u));

    const auto report = test::render(abuffer, test::window_cell(W, H, layers + 1.0), vertices, true, 16);
    CHECK(report.passes == (layers + K - 1) / K);
    CHECK(report.max_depth_complexity == static_cast<std::uint32_t>(layers));
    CHECK(report.fragments == static_cast<std::uint64_t>(layers) * W * H);
    CHECK(report.overflowed_pixels == 0);

    const auto pixels = detail::Inspect::fragments(abuffer);
    REQUIRE(pixels.size() == static_cast<std::size_t>(W * H));
    std::size_t wrong = 0;
    for (const auto& fragments : pixels) {
        if (fragments.size() != static_cast<std::size_t>(layers)) {
            ++wrong;
            continue;
        }
        for (int n = 0; n < layers; ++n)
            if ((fragments[n].id & ~kObjectBit) != static_cast<std::uint32_t>(n) || fragments[n].lo != Approx(n + 0.5))
                ++wrong;
    }
    CHECK(wrong == 0);

    // The stencil after the last pass: sample i started at i + 2 + K*(P-1)
    // and every fragment decremented it, down to 0 at most.
    const auto stencil = detail::Inspect::stencil(abuffer);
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
    StencilRouting abuffer;
    const int K = abuffer.samples();
    const int W = 16, H = 16, layers = 3 * K + 1;
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {-5, -5, l + 0.5}, {3 * W, -5, l + 0.5}, {-5, 3 * H, l + 0.5},
                     static_cast<std::uint32_t>(l));
    const auto report = test::render(abuffer, test::window_cell(W, H, layers + 1.0), vertices, true, 2);
    CHECK(report.passes == 2);
    CHECK(report.overflowed_pixels == static_cast<std::uint64_t>(W * H));
    CHECK(report.fragments_captured == static_cast<std::uint64_t>(2 * K * W * H));
    const auto pixels = detail::Inspect::fragments(abuffer);
    for (const auto& fragments : pixels) {
        REQUIRE(fragments.size() == static_cast<std::size_t>(2 * K));
        for (int n = 0; n < 2 * K; ++n) REQUIRE(fragments[n].id == static_cast<std::uint32_t>(n));
    }
}

TEST_CASE("every pixel captures exactly the triangles whose closed area holds its centre (or, conservative, "
          "touches it)",
          "[abuffer]")
{
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind));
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
        if (t % 7 == 0) c = a + (b - a) * 0.5 + glm::dvec3(0.01, -0.02, 0.3);  // sliver
        if (t % 13 == 0) {                                                     // vertices on pixel centres and edges
            b = glm::dvec3(std::floor(b.x) + 0.5, std::floor(b.y), b.z);
            c = glm::dvec3(std::floor(c.x), std::floor(c.y) + 0.5, c.z);
        }
        add_triangle(vertices, a, b, c, t | (t % 2 ? kObjectBit : 0u));
    }
    // Two of the 400 share an edge exactly, so centres on it go to both.
    add_triangle(vertices, {3, 3, 1}, {40, 30, 2}, {3, 30, 3}, 400);
    add_triangle(vertices, {3, 3, 1}, {40, 3, 2}, {40, 30, 2}, 401 | kObjectBit);

    // Edge-on to the view: collinear in x, y, spread in depth.
    for (std::uint32_t t = 402; t < 420; ++t) {
        const glm::dvec3 a{pos(rng), pos(rng), z(rng)};
        const glm::dvec3 d{size(rng) * 20 - 10, size(rng) * 20 - 10, 0};
        add_triangle(vertices, a, a + d + glm::dvec3(0, 0, z(rng) - a.z), a + 0.5 * d + glm::dvec3(0, 0, 1.0), t);
    }
    for (bool conservative : {false, true}) {
        const auto check = against_cpu(*abuffer, test::window_cell(W, H, depth), vertices, conservative);
        INFO((conservative ? "conservative" : "fast")
             << ": pixels with fragments " << check.covered << ", with a centre on an edge " << check.ambiguous);
        CHECK(check.covered > static_cast<std::size_t>(W * H / 2));
        CHECK(check.mismatched == 0);
    }
}

TEST_CASE("on two real meshes every pixel, silhouettes and the ROI's edge included, holds what a CPU rasterizer finds",
          "[abuffer]")
{
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind));
    const BunnyPair pair = bunny_pair();
    for (int resolution : {64, 200}) {
        const View view = test::axis_view(pair.roi, resolution, Axis::Auto);
        const std::vector<SurfaceVertex> vertices = pair.surface(view);
        for (bool conservative : {false, true}) {
            const auto check = against_cpu(*abuffer, view, vertices, conservative);
            INFO(resolution << " px, " << (conservative ? "conservative" : "fast") << ": pixels with fragments "
                            << check.covered << ", with a centre on an edge " << check.ambiguous << ", passes "
                            << check.passes);
            // Stencil routing: the deepest pixel needs more than K; lists: one
            // pass, or two where the first render outgrew the record buffer.
            if (kind == ABufferKind::Stencil)
                CHECK(check.passes >= 2);
            else
                CHECK(check.passes <= 2);
            CHECK(check.covered > static_cast<std::size_t>(view.width * view.height / 3));
            CHECK(check.mismatched == 0);
        }
    }
}

TEST_CASE("both A-buffers hold the same fragments in every pixel, and lists take one pass at any depth", "[abuffer]")
{
    test::context();
    const auto stencil = ABuffer::make(ABufferKind::Stencil), lists = ABuffer::make(ABufferKind::Lists);
    const BunnyPair pair = bunny_pair();
    const auto same = [](const Fragment& l, const Fragment& r) {
        return l.id == r.id && std::bit_cast<std::uint32_t>(l.lo) == std::bit_cast<std::uint32_t>(r.lo) &&
               std::bit_cast<std::uint32_t>(l.hi) == std::bit_cast<std::uint32_t>(r.hi) && l.cell == r.cell;
    };
    for (const bool conservative : {false, true}) {
        const View view = test::axis_view(pair.roi, 96, Axis::Auto);
        const std::vector<SurfaceVertex> vertices = pair.surface(view);
        const auto routed = test::render(*stencil, view, vertices, true, 63, conservative);
        const auto listed = test::render(*lists, view, vertices, true, 63, conservative);
        INFO((conservative ? "conservative" : "fast") << ", deepest pixel " << routed.max_depth_complexity);
        CHECK(routed.passes > 2);
        CHECK(listed.passes <= 2);  // one, and one more if the record buffer had to grow
        CHECK(test::render(*lists, view, vertices, true, 63, conservative).passes == 1);  // it has grown now
        CHECK(listed.fragments == routed.fragments);
        CHECK(listed.max_depth_complexity == routed.max_depth_complexity);
        CHECK(listed.fragments_captured == listed.fragments);
        // The same fragments, bit for bit: stencil routing's in primitive
        // order (the IDs grow with it here), the lists' in their own.
        auto a = Inspect::fragments(*stencil), b = Inspect::fragments(*lists);
        REQUIRE(a.size() == b.size());
        std::size_t differ = 0, unordered = 0;
        for (std::size_t p = 0; p < a.size(); ++p) {
            unordered += std::is_sorted(a[p].begin(), a[p].end(), by_id) ? 0 : 1;
            unordered += in_list_order(b[p]) ? 0 : 1;
            std::sort(b[p].begin(), b[p].end(), by_id);
            differ += a[p].size() == b[p].size() && std::equal(a[p].begin(), a[p].end(), b[p].begin(), same) ? 0 : 1;
        }
        CHECK(unordered == 0);
        CHECK(differ == 0);
    }
}

TEST_CASE("fragment lists make room for no more records than the triangles' pixel boxes hold", "[abuffer]")
{
    // Two triangles well inside each pixel, on 4 layers: each touches one
    // pixel square, so its box is one pixel, where the first render's rule
    // of thumb alone (16 records a triangle) would reserve 16.
    test::context();
    FragmentLists lists;
    const int W = 64, H = 64, layers = 4;
    std::vector<SurfaceVertex> vertices;
    std::uint32_t id = 0;
    for (int l = 0; l < layers; ++l)
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const double z = l + 0.5;
                add_triangle(vertices, {x + 0.2, y + 0.2, z}, {x + 0.8, y + 0.2, z}, {x + 0.2, y + 0.8, z}, id++);
                add_triangle(vertices, {x + 0.8, y + 0.3, z}, {x + 0.8, y + 0.8, z}, {x + 0.3, y + 0.8, z}, id++);
            }
    const Cell cell{0, 0, test::window_cell(W, H, layers + 1.0)};
    const auto report = lists.render({&cell, 1}, W, H, vertices, true, true, RenderBounds{});
    const std::uint64_t triangles = vertices.size() / 3;
    CHECK(report.fragments == triangles);
    // Drawn once: the room was there from the start.
    CHECK(report.passes == 1);
    CHECK(Inspect::record_capacity(lists) == triangles);
}

TEST_CASE("fragment lists under a memory bound keep a prefix and count every pixel that lost fragments", "[abuffer]")
{
    test::context();
    FragmentLists lists;
    const int W = 16, H = 16, layers = 9;
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {-5, -5, l + 0.5}, {3 * W, -5, l + 0.5}, {-5, 3 * H, l + 0.5},
                     static_cast<std::uint32_t>(l));
    const Cell cell{0, 0, test::window_cell(W, H, layers + 1.0)};
    // Room for the first 100 pixels (row-major) and 4 fragments of the next:
    // the memory arithmetic's bytes for that many.
    const std::uint64_t room = 100 * layers + 4;
    const RenderBounds bounds{double(lists.memory_bytes(W, H, room, false, layers, 1))};
    const auto report = lists.render({&cell, 1}, W, H, vertices, true, false, bounds);
    CHECK(report.passes == 2);
    CHECK(report.fragments == static_cast<std::uint64_t>(layers * W * H));
    CHECK(report.fragments_captured == room);
    CHECK(report.overflowed_pixels == static_cast<std::uint64_t>(W * H - 100));
    REQUIRE(report.cells.size() == 1);
    CHECK(report.cells[0].fragments_captured == room);
    const auto pixels = Inspect::fragments(lists);
    for (std::size_t p = 0; p < pixels.size(); ++p)
        REQUIRE(pixels[p].size() == (p < 100 ? layers : p == 100 ? 4u : 0u));
}

TEST_CASE("large cells and triangles are counted and routed in full, past llvmpipe's loop budget", "[abuffer]")
{
    // One 1024 x 1024 cell: a triangle over all of it, and 3K + 1 layers of
    // small triangles in its far corner. Counting a cell's pixels, and the
    // stencil routing's culling scan over the big triangle's box, both loop
    // over a million pixels, where llvmpipe ends a shader's loops after
    // 65,535 iterations without a word.
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind));
    const int W = 1024, H = 1024, layers = 3 * 4 + 1;
    // The big one last: in the corner it is fragment 14, in stencil
    // routing's fourth pass, which draws it only if the scan of its box finds
    // the corner.
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {W - 3.0, H - 3.0, l + 1.5}, {W + 1.0, H - 3.0, l + 1.5}, {W - 3.0, H + 1.0, l + 1.5},
                     static_cast<std::uint32_t>(l + 1) | kObjectBit);
    add_triangle(vertices, {-5, -5, 0.5}, {3 * W, -5, 0.5}, {-5, 3 * H, 0.5}, 0);
    const auto report = test::render(*abuffer, test::window_cell(W, H, layers + 2.0), vertices, false, 16);
    CHECK(report.fragments == static_cast<std::uint64_t>(W) * H + layers * 8u);  // 8 pixel centres each
    CHECK(report.max_depth_complexity == static_cast<std::uint32_t>(layers + 1));
    CHECK(report.fragments_captured == report.fragments);
    const auto pixels = Inspect::fragments(*abuffer);
    const auto& corner = pixels[static_cast<std::size_t>(H - 2) * W + (W - 2)];  // one of the 8
    REQUIRE(corner.size() == static_cast<std::size_t>(layers + 1));
    // The big triangle last in draw order (stencil routing), first in depth
    // order (the lists).
    CHECK((kind == ABufferKind::Stencil ? corner.back() : corner.front()).id == 0u);
}

TEST_CASE("the setup's rounding bound: a triangle 1e8 px across that touches a far pixel at one corner keeps it",
          "[abuffer][promise]")
{
    // Pixel (W-1, H-1) of a cell as wide as the A-buffer allows, as far
    // from the cell's centre as a pixel can be (where the shader's float
    // products err most, docs/conservative.md "Rounding"), touched only at
    // its corner (W-1, H) by the edge x - y = W-1-H of a triangle whose
    // corners lie 1e8 px away. Moved five times the slack away the triangle
    // must not reach the pixel; at half the slack it still may.
    test::context();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    const auto abuffer = ABuffer::make(kind);
    INFO(name(kind));
    const int W = 4096, H = 8;
    const double L = 1e8;
    const double far = 5 * kConservativeSlack;
    for (const double away : {0.0, kConservativeSlack / 2, far}) {
        INFO("moved " << away << " px away");
        const glm::dvec2 c = glm::dvec2(W - 1, H) + away * glm::dvec2(-1, 1) / std::sqrt(2.0);
        std::vector<SurfaceVertex> vertices;
        const glm::dvec2 a = c + L * glm::dvec2(1, 1), b = c - L * glm::dvec2(1, 1), d = c + L * glm::dvec2(-1, 1);
        vertices.push_back({a.x, a.y, 4.0, 7u});
        vertices.push_back({b.x, b.y, 4.0, 7u});
        vertices.push_back({d.x, d.y, 4.0, 7u});
        test::render(*abuffer, test::window_cell(W, H, 8.0), vertices, false, 63, true);
        const auto counts = abuffer->read_counts();
        const std::uint32_t corner = counts[static_cast<std::size_t>(H - 1) * W + (W - 1)];
        if (away == 0.0) CHECK(corner == 1u);
        if (away == far) CHECK(corner == 0u);
        // Its neighbour to the left is inside by a whole pixel's diagonal.
        CHECK(counts[static_cast<std::size_t>(H - 1) * W + (W - 3)] == 1u);
    }
}

TEST_CASE("each A-buffer's memory arithmetic counts every texture and buffer it allocates, and its bound is exact",
          "[abuffer]")
{
    // A context of its own: every GL object made after `before` is the A-buffer's.
    const Context own = Context::create();
    auto kind = GENERATE(ABufferKind::Stencil, ABufferKind::Lists);
    INFO(name(kind));
    const std::uint64_t before = gl_bytes();
    const auto abuffer = ABuffer::make(kind);
    // Sides of whole 64s: stencil routing rounds its sides up to those.
    const int W = 64, H = 64, layers = 9;
    std::vector<SurfaceVertex> vertices;
    for (int l = 0; l < layers; ++l)
        add_triangle(vertices, {-5, -5, l + 0.5}, {3 * W, -5, l + 0.5}, {-5, 3 * H, l + 0.5},
                     static_cast<std::uint32_t>(l) | (l % 2 ? kObjectBit : 0u));
    const Cell cell{0, 0, test::window_cell(W, H, layers + 1.0)};
    const std::uint64_t fragments = std::uint64_t(layers) * W * H;
    // What holding every fragment takes, by the A-buffer's own arithmetic.
    std::uint64_t need = 0;
    if (const auto* routing = dynamic_cast<const StencilRouting*>(abuffer.get()))
        need = routing->memory_bytes(W, H, (layers + routing->samples() - 1) / routing->samples(), layers, 1);
    else
        need = dynamic_cast<const FragmentLists&>(*abuffer).memory_bytes(W, H, fragments, false, layers, 1);

    const auto full = abuffer->render({&cell, 1}, W, H, vertices, false, false, RenderBounds{double(need)});
    CHECK(full.fragments_captured == fragments);
    CHECK_FALSE(full.short_of_memory);
    CHECK(gl_bytes() - before == need);

    const auto tight = abuffer->render({&cell, 1}, W, H, vertices, false, false, RenderBounds{double(need) - 1});
    CHECK(tight.short_of_memory);
    CHECK(tight.overflowed_pixels > 0);
    CHECK(tight.fragments_captured < fragments);
    // The lists give back what a lowered bound no longer allows.
    if (kind == ABufferKind::Lists) CHECK(gl_bytes() - before <= need - 1);
}
