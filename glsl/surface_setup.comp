// Surface buffering, once per triangle and query (the passes then only
// rasterise). Stencil routing needs every fragment to cover all of a pixel's
// samples or none: a pixel that a triangle covers only partly would decrement
// only some stencils and break the routing. So each triangle is enlarged
// until it covers whole pixels, and the fragment shader decides per whole
// pixel (centre inside the original triangle, or in conservative mode the
// triangle touching the pixel) from flat copies of the original. Exactly one triangle is drawn per input triangle: strips or fans
// would split pixels along their inner edges. Done in a compute shader rather
// than a geometry shader so that the work is not repeated in every pass
// (llvmpipe spent about 1 us per triangle and pass in a geometry shader).
// For the fragment lists (RASTER 1) the setup runs once per recording pass
// and rasterises the triangles whose box in pixels is small itself, with the
// fragment shader's own per-pixel decision (surface_pixel.glsl) and write
// (list_write.glsl): on llvmpipe a small triangle drawn costs its vertex
// stage, setup, binning and a fragment shader run over every 4x4 block it
// touches, several times what a loop over its few pixels costs here. The
// others go to a draw list that the pass draws indirectly, so that neither
// those nor the culled ones pay for the vertex and binning stages.
// Link-time constants: CONSERVATIVE (0 or 1): every pixel the triangle
// touches, not only those whose centre it holds; SINGLE_SAMPLE (0 or 1): the
// target has one sample a pixel (fragment lists), not stencil routing's K;
// RASTER (0 or 1, SINGLE_SAMPLE only): as above, with TARGET (list_write.glsl)
// and SLOPE_AWARE (surface_pixel.glsl).
layout(local_size_x = 64) in;

#include "layout.glsl"

layout(std430, binding = BINDING_VERTICES) readonly buffer Vertices { Vertex vertices[]; };
layout(std430, binding = BINDING_TRIANGLES) writeonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };

#if RASTER
#include "list_write.glsl"
#include "surface_pixel.glsl"
layout(std430, binding = BINDING_DRAW_LIST) buffer DrawList {
    uint draw_vertices;          // glDrawArraysIndirect's count: 3 a listed triangle
    uint draw_instances, draw_first, draw_base_instance;
    uint draw_triangles[];       // the listed triangles
};


// Rasterises the triangle p0 p1 p2 (cell pixels, box lo..hi) into the
// lists, or returns false where its box is too large for that.
bool raster(vec2 p0, vec2 p1, vec2 p2, vec4 plane, vec2 range, uint id, uint cell_index, Cell cell, vec2 lo,
            vec2 hi)
{
    // The pixels surface_pixel.glsl may keep: those whose square (grown by
    // its slack) meets the box, or whose centre the box holds; a further
    // slack against the rounding of these bounds.
#if CONSERVATIVE
    const vec2 first = ceil(lo - 1.0 - 2.0 * kPixelSlack), last = floor(hi + 2.0 * kPixelSlack);
#else
    const vec2 first = ceil(lo - 0.5 - 1.0 / 64.0), last = floor(hi - 0.5 + 1.0 / 64.0);
#endif
    const ivec2 from = ivec2(max(first, vec2(0.0)));
    const ivec2 to = ivec2(min(last, vec2(cell.width - 1, cell.height - 1)));
    if (any(lessThan(to, from))) return true;
    const ivec2 span = to - from + 1;
    if (uint(span.x) * uint(span.y) > RASTER_PIXELS) return false;
    for (int y = from.y; y <= to.y; ++y)
        for (int x = from.x; x <= to.x; ++x) {
            float depth_lo, depth_hi;
            if (keep_fragment(vec2(x, y) + 0.5, p0, p1, p2, plane, range, cell.depth, depth_lo, depth_hi))
                list_write(ivec2(x + cell.x, y + cell.y),
                           uvec4(id, floatBitsToUint(depth_lo), floatBitsToUint(depth_hi), cell_index));
        }
    return true;
}

