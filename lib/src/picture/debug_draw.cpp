// abcd::debug_draw: a query's result as lines and triangles for the
// caller's renderer. CPU only: it reads the meshes and the result.
#include "abcd/debug_draw.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "abcd/error.hpp"
#include "abcd/picture.hpp"
#include "pipeline/posed_mesh.hpp"

namespace abcd {

namespace {

using detail::PosedMesh;

void check_pairs(const Result& result, std::size_t triangles_a, std::size_t triangles_b)
{
    for (const TrianglePair& p : result.pairs)
        if (p.a >= triangles_a || p.b >= triangles_b)
            throw InputError("debug_draw: the result's pair (" + std::to_string(p.a) + ", " + std::to_string(p.b) +
                             ") names a triangle the meshes lack");
}

void box_edges(DebugDraw& out, const glm::dvec3& origin, const glm::dvec3 sides[3], const glm::vec3& colour)
{
    // The 12 edges: from each corner with bit k clear along side k.
    for (int corner = 0; corner < 8; ++corner)
        for (int k = 0; k < 3; ++k) {
            if (corner & (1 << k)) continue;
            glm::dvec3 from = origin;
            for (int j = 0; j < 3; ++j)
                if (corner & (1 << j)) from += sides[j];
            out.line(from, from + sides[k], colour);
        }
}

void draw_cell(DebugDraw& out, const ViewCell& cell, int max_lines)
{
    const glm::dvec3 across = cell.u * (cell.pixel_size * cell.width), up = cell.v * (cell.pixel_size * cell.height);
    const glm::dvec3 sides[3] = {across, up, cell.w * cell.depth};
    box_edges(out, cell.origin, sides, palette::kCell);
    // Every k-th line between pixels, so that a fine cell stays within the bound.
    const int lines = std::max(1, max_lines);
    const int step = std::max(1, (cell.width + cell.height + 2 + lines - 1) / lines);
    for (int x = step; x < cell.width; x += step) {
        const glm::dvec3 from = cell.origin + cell.u * (cell.pixel_size * x);
        out.line(from, from + up, palette::kCell);
    }
    for (int y = step; y < cell.height; y += step) {
        const glm::dvec3 from = cell.origin + cell.v * (cell.pixel_size * y);
        out.line(from, from + across, palette::kCell);
    }
}

glm::dvec3 unit_normal(const PosedMesh& mesh, std::uint32_t t)
{
    const glm::uvec3 c = mesh.triangles.span()[t];
    const glm::dvec3 n = glm::cross(mesh.world[c[1]] - mesh.world[c[0]], mesh.world[c[2]] - mesh.world[c[0]]);
    const double length = glm::length(n);
    return length > 0.0 ? n / length : glm::dvec3(0.0);
}

glm::dvec3 centroid(const PosedMesh& mesh, std::uint32_t t)
{
    const glm::uvec3 c = mesh.triangles.span()[t];
    return (mesh.world[c[0]] + mesh.world[c[1]] + mesh.world[c[2]]) / 3.0;
}

// `b` is `a` for self-collision.
void draw(DebugDraw& out, const PosedMesh& a, const PosedMesh& b, bool self, const Result& result,
          const DebugDrawOptions& options)
{
    const glm::vec3 highlight_b = self ? palette::kHighlightA : palette::kHighlightB;
    if (options.triangles) {
        const auto fill = [&](const PosedMesh& mesh, std::vector<std::uint32_t> hit, const glm::vec3& colour) {
            std::sort(hit.begin(), hit.end());
            hit.erase(std::unique(hit.begin(), hit.end()), hit.end());
            for (const std::uint32_t t : hit) {
                const glm::uvec3 c = mesh.triangles.span()[t];
                out.triangle(mesh.world[c[0]], mesh.world[c[1]], mesh.world[c[2]], colour);
            }
        };
        std::vector<std::uint32_t> of_a, of_b;
        for (const TrianglePair& p : result.pairs) {
            of_a.push_back(p.a);
            (self ? of_a : of_b).push_back(p.b);
        }
        fill(a, of_a, palette::kHighlightA);
        if (!self) fill(b, of_b, highlight_b);
    }
    if (options.segments)
        for (const Segment& s : result.segments) out.line(s.a, s.b, palette::kSegment);
    if (options.normals) {
        double length = options.normal_length;
        if (!(length > 0.0) && result.roi) length = glm::length(result.roi->max - result.roi->min) / 10.0;
        const bool given = result.normals.size() == result.pairs.size();
        for (std::size_t k = 0; k < result.pairs.size(); ++k) {
            const TrianglePair& p = result.pairs[k];
            const glm::dvec3 na = given ? result.normals[k].a : unit_normal(a, p.a);
            const glm::dvec3 nb = given ? result.normals[k].b : unit_normal(b, p.b);
            const glm::dvec3 ca = centroid(a, p.a), cb = centroid(b, p.b);
            // A degenerate triangle has no plane and draws no normal.
            if (na != glm::dvec3(0.0)) out.line(ca, ca + na * length, palette::kHighlightA);
            if (nb != glm::dvec3(0.0)) out.line(cb, cb + nb * length, highlight_b);
        }
    }
    if (options.roi && result.roi) {
        const glm::dvec3 extent = result.roi->max - result.roi->min;
        const glm::dvec3 sides[3] = {{extent.x, 0.0, 0.0}, {0.0, extent.y, 0.0}, {0.0, 0.0, extent.z}};
        box_edges(out, result.roi->min, sides, palette::kRoi);
    }
    if (options.cells)
        for (const ViewCell& cell : result.cells) draw_cell(out, cell, options.max_grid_lines);
}

}  // namespace

void debug_draw(DebugDraw& out, const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b,
                const Result& result, const DebugDrawOptions& options)
{
    validate(a, "a");
    validate(b, "b");
    check_pairs(result, a.triangles.size(), b.triangles.size());
    draw(out, PosedMesh(a, pose_a, "a"), PosedMesh(b, pose_b, "b"), false, result, options);
}

void debug_draw_self(DebugDraw& out, const MeshArrays& mesh, const Pose& pose, const Result& result,
                     const DebugDrawOptions& options)
{
    validate(mesh, "mesh");
    check_pairs(result, mesh.triangles.size(), mesh.triangles.size());
    const PosedMesh posed(mesh, pose, "mesh");
    draw(out, posed, posed, true, result, options);
}

}  // namespace abcd
