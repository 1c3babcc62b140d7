// PCS stream reduction by a compute shader: the same PCSs as pcs_reduce.geom
// (pcs_pairs.glsl), one invocation per pixel, appended to one buffer with an
// atomic counter. On llvmpipe geometry shaders run serially on the main
// thread; this runs on every core. A full buffer is not written past: the
// counter still counts, and the caller grows the buffer and runs again.
#include "layout.glsl"
#include "abuffer_read.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

uniform int u_height;
uniform uint u_pcs_capacity;    // PCSs the buffer holds

layout(std430, binding = BINDING_PCS) buffer Pcs {
    uint pcs_count;
    uint pcs[];                 // 3 a PCS: (cell, triangle of object 0, of object 1) or (cell, lower, higher)
};

#include "pcs_pairs.glsl"

bool emit(uvec3 pcs_value)
{
    const uint k = atomicAdd(pcs_count, 1u);
    if (k < u_pcs_capacity) {
        pcs[3u * k] = pcs_value.x;
        pcs[3u * k + 1u] = pcs_value.y;
        pcs[3u * k + 2u] = pcs_value.z;
    }
    return true;
}

void main()
{
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= u_width || p.y >= u_height) return;
    pixel_pairs(p, 0);
}
