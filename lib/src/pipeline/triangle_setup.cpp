#include "pipeline/triangle_setup.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "pipeline/surface_raster.hpp"

namespace abcd::detail {

namespace {

// Rounded to a float no larger (smaller) than x: the nearest float moved
// out by one part in 2^23 when it fell on the wrong side (never past the
// next float but one).
float round_down(double x)
{
    const float f = static_cast<float>(x);
    return double(f) <= x ? f : static_cast<float>(double(f) - std::abs(double(f)) * 0x1p-23 - 0x1p-126);
}

float round_up(double x)
{
    const float f = static_cast<float>(x);
    return double(f) >= x ? f : static_cast<float>(double(f) + std::abs(double(f)) * 0x1p-23 + 0x1p-126);
}

// floor and ceil of a value already clamped to a cell's few thousand pixels:
// through an integer, which is several times cheaper than the library's
// calls where the target has no rounding instruction.
double floor_small(double x)
{
    const double i = static_cast<double>(static_cast<long>(x));
    return i > x ? i - 1.0 : i;
}

double ceil_small(double x)
{
    const double i = static_cast<double>(static_cast<long>(x));
    return i < x ? i + 1.0 : i;
}

double cross(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

double norm1(glm::dvec2 v) { return std::abs(v.x) + std::abs(v.y); }

// Where the lines n0 . x = c0 and n1 . x = c1 meet.
glm::dvec2 meet(glm::dvec2 n0, double c0, glm::dvec2 n1, double c1)
{
    const double det = cross(n0, n1);
    return glm::dvec2(c0 * n1.y - c1 * n0.y, n0.x * c1 - n1.x * c0) / det;
}

// How far the drawn triangle's edges lie outside the triangle's, in units
// of their normal n (of any length: the square's reach along n is half
// |n.x| + |n.y|, and a distance of m pixels is m |n|). Stencil routing
// needs every sample of a kept pixel covered: half a pixel square's extent
// covers every pixel whose centre is inside, the full extent every pixel
// the triangle touches (conservative).
// One sample a pixel (the fragment lists) needs the centres of those
// pixels covered only. The margins (1/64, 1/256 px) are above the
// rasteriser's snapping of vertices (1/256 px on llvmpipe) and the float
// rounding of the corners.
double push(glm::dvec2 n, bool conservative, bool single_sample)
{
    const double length = glm::length(n);
    if (single_sample) return (conservative ? 0.5 : 0.0) * norm1(n) + length / 64.0;
    return (conservative ? 1.0 + 1.0 / 64.0 : 0.5) * norm1(n) + length / 256.0;
}

// The drawn triangle of a triangle too sharp or too large to enlarge along
// its edges: one around its box [lo, hi] grown by a pixel and the slack
// (which holds the square of every pixel the triangle touches), clamped to
// the cell.
void cover_box(gpu::Triangle& out, glm::dvec2 lo, glm::dvec2 hi, glm::dvec2 cell)
{
    const double grow = 1.0 + 1.0 / 64.0;
    const glm::dvec2 box_lo = glm::max(lo - grow, glm::dvec2(-grow));
    const glm::dvec2 box_hi = glm::min(hi + grow, cell + grow);
    const glm::dvec2 corners[3] = {
        box_lo, {2.0 * box_hi.x - box_lo.x, box_lo.y}, {box_lo.x, 2.0 * box_hi.y - box_lo.y}};
    for (int k = 0; k < 3; ++k) {
        out.corner[k][0] = static_cast<float>(corners[k].x);
        out.corner[k][1] = static_cast<float>(corners[k].y);
    }
}

}  // namespace

void prepare_triangles(std::span<const Cell> cells, std::span<const SurfaceVertex> vertices, bool conservative,
                       bool single_sample, PreparedTriangles& out)
{
    out.drawn.clear();
    out.rastered.clear();
    const double slack = conservative ? kConservativeSlack : kFastSlack;
    // Per cell: its size and depth in pixels.
    out.cells.clear();
    for (const Cell& c : cells) out.cells.push_back({c.view.width, c.view.height, c.view.depth / c.view.pixel});
    for (std::size_t t = 0; t + 2 < vertices.size(); t += 3) {
        const SurfaceVertex& va = vertices[t];
        const glm::dvec3& cell = out.cells[va.cell];
        const glm::dvec2 size(cell);
        const double depth = cell.z;
        glm::dvec3 v[3] = {{va.x, va.y, va.depth},
                           {vertices[t + 1].x, vertices[t + 1].y, vertices[t + 1].depth},
                           {vertices[t + 2].x, vertices[t + 2].y, vertices[t + 2].depth}};
        const double zmin = std::min({v[0].z, v[1].z, v[2].z}), zmax = std::max({v[0].z, v[1].z, v[2].z});
        const glm::dvec2 lo = glm::min(glm::dvec2(v[0]), glm::min(glm::dvec2(v[1]), glm::dvec2(v[2])));
        const glm::dvec2 hi = glm::max(glm::dvec2(v[0]), glm::max(glm::dvec2(v[1]), glm::dvec2(v[2])));
        // Wholly in front of, behind or beside the cell (written to be false
        // for NaN, which never reaches here: the meshes are checked).
        if (!(zmax >= 0.0 && zmin <= depth && lo.x <= size.x && lo.y <= size.y && hi.x >= 0.0 && hi.y >= 0.0)) continue;
        double area = cross(glm::dvec2(v[1] - v[0]), glm::dvec2(v[2] - v[0]));
        // Edge-on to the view (or so nearly that the depth plane is
        // meaningless): no pixel centre can be inside it, but it touches
        // pixels, at any depth of its range.
        const glm::dvec2 extent = hi - lo;
        const bool edge_on = std::abs(area) <= 1e-6 * glm::dot(extent, extent);
        if (edge_on && !conservative) continue;
        if (area < 0.0) {
            std::swap(v[1], v[2]);
            area = -area;
        }

        gpu::Triangle g{};
        g.id = va.id;
        g.cell = va.cell;
        // Edge lines relative to the cell's centre, where the shader's float
        // products stay below the cell's size (triangle_setup.hpp).
        const glm::dvec2 centre = 0.5 * size;
        const glm::dvec2 p[3] = {glm::dvec2(v[0]) - centre, glm::dvec2(v[1]) - centre, glm::dvec2(v[2]) - centre};
        const double far = std::max({norm1(p[0]), norm1(p[1]), norm1(p[2])});
        // The doubles' own rounding: of the vertices' projection into the
        // cell (relative to their size) and of the products below.
        const double position_error = 8.0 * kDoubleUnit * (far + size.x + size.y);
        // The pixels the box can reach: every pixel whose square, grown by
        // the slack, meets it (conservative), or whose centre it may hold.
        const glm::dvec2 box_lo = glm::max(lo - position_error, glm::dvec2(-4.0));
        const glm::dvec2 box_hi = glm::min(hi + position_error, size + 4.0);
        const double below = conservative ? 1.0 + slack : 0.5 + 1.0 / 64.0;
        const double above = conservative ? slack : 1.0 / 64.0 - 0.5;
        const glm::dvec2 from(std::max(ceil_small(box_lo.x - below), 0.0), std::max(ceil_small(box_lo.y - below), 0.0));
        const glm::dvec2 to(std::min(floor_small(box_hi.x + above), size.x - 1.0),
                            std::min(floor_small(box_hi.y + above), size.y - 1.0));
        if (to.x < from.x || to.y < from.y) continue;
        g.span[0] = static_cast<std::int32_t>(from.x);
        g.span[1] = static_cast<std::int32_t>(from.y);
        g.span[2] = static_cast<std::int32_t>(to.x);
        g.span[3] = static_cast<std::int32_t>(to.y);

        // Each edge's normal (outwards: the triangle is counter-clockwise)
        // and the triangle's extent along it, widened by the
        // doubles' rounding; an extent far beyond the cell's is cut back to
        // just past it, so that the shader's floats stay small.
        const glm::dvec2 reach = 0.5 * size + 2.0;
        glm::dvec2 normal[3];
        double offset[3];
        bool cut = false, misses = false;
        for (int e = 0; e < 3; ++e) {
            // Scaled to a largest component of 1, not to unit length: the
            // tests compare against the square's reach along the normal,
            // which scales with it, and the rounding bound needs components
            // of at most 1; a division is much cheaper than a square root.
            const glm::dvec2 d = p[(e + 1) % 3] - p[e];
            const double largest = std::max(std::abs(d.x), std::abs(d.y));
            normal[e] = largest > 0.0 ? glm::dvec2(d.y, -d.x) * (1.0 / largest) : glm::dvec2(0.0);
            // The edge's own two corners project alike, up to the rounding
            // that position_error bounds: one of them and the opposite one.
            const double own = glm::dot(normal[e], p[e]), opposite = glm::dot(normal[e], p[(e + 2) % 3]);
            offset[e] = own;
            const double widen = position_error * norm1(normal[e]);
            double e_lo = std::min(own, opposite) - widen;
            double e_hi = std::max(own, opposite) + widen;
            const double r = std::abs(normal[e].x) * reach.x + std::abs(normal[e].y) * reach.y;
            if (e_lo > r || e_hi < -r) misses = true;
            if (e_lo < -r - 1.0) e_lo = -r - 1.0, cut = true;
            if (e_hi > r + 1.0) e_hi = r + 1.0, cut = true;
            g.edge[e][0] = static_cast<float>(normal[e].x);
            g.edge[e][1] = static_cast<float>(normal[e].y);
            // Rounded to nearest: within the slack's bound (triangle_setup.hpp).
            g.edge[e][2] = static_cast<float>(e_lo);
            g.edge[e][3] = static_cast<float>(e_hi);
        }
        // Separated from the grown cell along an edge normal: no pixel.
        if (misses) continue;

        // The depth plane, given at the cell's centre from the corner
        // nearest it, and the bound on its error at any pixel of the cell
        // (docs/conservative.md, "Rounding").
        glm::dvec2 gradient(0.0);
        double at_centre = 0.5 * (zmin + zmax);
        double error = 0.5 * (zmax - zmin);
        if (!edge_on) {
            const glm::dvec2 e1 = p[1] - p[0], e2 = p[2] - p[0];
            const double z1 = v[1].z - v[0].z, z2 = v[2].z - v[0].z;
            const double inverse_area = 1.0 / area;
            gradient = glm::dvec2(z1 * e2.y - z2 * e1.y, z2 * e1.x - z1 * e2.x) * inverse_area;
            int ref = 0;
            for (int k = 1; k < 3; ++k)
                if (norm1(p[k]) < norm1(p[ref])) ref = k;
            at_centre = v[ref].z - glm::dot(gradient, p[ref]);
            // Doubles: the gradient's error grows as the triangle thins
            // (kappa), and reaches the centre over |p[ref]|.
            const double kappa = std::max(1.0, 0.5 * (glm::dot(e1, e1) + glm::dot(e2, e2)) * inverse_area);
            const double plane_error =
                16.0 * kDoubleUnit * kappa *
                (std::abs(v[ref].z) + (zmax - zmin) + (norm1(gradient) + 1.0) * (norm1(p[ref]) + size.x + size.y));
            // Floats: the shader's z + g . p over |p| <= size / 2, its
            // half-range and its two sums.
            const double largest = std::abs(at_centre) + std::abs(gradient.x) * (0.5 * size.x + 1.0) +
                                   std::abs(gradient.y) * (0.5 * size.y + 1.0);
            error = 1.001 * (8.0 * kFloatUnit * (largest + norm1(gradient) + 1.0) + plane_error);
        }
        g.plane[0] = static_cast<float>(gradient.x);
        g.plane[1] = static_cast<float>(gradient.y);
        g.plane[2] = static_cast<float>(at_centre);
        g.plane[3] = round_up(error * (1.0 + 4.0 * kFloatUnit));
        // Depths only matter within the cell's [0, depth]; a range cut to
        // just past it keeps every overlap there.
        g.range[0] = round_down(std::max(zmin, -2.0));
        g.range[1] = round_up(std::min(zmax, depth + 2.0));

        const double pixels = (to.x - from.x + 1.0) * (to.y - from.y + 1.0);
        if (single_sample && pixels <= double(gpu::kRasterPixels)) {
            out.rastered.push_back(g);
            continue;
        }
        // Drawn: each edge line pushed outwards (push()), the corners where
        // they meet, unless a sharp corner would push far out or the
        // triangle reaches well past its cell (which keeps every corner's
        // float exact to far below the margins).
        const bool near = lo.x >= -64.0 && lo.y >= -64.0 && hi.x <= size.x + 64.0 && hi.y <= size.y + 64.0;
        bool enlarged = !edge_on && !cut && near;
        glm::dvec2 q[3];
        if (enlarged) {
            double pushed[3];
            for (int e = 0; e < 3; ++e) pushed[e] = offset[e] + push(normal[e], conservative, single_sample);
            for (int k = 0; k < 3; ++k) {
                const int before = (k + 2) % 3;
                q[k] = meet(normal[before], pushed[before], normal[k], pushed[k]);
                if (!(glm::length(q[k] - p[k]) <= 4.0)) enlarged = false;
            }
        }
        if (enlarged) {
            for (int k = 0; k < 3; ++k) {
                g.corner[k][0] = static_cast<float>(q[k].x + centre.x);
                g.corner[k][1] = static_cast<float>(q[k].y + centre.y);
            }
        } else {
            cover_box(g, lo, hi, size);
        }
        out.drawn.push_back(g);
    }
}

}  // namespace abcd::detail
