// Fragment lists, after the recording pass: the prefix sum that turns every
// pixel's fragment count into where its run of fragments goes. Step 1 (one
// invocation a row): each pixel's start within its row, and each row's total.
// Step 2 (one invocation): each row's first slot, and the total at [height].
// A pixel's run then starts at list_rows[y] + list_heads[pixel].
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
    if (u_step == 1) {
        if (y >= uint(u_height)) return;
        uint sum = 0u;
        for (uint i = y * uint(u_width), end = i + uint(u_width); i < end; ++i) {
            list_heads[i] = sum;
            sum += list_counts[i];
        }
        list_rows[y] = sum;
    } else {
        if (y != 0u) return;
        uint sum = 0u;
        for (int r = 0; r < u_height; ++r) {
            const uint n = list_rows[r];
            list_rows[r] = sum;
            sum += n;
        }
        list_rows[u_height] = sum;
    }
}
