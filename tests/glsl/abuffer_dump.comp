// Copies every pixel's captured fragments into a buffer, in arrival order
// (tests and the CPU reference reduction only).
#include "shared_constants.h"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = TEXTURE_UNIT_FRAGMENTS) uniform usampler2DMSArray u_fragments;
layout(binding = TEXTURE_UNIT_COUNTS) uniform usampler2D u_counts;
uniform ivec2 u_cell;
uniform int u_samples;
uniform uint u_capacity;

layout(std430, binding = BINDING_DUMP) writeonly buffer Out
{
    uvec4 fragments[];
};

void main()
{
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, u_cell))) return;
    const uint n = min(texelFetch(u_counts, p, 0).r, u_capacity);
    const uint base = (uint(p.y) * uint(u_cell.x) + uint(p.x)) * u_capacity;
    for (uint f = 0u; f < n; ++f)
        fragments[base + f] = texelFetch(u_fragments, ivec3(p, int(f) / u_samples), int(f) % u_samples);
}
