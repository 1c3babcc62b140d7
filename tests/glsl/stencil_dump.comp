// Copies every sample's routing stencil into a buffer (tests only).
#include "shared_constants.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = TEXTURE_UNIT_STENCIL) uniform usampler2DMS u_stencil;
uniform ivec2 u_cell;
uniform int u_samples;

layout(std430, binding = BINDING_DUMP) writeonly buffer Out
{
    uint stencil[];
};

void main()
{
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, u_cell))) return;
    const uint base = (uint(p.y) * uint(u_cell.x) + uint(p.x)) * uint(u_samples);
    for (int s = 0; s < u_samples; ++s)
        stencil[base + uint(s)] = texelFetch(u_stencil, p, s).r;
}