void list_for_drawing(uint t) { draw_triangles[atomicAdd(draw_vertices, 3u) / 3u] = t; }
#endif

uniform uint u_count;           // triangles
uniform vec2 u_band_lo;         // the guard band: where the viewport ends (A-buffer pixels)
uniform vec2 u_band_hi;

// How far to push an edge along its unit normal. Stencil routing needs every
// sample of a kept pixel covered: half a pixel square's extent covers every
// pixel whose centre is inside, the full extent every pixel the triangle
// touches (conservative, and then a little more for the fragment shader's
// slack). One sample a pixel (SINGLE_SAMPLE, the fragment lists) needs only
// the centres of those pixels covered: nothing more than a margin for fast
// mode, half the extent for conservative mode, which spares the fragment
// shader the pixels it would discard. The margin (1/64 px) is above the
// rasteriser's snapping of vertices (1/256 px on llvmpipe) and the fragment
// shader's slack, so that the shader sees every pixel it may keep.
float push(vec2 n)
{
#if SINGLE_SAMPLE
    return (CONSERVATIVE == 1 ? 0.5 : 0.0) * (abs(n.x) + abs(n.y)) + 1.0 / 64.0;
#else
    return (CONSERVATIVE == 1 ? 1.0 + 1.0 / 64.0 : 0.5) * (abs(n.x) + abs(n.y)) + 1.0 / 256.0;
#endif
}

vec2 outward(vec2 a, vec2 b)
{
    const vec2 d = normalize(b - a);
    return vec2(d.y, -d.x); // counter-clockwise triangle: right of the edge is outside
}

// The corner where the offset lines of edges (n0, c0) and (n1, c1) meet.
vec2 meet(vec2 n0, float c0, vec2 n1, float c1)
{
    const float det = n0.x * n1.y - n0.y * n1.x;
    return vec2(c0 * n1.y - c1 * n0.y, n0.x * c1 - n1.x * c0) / det;
}

// Drawn as nothing (RASTER: not listed, so not drawn at all).
void cull(uint t)
{
#if !RASTER
    triangles[t].corner[0] = vec2(0.0);
    triangles[t].corner[1] = vec2(0.0);
    triangles[t].corner[2] = vec2(0.0);
#endif
}

// A triangle around the bounding box [lo, hi] grown by a pixel and the
// fragment shader's slack (which holds the square of every pixel the
// triangle touches), clamped to the cell.
void cover_box(uint t, vec2 lo, vec2 hi, vec2 cell)
{
#if RASTER
    list_for_drawing(t);
#endif
    const float grow = 1.0 + 1.0 / 64.0;
    const vec2 box_lo = max(lo - grow, vec2(-grow));
    const vec2 box_hi = min(hi + grow, cell + grow);
    triangles[t].corner[0] = box_lo;
    triangles[t].corner[1] = vec2(2.0 * box_hi.x - box_lo.x, box_lo.y);
    triangles[t].corner[2] = vec2(box_lo.x, 2.0 * box_hi.y - box_lo.y);
}

