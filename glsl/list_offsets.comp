// Fragment lists, after the recording pass: the prefix sum that turns every
// pixel's fragment count into the first slot of its run. Step 1 (one
// invocation a row): each row's total. Step 2 (one invocation): each row's
// first slot, and the total at [height]. Step 3 (one invocation a row): each
// pixel's first slot, list_heads[pixel], so that no later stage divides a
// pixel index into its row.
#include "layout.glsl"

// One SIMD group a workgroup: a row is up to 4096 pixels, and llvmpipe ends
// a shader's loops silently after 65535 iterations in all, shared by the
// SIMD groups of a workgroup.
layout(local_size_x = 8) in;

layout(std430, binding = BINDING_LIST_COUNTS) readonly buffer ListCounts { uint list_counts[]; };
layout(std430, binding = BINDING_LIST_HEADS) writeonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_ROWS) buffer ListRows { uint list_rows[]; };

uniform int u_width;
uniform int u_height;
uniform int u_step;

void main()
{
    const uint y = gl_GlobalInvocationID.x;
    if (u_step == 2) {
        if (y != 0u) return;
        uint sum = 0u;
        for (int r = 0; r < u_height; ++r) {
            const uint n = list_rows[r];
            list_rows[r] = sum;
            sum += n;
        }
        list_rows[u_height] = sum;
        return;
    }
    if (y >= uint(u_height)) return;
    const uint row = y * uint(u_width), end = row + uint(u_width);
    if (u_step == 1) {
        uint sum = 0u;
        for (uint i = row; i < end; ++i) sum += list_counts[i];
        list_rows[y] = sum;
    } else {
        uint sum = list_rows[y];
        for (uint i = row; i < end; ++i) {
            list_heads[i] = sum;
            sum += list_counts[i];
        }
    }
}
