#include "volume/volume_pass.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "abcd/error.hpp"
#include "gl/gpu_layout.hpp"
#include "pipeline/partition.hpp"
#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

namespace {

int view_axis(const Basis& basis) { return basis.w.x == 1.0 ? 0 : basis.w.y == 1.0 ? 1 : 2; }

// How far along a view's axis an object's triangles are taken. A ray's
// winding number at a depth needs every crossing in front of it, or every
// crossing behind it (past its far side nothing is inside the object):
// forward, from the object's near side to the ROI's far side; backward, from
// the ROI's near side to the object's far side. Whichever takes fewer
// triangles; one of the two objects always starts at the ROI's near side
// (forward, nothing extra) and the other mostly ends before its far side.
struct Reach {
    double start, end;
    bool backward;
};

Reach reach_of(const VolumeObject& object, const Aabb& box, const Aabb& roi, int axis)
{
    const Reach forward{box.lo[axis], roi.hi[axis], false}, backward{roi.lo[axis], box.hi[axis], true};
    if (box.lo[axis] >= roi.lo[axis]) return forward;
    if (box.hi[axis] <= roi.hi[axis]) return backward;
    // Past the ROI both ways: count the triangles each way takes beyond it,
    // those across from the ROI.
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    std::size_t in_front = 0, behind = 0;
    for (const glm::uvec3& t : object.triangles) {
        const glm::dvec3 &p = object.world[t.x], &q = object.world[t.y], &r = object.world[t.z];
        const glm::dvec3 lo = glm::min(p, glm::min(q, r)), hi = glm::max(p, glm::max(q, r));
        if (lo[u] > roi.hi[u] || hi[u] < roi.lo[u] || lo[v] > roi.hi[v] || hi[v] < roi.lo[v]) continue;
        if (hi[axis] < roi.lo[axis]) ++in_front;
        if (lo[axis] > roi.hi[axis]) ++behind;
    }
    return in_front <= behind ? forward : backward;
}

// The world box of `view`'s whole pixels, along its axis from `start` to
// `end`: a triangle touching any pixel square there must reach the GPU, or
// that pixel's gaps are wrong.
Aabb pixel_box(const View& view, int axis, double start, double end)
{
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    Aabb box;
    box.lo = box.hi = view.origin;
    box.hi[u] += view.width * view.pixel;
    box.hi[v] += view.height * view.pixel;
    box.lo[axis] = start;
    box.hi[axis] = end;
    const glm::dvec3 margin = 1e-9 * (glm::abs(box.lo) + glm::abs(box.hi)) + 1e-300;
    return {box.lo - margin, box.hi + margin};
}

// A depth in `view`'s pixels, rounded down (up) to a float.
float depth_down(const View& view, double w, int axis)
{
    return std::nextafter(static_cast<float>((w - view.origin[axis]) / view.pixel), -HUGE_VALF);
}
float depth_up(const View& view, double w, int axis)
{
    return std::nextafter(static_cast<float>((w - view.origin[axis]) / view.pixel), HUGE_VALF);
}

constexpr std::size_t kSampleHeader = 2 * sizeof(std::uint32_t);
// The largest per-pixel bound volume.comp is built with.
constexpr std::uint32_t kMostFragments = 128;

}  // namespace

VolumePass::VolumePass() { check_errors("volume pass set-up"); }

// Every view's drawn triangles, their corners in its pixels as floats, one
// after the other, 12 floats a triangle as volume.comp reads them (the
// corners' x and y first, then the depths), where a fragment's ID points
// (without a load of each corner's index through the meshes). A vertex
// rounds to the same floats in every triangle it is a corner of, so the
// triangles of an edge see that edge alike (volume.comp's centre tests).
void VolumePass::upload(std::size_t views)
{
    std::vector<float>& corners = corners_;
    corners.clear();
    for (std::size_t i = 0; i < views; ++i) {
        triangle_bases_[i] = static_cast<std::uint32_t>(corners.size() / 12);
        const std::vector<SurfaceVertex>& v = view_vertices_[i];
        for (std::size_t t = 0; t + 2 < v.size(); t += 3) {
            for (std::size_t k = 0; k < 3; ++k) {
                corners.push_back(static_cast<float>(v[t + k].x));
                corners.push_back(static_cast<float>(v[t + k].y));
            }
            for (std::size_t k = 0; k < 3; ++k) corners.push_back(static_cast<float>(v[t + k].depth));
            corners.insert(corners.end(), 3, 0.0f);
        }
    }
    triangles_.reserve(corners.size() / 12);
    glNamedBufferSubData(triangles_.id(), 0, static_cast<GLsizeiptr>(corners.size() * sizeof(float)), corners.data());
}