void main()
{
    const uint t = gl_GlobalInvocationID.x;
    if (t >= u_count) return;
    const Vertex va = vertices[3u * t], vb = vertices[3u * t + 1u], vc = vertices[3u * t + 2u];
    const Cell cell = cells[va.cell];
    const vec2 size = vec2(cell.width, cell.height);
    const vec2 corner = vec2(cell.x, cell.y);
    vec3 a = vec3(va.x, va.y, va.depth);
    vec3 b = vec3(vb.x, vb.y, vb.depth);
    vec3 c = vec3(vc.x, vc.y, vc.depth);
    const float zmin = min(a.z, min(b.z, c.z));
    const float zmax = max(a.z, max(b.z, c.z));
    const vec2 lo = min(a.xy, min(b.xy, c.xy));
    const vec2 hi = max(a.xy, max(b.xy, c.xy));
    float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    // Edge-on to the view (or so nearly that the depth plane is meaningless
    // in floats): no pixel centre can be inside it, but it touches pixels.
    const vec2 extent = hi - lo;
    const bool edge_on = abs(area) <= 1e-6 * dot(extent, extent);
    // Wholly in front of, behind or beside the cell.
    if (zmax < 0.0 || zmin > cell.depth || any(greaterThan(lo, size)) || any(lessThan(hi, vec2(0.0))) ||
        (edge_on && CONSERVATIVE == 0)) {
        cull(t);
        return;
    }
    if (edge_on) {
        // Its whole depth range at every pixel it touches; orientation and
        // plane are undefined, and the bounding box stands in for enlarging.
#if RASTER
        if (raster(a.xy, b.xy, c.xy, vec4(0.0, 0.0, zmin, 1.0), vec2(zmin, zmax), va.id, va.cell, cell, lo, hi))
            return;
#endif
        triangles[t].range = vec2(zmin, zmax);
        triangles[t].id = va.id;
        triangles[t].cell = va.cell;
        triangles[t].p[0] = a.xy;
        triangles[t].p[1] = b.xy;
        triangles[t].p[2] = c.xy;
        triangles[t].plane = vec4(0.0, 0.0, zmin, 1.0);
        cover_box(t, lo, hi, size);
        return;
    }
    if (area < 0.0) {
        const vec3 swap = b;
        b = c;
        c = swap;
        area = -area;
    }
    const vec2 e1 = b.xy - a.xy;
    const vec2 e2 = c.xy - a.xy;
    const vec2 gradient = vec2((b.z - a.z) * e2.y - (c.z - a.z) * e1.y,
                               (c.z - a.z) * e1.x - (b.z - a.z) * e2.x) / area;
#if RASTER
    if (raster(a.xy, b.xy, c.xy, vec4(gradient, a.z, 0.0), vec2(zmin, zmax), va.id, va.cell, cell, lo, hi)) return;
#endif
    triangles[t].range = vec2(zmin, zmax);
    triangles[t].id = va.id;
    triangles[t].cell = va.cell;
    triangles[t].p[0] = a.xy;
    triangles[t].p[1] = b.xy;
    triangles[t].p[2] = c.xy;
    triangles[t].plane = vec4(gradient, a.z, 0.0);

    // Offset each edge line outwards (push()).
    const vec2 n0 = outward(a.xy, b.xy);
    const vec2 n1 = outward(b.xy, c.xy);
    const vec2 n2 = outward(c.xy, a.xy);
    const float c0 = dot(n0, a.xy) + push(n0);
    const float c1 = dot(n1, b.xy) + push(n1);
    const float c2 = dot(n2, c.xy) + push(n2);
    const vec2 qa = meet(n2, c2, n0, c0);
    const vec2 qb = meet(n0, c0, n1, c1);
    const vec2 qc = meet(n1, c1, n2, c2);

    // Sharp corners push the enlarged corner far out, and huge triangles
    // would reach past the guard band: both get a triangle around their
    // bounding box (clamped to the cell) instead, which the fragment shader
    // trims back to the original.
    const float limit = 4.0;
    const vec2 qlo = min(qa, min(qb, qc));
    const vec2 qhi = max(qa, max(qb, qc));
    const bool sharp = distance(qa, a.xy) > limit || distance(qb, b.xy) > limit || distance(qc, c.xy) > limit;
    const bool outside = any(lessThan(qlo + corner, u_band_lo)) || any(greaterThan(qhi + corner, u_band_hi));
    if (sharp || outside || any(isnan(qlo)) || any(isnan(qhi))) {
        cover_box(t, lo, hi, size);
    } else {
        triangles[t].corner[0] = qa;
        triangles[t].corner[1] = qb;
        triangles[t].corner[2] = qc;
#if RASTER
        list_for_drawing(t);
#endif
    }
}
