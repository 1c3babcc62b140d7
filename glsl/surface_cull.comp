// Surface buffering, before pass p >= 1: only pixels holding more than K*p
// fragments (known from pass 0's counter) can receive one in pass p, so only
// triangles whose enlarged box covers such a pixel are drawn again; the others
// get a zero-area triangle in their place. Their order is kept, so the
// routing is exactly that of drawing them all, at a fraction of the
// rasterization (on llvmpipe the cost of a pass is mostly per triangle).
layout(local_size_x = 64) in;

#include "layout.glsl"

layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = BINDING_DRAWN) writeonly buffer Drawn { vec2 drawn[]; };
layout(binding = TEXTURE_UNIT_COUNTS) uniform usampler2D u_counts;

uniform uint u_count;           // triangles
uniform uint u_threshold;       // K * p: pixels with more fragments still receive some

void main()
{
    const uint t = gl_GlobalInvocationID.x;
    if (t >= u_count) return;
    const vec2 q0 = triangles[t].corner[0], q1 = triangles[t].corner[1], q2 = triangles[t].corner[2];
    const Cell cell = cells[triangles[t].cell];
    const ivec2 corner = ivec2(cell.x, cell.y);
    const ivec2 lo = max(ivec2(floor(min(q0, min(q1, q2)))), ivec2(0));
    const ivec2 hi = min(ivec2(ceil(max(q0, max(q1, q2)))), ivec2(cell.width, cell.height) - 1);
    // llvmpipe ends any shader's loops silently after 65535 iterations in
    // all (its LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop of an
    // invocation, and on llvmpipe by the SIMD groups of a workgroup): a
    // cut-short scan would cull a triangle that reaches a deep pixel. Boxes
    // of more than kMostScanned pixels are drawn without a scan.
    const int kMostScanned = 1024;
    const ivec2 size = hi - lo + 1;
    bool deep = size.x * size.y > kMostScanned;
    for (int y = lo.y; y <= hi.y && !deep; ++y)
        for (int x = lo.x; x <= hi.x && !deep; ++x)
            deep = texelFetch(u_counts, corner + ivec2(x, y), 0).r > u_threshold;
    drawn[3u * t] = deep ? q0 : vec2(0.0);
    drawn[3u * t + 1u] = deep ? q1 : vec2(0.0);
    drawn[3u * t + 2u] = deep ? q2 : vec2(0.0);
}
