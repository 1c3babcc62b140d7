// Surface buffering, per pixel: keep the fragment only if the pixel lies in
// the triangle's own cell (so that nothing bleeds into a neighbouring ROI's
// cell: the paper's scissor test, per triangle), if the pixel centre
// lies in the original triangle (inclusive, with a little slack so that a
// centre on a shared edge goes to both triangles, never to neither) or, in
// conservative mode, if the triangle touches the pixel square; and if its
// depth interval meets the ROI's. Both A-buffers take the same decision here,
// so that they hold the same fragments.
//
// Link-time constants (a uniform branch cost 17-20% of a pass on llvmpipe):
// CONSERVATIVE 0/1: every pixel the triangle touches (implies slope-aware);
// SLOPE_AWARE 0/1; TARGET, where a kept fragment goes:
//   TARGET_ROUTE: the stencil-routed sample (the colour output);
//   TARGET_ROUTE_COUNT: that, and counted per pixel (stencil routing's pass 0);
//   TARGET_LIST_RECORD: counted per pixel and recorded in arrival order with
//     its pixel and its rank there (fragment lists' one pass;
//     list_bucket.comp then files each record at its rank in its pixel's run);
//   TARGET_LIST_SCATTER: counted and written straight into its pixel's run
//     (a second pass, only where the records did not all fit: the kept
//     prefix is then that of the runs' order, the same on every run).
// A pixel's rank is its counter before the fragment: on llvmpipe, where one
// raster thread owns a pixel, that is primitive order, as in stencil routing.
// cell_totals.comp sums the per-pixel counts per cell.
// No early fragment tests and no sample shading: a discarded fragment must
// leave every stencil as it was.
#include "layout.glsl"
#define TARGET_ROUTE 0
#define TARGET_ROUTE_COUNT 1
#define TARGET_LIST_RECORD 2
#define TARGET_LIST_SCATTER 3

flat in uint v_id;
flat in uint v_cell;
flat in vec2 v_p0;
flat in vec2 v_p1;
flat in vec2 v_p2;
flat in vec4 v_plane;            // depth gradient (xy), depth at v_p0 (z), edge-on (w)
flat in vec2 v_range;

layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };

#if TARGET == TARGET_ROUTE || TARGET == TARGET_ROUTE_COUNT
layout(location = 0) out uvec4 o_fragment;
layout(binding = 0, r32ui) uniform coherent uimage2D u_counts;
#else
uniform int u_width;             // A-buffer width: pixel index = y * u_width + x
uniform uint u_capacity;         // fragments the lists hold
layout(std430, binding = BINDING_LIST_COUNTS) buffer ListCounts { uint list_counts[]; };
layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_ROWS) readonly buffer ListRows { uint list_rows[]; };
layout(std430, binding = BINDING_LIST_FRAGMENTS) writeonly buffer ListFragments { uvec4 list_fragments[]; };
layout(std430, binding = BINDING_LIST_PIXELS) writeonly buffer ListPixels { uvec2 list_pixels[]; };
layout(std430, binding = BINDING_LIST_INDEX) writeonly buffer ListIndex { uint list_index[]; };
layout(std430, binding = BINDING_LIST_RECORDED) buffer ListRecorded { uint list_recorded; };
#endif

// Signed distance in pixels of p from the edge a->b (positive inside a
// counter-clockwise triangle), computed relative to a for precision.
float edge(vec2 a, vec2 b, vec2 p)
{
    const vec2 d = b - a;
    return (d.x * (p.y - a.y) - d.y * (p.x - a.x)) / length(d);
}

// Whether the closed pixel square around c (grown by `slack`) meets the
// closed triangle: the separating-axis test over the square's axes and the
// triangle's edge normals, which is exact for two convex polygons and needs
// no orientation, so edge-on triangles (a segment) take it too.
bool touches(vec2 c, float slack)
{
    const vec2 a = v_p0 - c, b = v_p1 - c, d = v_p2 - c;
    if (any(greaterThan(min(a, min(b, d)), vec2(0.5 + slack))) || any(lessThan(max(a, max(b, d)), vec2(-0.5 - slack))))
        return false;
    const vec2 edges[3] = vec2[3](b - a, d - b, a - d);
    for (int e = 0; e < 3; ++e) {
        const vec2 n = vec2(-edges[e].y, edges[e].x);
        const float reach = (0.5 + slack) * (abs(n.x) + abs(n.y));
        const float t0 = dot(n, a), t1 = dot(n, b), t2 = dot(n, d);
        if (min(t0, min(t1, t2)) > reach || max(t0, max(t1, t2)) < -reach) return false;
    }
    return true;
}

void main()
{
    const Cell cell = cells[v_cell];
    // Cell pixels, exactly: the corner is whole pixels.
    const vec2 p = gl_FragCoord.xy - vec2(cell.x, cell.y);
    if (any(lessThan(p, vec2(0.0))) || any(greaterThan(p, vec2(cell.width, cell.height)))) discard;
#if CONSERVATIVE
    // A margin above the float rounding of window positions (2.4e-4 px at
    // 4096 px) so that a true touch is never lost; it only adds candidates,
    // which the exact narrow phase removes.
    const float slack = 1.0 / 256.0;
    if (!touches(p, slack)) discard;
#else
    const float slack = 1.0 / 4096.0;
    if (edge(v_p0, v_p1, p) < -slack || edge(v_p1, v_p2, p) < -slack || edge(v_p2, v_p0, p) < -slack) discard;
#endif

    // The plane's depth range over the pixel square holds the triangle's
    // depth wherever in the pixel it is; its own range bounds that too.
    float lo = v_range.x, hi = v_range.y;
    if (v_plane.w == 0.0) {
        const float depth = v_plane.z + dot(v_plane.xy, p - v_p0);
        const float reach = CONSERVATIVE == 1 ? 0.5 + slack : SLOPE_AWARE == 1 ? 0.5 : 0.0;
        const float half_range = reach * (abs(v_plane.x) + abs(v_plane.y));
        lo = clamp(depth - half_range, v_range.x, v_range.y);
        hi = clamp(depth + half_range, v_range.x, v_range.y);
    }
    if (hi < 0.0 || lo > cell.depth) discard;
    const uvec4 fragment = uvec4(v_id, floatBitsToUint(lo), floatBitsToUint(hi), v_cell);

#if TARGET == TARGET_ROUTE_COUNT
    imageAtomicAdd(u_counts, ivec2(gl_FragCoord.xy), 1u);
#endif
#if TARGET == TARGET_ROUTE || TARGET == TARGET_ROUTE_COUNT
    o_fragment = fragment;
#else
    const ivec2 pixel = ivec2(gl_FragCoord.xy);
    const uint i = uint(pixel.y) * uint(u_width) + uint(pixel.x);
    const uint rank = atomicAdd(list_counts[i], 1u);
#if TARGET == TARGET_LIST_RECORD
    const uint k = atomicAdd(list_recorded, 1u);
    if (k < u_capacity) {
        list_fragments[k] = fragment;
        list_pixels[k] = uvec2(i, rank);
    }
#else
    const uint slot = list_rows[pixel.y] + list_heads[i] + rank;
    if (slot < u_capacity) {
        list_fragments[slot] = fragment;
        list_pixels[slot] = uvec2(i, rank);
        list_index[slot] = slot;
    }
#endif
#endif
}
