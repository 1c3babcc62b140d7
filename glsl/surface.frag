// Surface buffering, per pixel: keep the fragment only if the pixel lies in
// the triangle's own cell (so that nothing bleeds into a neighbouring ROI's
// cell: the paper's scissor test, per triangle), if the pixel centre
// lies in the original triangle (inclusive, with a little slack so that a
// centre on a shared edge goes to both triangles, never to neither) or, in
// conservative mode, if the triangle touches the pixel square; and if its
// depth interval meets the ROI's. No early fragment tests and no sample
// shading: a discarded fragment must leave every stencil as it was.
flat in uint g_id;
flat in uint g_cell;
flat in vec2 g_p0;
flat in vec2 g_p1;
flat in vec2 g_p2;
flat in vec4 g_plane;            // depth gradient (xy), depth at g_p0 (z), edge-on (w)
flat in vec2 g_range;

uniform bool u_slope_aware;
uniform bool u_conservative;    // every pixel the triangle touches (implies slope-aware)
uniform bool u_count;           // pass 0 counts every pixel's fragments

layout(binding = 0, r32ui) uniform coherent uimage2D u_counts;
struct Cell {
    int x, y;
    int width, height;
    float depth;
    float pad;
};
layout(std430, binding = 6) readonly buffer Cells { Cell cells[]; };
struct Totals {
    uint max_count;
    uint fragments;
};
layout(std430, binding = 0) buffer CellTotals { Totals totals[]; }; // per cell

layout(location = 0) out uvec4 o_fragment; // triangle ID, depth interval [lo, hi] as float bits, cell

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
    const vec2 a = g_p0 - c, b = g_p1 - c, d = g_p2 - c;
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
    const Cell cell = cells[g_cell];
    // Cell pixels, exactly: the corner is whole pixels.
    const vec2 p = gl_FragCoord.xy - vec2(cell.x, cell.y);
    if (any(lessThan(p, vec2(0.0))) || any(greaterThan(p, vec2(cell.width, cell.height)))) discard;
    // Conservative: a margin above the float rounding of window positions
    // (2.4e-4 px at 4096 px) so that a true touch is never lost; it only adds
    // candidates, which the exact narrow phase removes.
    const float slack = u_conservative ? 1.0 / 256.0 : 1.0 / 4096.0;
    if (u_conservative) {
        if (!touches(p, slack)) discard;
    } else if (edge(g_p0, g_p1, p) < -slack || edge(g_p1, g_p2, p) < -slack || edge(g_p2, g_p0, p) < -slack) {
        discard;
    }

    // The plane's depth range over the pixel square holds the triangle's
    // depth wherever in the pixel it is; its own range bounds that too.
    float lo = g_range.x, hi = g_range.y;
    if (g_plane.w == 0.0) {
        const float depth = g_plane.z + dot(g_plane.xy, p - g_p0);
        const float reach = u_conservative ? 0.5 + slack : u_slope_aware ? 0.5 : 0.0;
        const float half_range = reach * (abs(g_plane.x) + abs(g_plane.y));
        lo = clamp(depth - half_range, g_range.x, g_range.y);
        hi = clamp(depth + half_range, g_range.x, g_range.y);
    }
    if (hi < 0.0 || lo > cell.depth) discard;

    if (u_count) {
        const uint n = imageAtomicAdd(u_counts, ivec2(gl_FragCoord.xy), 1u) + 1u;
        atomicMax(totals[g_cell].max_count, n);
        atomicAdd(totals[g_cell].fragments, 1u);
    }
    o_fragment = uvec4(g_id, floatBitsToUint(lo), floatBitsToUint(hi), g_cell);
}
