// PCS stream reduction by a compute shader: the same PCSs as pcs_reduce.geom
// (pcs_pairs.glsl), appended to one buffer with an atomic counter; one
// invocation per pixel of stencil routing's layers, or per fragment of the
// lists (pairing it with the fragments of its sweep, pcs_pairs.glsl), which
// spreads the work of deep pixels over their fragments. On llvmpipe geometry shaders run serially on the main
// thread; this runs on every core. A full buffer is not written past: an
// invocation that finds it full stops and counts itself in pcs_cut, so the
// work past a full buffer ends at once and the counter cannot wrap; the
// caller grows the buffer (up to its memory bound) and runs again.
#include "layout.glsl"
#include "abuffer_read.glsl"

// llvmpipe ends a shader's loops silently after 65535 iterations in all.
// The lists' slots take eight SIMD groups (of 8 lanes on llvmpipe's 256
// bits) a workgroup, which spreads llvmpipe's fixed cost per workgroup
// (about 0.12 us), and a fragment meets at most CHUNK others an invocation,
// gl_WorkGroupID.z choosing which; stencil routing's pixels, one SIMD group
// a workgroup, hold at most 252 fragments, some 32,000 pairs.
#if ABUFFER_LISTS
layout(local_size_x = 64) in;
const uint CHUNK = PCS_REDUCE_CHUNK;
#else
layout(local_size_x = 8, local_size_y = 1) in;
#endif

uniform int u_height;
uniform uint u_slots;           // lists: fragments held
uniform uint u_pcs_capacity;    // PCSs the buffer holds

layout(std430, binding = BINDING_PCS) buffer Pcs {
    uint pcs_count;             // slots taken (past u_pcs_capacity by at most the invocations in flight)
    uint pcs_cut;               // invocations that found the buffer full and stopped
    uint pcs[];                 // 3 a PCS: (cell, triangle of object 0, of object 1) or (cell, lower, higher)
};

#include "pcs_pairs.glsl"

bool emit(uvec3 pcs_value)
{
    const uint k = atomicAdd(pcs_count, 1u);
    if (k >= u_pcs_capacity) {
        atomicAdd(pcs_cut, 1u);
        return false;
    }
    pcs[3u * k] = pcs_value.x;
    pcs[3u * k + 1u] = pcs_value.y;
    pcs[3u * k + 2u] = pcs_value.z;
    return true;
}

void main()
{
#if ABUFFER_LISTS
    const uint s = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x +
                   gl_LocalInvocationID.x;
    if (s >= u_slots) return;
    sweep_pairs(s, gl_WorkGroupID.z * CHUNK, CHUNK);
#else
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= u_width || p.y >= u_height) return;
    pixel_pairs(p, 0);
#endif
}