VolumeReport VolumePass::run(const VolumeObject& a, const Aabb& box_a, const VolumeObject& b, const Aabb& box_b,
                             const Aabb& roi, int resolution, bool gradient, double max_bytes)
{
    VolumeReport report;
    // The gradient needs each axis's view for its component; the volume
    // alone, one view, along the ROI's shortest extent (the most pixels
    // across it, as Axis::Auto).
    std::vector<int> axes = {0, 1, 2};
    if (!gradient) axes = {view_axis(view_bases(roi, Axis::Auto, 1).front())};
    std::vector<View> views;
    std::vector<std::uint32_t> backward;
    std::array<std::vector<SurfaceVertex>, 3>& vertices = view_vertices_;
    for (std::size_t i = 0; i < axes.size(); ++i) {
        vertices[i].clear();
        const int k = axes[i];
        const Reach reach_a = reach_of(a, box_a, roi, k), reach_b = reach_of(b, box_b, roi, k);
        Aabb box = roi;
        box.lo[k] = std::min(reach_a.start, reach_b.start);
        box.hi[k] = std::max(reach_a.end, reach_b.end);
        const View view = make_view(box, resolution, axis_basis(k));
        append_surface(a.world, a.triangles, pixel_box(view, k, reach_a.start, reach_a.end), view, 0, vertices[i]);
        append_surface(b.world, b.triangles, pixel_box(view, k, reach_b.start, reach_b.end), view, kObjectBit,
                       vertices[i]);
        // Fragment IDs number the view's drawn triangles, each object's in
        // the order of its triangles (so the lists sort them as before).
        std::vector<std::uint32_t>& ids = view_ids_[i];
        ids.clear();
        for (std::size_t t = 0; 3 * t < vertices[i].size(); ++t) {
            ids.push_back(vertices[i][3 * t].id);
            const std::uint32_t id = (ids.back() & kObjectBit) | static_cast<std::uint32_t>(t);
            for (std::size_t c = 0; c < 3; ++c) vertices[i][3 * t + c].id = id;
        }
        report.views.push_back({view, k, 0.0, 0.0, 0.0, {}});
        backward.push_back((reach_a.backward ? 1u : 0u) | (reach_b.backward ? 2u : 0u));
        views.push_back(view);
    }
    upload(views.size());

    std::vector<glm::ivec2> sizes;
    int side = 1024;
    for (const View& view : views) {
        sizes.emplace_back(view.width, view.height);
        side = std::max({side, view.width, view.height});
    }
    for (const ABufferLayout& layout : partition(sizes, side)) {
        std::vector<Cell> cells;
        std::vector<SurfaceVertex>& drawn = drawn_;
        drawn.clear();
        std::vector<gpu::VolumeCell> gpu_cells;
        for (std::size_t c = 0; c < layout.cells.size(); ++c) {
            const std::size_t k = layout.cells[c];
            const View& view = views[k];
            cells.push_back({layout.corners[c].x, layout.corners[c].y, view});
            for (SurfaceVertex v : vertices[k]) {
                v.cell = static_cast<std::uint32_t>(c);
                drawn.push_back(v);
            }
            gpu_cells.push_back({layout.corners[c].x,
                                 layout.corners[c].y,
                                 view.width,
                                 view.height,
                                 static_cast<float>(view.depth / view.pixel),
                                 triangle_bases_[k],
                                 backward[k],
                                 depth_down(view, roi.lo[axes[k]], axes[k]),
                                 depth_up(view, roi.hi[axes[k]], axes[k]),
                                 {0.0f, 0.0f, 0.0f}});
        }
        const SurfaceReport surface =
            lists_.render(cells, layout.width, layout.height, drawn, true, true, RenderBounds{max_bytes});
        report.triangles += drawn.size() / 3;
        report.fragments += surface.fragments;
        report.max_depth_complexity = std::max(report.max_depth_complexity, surface.max_depth_complexity);

        cells_.reserve(gpu_cells.size());
        glNamedBufferSubData(cells_.id(), 0, static_cast<GLsizeiptr>(gpu_cells.size() * sizeof(gpu::VolumeCell)),
                             gpu_cells.data());
        const std::size_t pixel_count = static_cast<std::size_t>(layout.width) * layout.height;
        pixels_.reserve(pixel_count);
        samples_.reserve(4096);

        // The pass keeps each object's fragments of a pixel in arrays of a
        // size fixed at link time, which llvmpipe pays for in every
        // invocation: the deepest pixel picks the smallest that holds it,
        // from 8 to kMostFragments (deeper pixels are counted as deep).
        const int bound = static_cast<int>(std::clamp<std::uint32_t>(
            std::bit_ceil(std::max<std::uint32_t>(surface.max_depth_complexity, 1)), 8, kMostFragments));
        const GLuint program =
            programs_
                .get("abcd intersection volume", {"volume.comp"},
                     lists_.read_defines() + "#define GRADIENT " + std::string(gradient ? "1" : "0") +
                         "\n#define MAX_FRAGMENTS " + std::to_string(bound) + "\n")
                .id();
        lists_.bind_for_reading(program);
        glProgramUniform1i(program, uniform(program, "u_height"), layout.height);
        glProgramUniform1ui(program, uniform(program, "u_canary"), 2u);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kVolumeCells, cells_.id());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kVolumeTriangles, triangles_.id());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kVolumePixels, pixels_.id());
        glUseProgram(program);
        std::uint32_t header[2] = {0, 0};
        for (;;) {
            const GLuint zeros[2] = {0, 0};
            glClearNamedBufferSubData(samples_.id(), GL_RG32UI, 0, kSampleHeader, GL_RG_INTEGER, GL_UNSIGNED_INT,
                                      zeros);
            // Without the gradient the shader has no samples to write.
            if (gradient)
                glProgramUniform1ui(program, uniform(program, "u_sample_capacity"),
                                    static_cast<GLuint>(samples_.capacity()));
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, gpu::kVolumeSamples, samples_.id());
            glDispatchCompute(static_cast<GLuint>((layout.width + 7) / 8), static_cast<GLuint>((layout.height + 7) / 8),
                              1);
            glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
            glGetNamedBufferSubData(samples_.id(), 0, kSampleHeader, header);
            if (header[0] <= samples_.capacity()) break;
            // Samples past the buffer were not written: a buffer that holds
            // them all, and the pass again (its sums are the same).
            samples_.reserve(header[0]);
        }
        std::vector<glm::vec4>& results = results_;
        results.resize(pixel_count);
        glGetNamedBufferSubData(pixels_.id(), 0, static_cast<GLsizeiptr>(pixel_count * sizeof(glm::vec4)),
                                results.data());
        std::vector<glm::uvec2>& samples = samples_read_;
        samples.resize(header[0]);
        if (!samples.empty())
            glGetNamedBufferSubData(samples_.id(), kSampleHeader,
                                    static_cast<GLsizeiptr>(samples.size() * sizeof(glm::uvec2)), samples.data());
        check_errors("volume pass");

        for (std::size_t c = 0; c < layout.cells.size(); ++c) {
            ViewVolume& out = report.views[layout.cells[c]];
            const View& view = out.view;
            const glm::ivec2 corner = layout.corners[c];
            const double depth = view.depth / view.pixel;
            double lower = 0.0, upper = 0.0, estimate = 0.0, rounding = 0.0;
            for (int y = 0; y < view.height; ++y) {
                for (int x = 0; x < view.width; ++x) {
                    const glm::vec4 r = results[std::size_t(corner.y + y) * layout.width + std::size_t(corner.x + x)];
                    std::uint32_t bits = 0;
                    std::memcpy(&bits, &r.w, sizeof bits);
                    const std::uint32_t flags = bits & 0xFFu;
                    if (flags & kVolumeDeep) ++report.deep_pixels;
                    if (flags & kVolumeLost) ++report.lost_pixels;
                    if (flags & kVolumeUnsettled) ++report.unsettled_pixels;
                    if (flags & kVolumeCovered) ++report.covered_pixels;
                    lower += r.x;
                    upper += r.y;
                    estimate += r.z;
                    // Each piece's length and its sum rounded in floats: two
                    // units of the depth's last place a piece.
                    rounding += double((bits >> 8) + 1) * depth * 0x1p-21;
                }
            }
            const double cube = view.pixel * view.pixel * view.pixel;
            out.lower = std::max(0.0, (lower - rounding) * cube);
            out.upper = (upper + rounding) * cube;
            out.estimate = estimate * cube;
        }
        for (const glm::uvec2& s : samples) {
            // A cut pixel's samples may stand on cut loops.
            std::uint32_t bits = 0;
            std::memcpy(&bits, &results[s.x].w, sizeof bits);
            if (bits & kVolumeCut) continue;
            const int x = static_cast<int>(s.x % std::uint32_t(layout.width));
            const int y = static_cast<int>(s.x / std::uint32_t(layout.width));
            for (std::size_t c = 0; c < layout.cells.size(); ++c) {
                const View& view = views[layout.cells[c]];
                const glm::ivec2 at = glm::ivec2(x, y) - layout.corners[c];
                if (at.x < 0 || at.y < 0 || at.x >= view.width || at.y >= view.height) continue;
                report.views[layout.cells[c]].samples.emplace_back(static_cast<std::uint32_t>(at.y * view.width + at.x),
                                                                   view_ids_[layout.cells[c]][s.y & ~kObjectBit]);
                break;
            }
        }
    }
    for (ViewVolume& v : report.views)
        std::sort(v.samples.begin(), v.samples.end(),
                  [](glm::uvec2 p, glm::uvec2 q) { return p.x != q.x ? p.x < q.x : p.y < q.y; });
    return report;
}

}  // namespace abcd::detail
