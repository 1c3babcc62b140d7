// Surface buffering, per pixel: keep the fragment only if the pixel centre
// lies in the original triangle (inclusive, with a little slack so that a
// centre on a shared edge goes to both triangles, never to neither), and its
// depth lies in the ROI. No early fragment tests and no sample shading: a
// discarded fragment must leave every stencil as it was.
flat in uint g_id;
flat in vec2 g_p0;
flat in vec2 g_p1;
flat in vec2 g_p2;
flat in vec3 g_plane;
flat in vec2 g_range;

uniform float u_depth;
uniform bool u_slope_aware;
uniform bool u_count;           // pass 0 counts every pixel's fragments

layout(binding = 0, r32ui) uniform coherent uimage2D u_counts;
layout(std430, binding = 0) buffer Totals
{
    uint max_count;
    uint fragments;
};

layout(location = 0) out uvec4 o_fragment; // triangle ID, depth interval [lo, hi] as float bits

// Signed distance in pixels of p from the edge a->b (positive inside a
// counter-clockwise triangle), computed relative to a for precision.
float edge(vec2 a, vec2 b, vec2 p)
{
    const vec2 d = b - a;
    return (d.x * (p.y - a.y) - d.y * (p.x - a.x)) / length(d);
}

void main()
{
    const vec2 p = gl_FragCoord.xy;
    const float slack = 1.0 / 4096.0;
    if (edge(g_p0, g_p1, p) < -slack || edge(g_p1, g_p2, p) < -slack || edge(g_p2, g_p0, p) < -slack)
        discard;

    const float depth = g_plane.z + dot(g_plane.xy, p - g_p0);
    const float half_range = u_slope_aware ? 0.5 * (abs(g_plane.x) + abs(g_plane.y)) : 0.0;
    const float lo = clamp(depth - half_range, g_range.x, g_range.y);
    const float hi = clamp(depth + half_range, g_range.x, g_range.y);
    if (hi < 0.0 || lo > u_depth) discard;

    if (u_count) {
        const uint n = imageAtomicAdd(u_counts, ivec2(p), 1u) + 1u;
        atomicMax(max_count, n);
        atomicAdd(fragments, 1u);
    }
    o_fragment = uvec4(g_id, floatBitsToUint(lo), floatBitsToUint(hi), 0u);
}
