// After a counting pass: each cell's deepest pixel and fragment total, one
// workgroup a cell summing its pixels' counts. Summing here instead of two
// atomics on one cell's totals per fragment in the fragment shader saved
// about a fifth of a fast-mode query on llvmpipe, whose raster threads
// contended for those counters.
// ABUFFER_LISTS 1: counts in the lists' buffer; 0: stencil routing's image.
#include "layout.glsl"

// One SIMD group (8 lanes on llvmpipe's 256 bits) a workgroup, and 512
// pixels a lane: llvmpipe ends a shader's loops silently after 65535
// iterations in all, shared by the SIMD groups of a workgroup. Workgroup
// (c, k) sums pixels [k * CHUNK, (k + 1) * CHUNK) of cell c.
layout(local_size_x = 8) in;
const uint CHUNK = CELL_TOTALS_CHUNK;

layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = BINDING_TOTALS) buffer CellTotals { Totals totals[]; };

#if ABUFFER_LISTS
layout(std430, binding = BINDING_LIST_COUNTS) readonly buffer ListCounts { uint list_counts[]; };
uniform int u_width;
uint count_at(ivec2 p) { return list_counts[uint(p.y) * uint(u_width) + uint(p.x)]; }
#else
layout(binding = TEXTURE_UNIT_COUNTS) uniform usampler2D u_counts;
uint count_at(ivec2 p) { return texelFetch(u_counts, p, 0).r; }
#endif

void main()
{
    const uint c = gl_WorkGroupID.x;
    const Cell cell = cells[c];
    const uint width = uint(cell.width), pixels = uint(cell.width * cell.height);
    const uint begin = gl_WorkGroupID.y * CHUNK;
    if (begin >= pixels) return;
    const uint end = min(begin + CHUNK, pixels);
    uint most = 0u, sum = 0u;
    for (uint k = begin + gl_LocalInvocationID.x; k < end; k += gl_WorkGroupSize.x) {
        const uint n = count_at(ivec2(cell.x + int(k % width), cell.y + int(k / width)));
        most = max(most, n);
        sum += n;
    }
    if (sum == 0u) return;
    atomicMax(totals[c].max_depth_complexity, most);
    atomicAdd(totals[c].fragments, sum);
}
