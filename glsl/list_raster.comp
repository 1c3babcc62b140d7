// Fragment lists, each recording pass: the compute rasteriser of the small
// triangles (box at most gpu_layout.hpp's kRasterPixels pixels, chosen by
// triangle_setup.cpp, stored after the drawn ones), with the fragment
// shader's own per-pixel decision (surface_pixel.glsl) and write
// (list_write.glsl). On llvmpipe a small triangle drawn costs its vertex
// stage, setup, binning and a fragment shader run over every 4x4 block it
// touches, several times what a loop over its few pixels costs here.
// Link-time constants: CONSERVATIVE, SLOPE_AWARE (surface_pixel.glsl) and
// TARGET (list_write.glsl).
layout(local_size_x = 64) in;

#include "layout.glsl"

layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };

#include "list_write.glsl"
#include "surface_pixel.glsl"

uniform uint u_first;           // the first rasterised triangle
uniform uint u_count;           // how many

void main()
{
    if (gl_GlobalInvocationID.x >= u_count) return;
    const Triangle t = triangles[u_first + gl_GlobalInvocationID.x];
    const Cell cell = cells[t.cell];
    for (int y = t.span.y; y <= t.span.w; ++y)
        for (int x = t.span.x; x <= t.span.z; ++x) {
            float lo, hi;
            if (keep_fragment(ivec2(x, y), t, cell, lo, hi))
                list_write(ivec2(x + cell.x, y + cell.y), uvec4(t.id, floatBitsToUint(lo), floatBitsToUint(hi), t.cell));
        }
}
