// After a counting pass: each cell's deepest pixel and fragment total, one
// workgroup a cell summing its pixels' counts. Summing here instead of two
// atomics on one cell's totals per fragment in the fragment shader saved
// about a fifth of a fast-mode query on llvmpipe, whose raster threads
// contended for those counters.
// ABUFFER_LISTS 1: counts in the lists' buffer; 0: stencil routing's image.
#include "layout.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = BINDING_TOTALS) buffer CellTotals { Totals totals[]; };

#if ABUFFER_LISTS
layout(std430, binding = BINDING_LIST_COUNTS) readonly buffer ListCounts { uint list_counts[]; };
uniform int u_width;
uint count_at(ivec2 p) { return list_counts[uint(p.y) * uint(u_width) + uint(p.x)]; }
#else
layout(binding = 1) uniform usampler2D u_counts;
uint count_at(ivec2 p) { return texelFetch(u_counts, p, 0).r; }
#endif

void main()
{
    const uint c = gl_WorkGroupID.x;
    const Cell cell = cells[c];
    const uint width = uint(cell.width), pixels = uint(cell.width * cell.height);
    uint most = 0u, sum = 0u;
    for (uint k = gl_LocalInvocationID.x; k < pixels; k += gl_WorkGroupSize.x) {
        const uint n = count_at(ivec2(cell.x + int(k % width), cell.y + int(k / width)));
        most = max(most, n);
        sum += n;
    }
    if (sum == 0u) return;
    atomicMax(totals[c].max_count, most);
    atomicAdd(totals[c].fragments, sum);
}
