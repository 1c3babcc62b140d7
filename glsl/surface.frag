// Surface buffering, per pixel: keep the fragment only if surface_pixel.glsl
// keeps it (the pixel in the triangle's own cell, so that nothing bleeds
// into a neighbouring ROI's cell: the paper's scissor test, per triangle;
// its centre in the triangle or, in conservative mode, the triangle touching
// its square; its depth interval meeting the ROI's). Both A-buffers take
// that decision with the same code, and list_raster.comp too where it
// rasterises small triangles for the lists, so that they hold the same
// fragments.
//
// Link-time constants (a uniform branch cost 17-20% of a pass on llvmpipe):
// CONSERVATIVE 0/1: every pixel the triangle touches (implies slope-aware);
// SLOPE_AWARE 0/1; TARGET, where a kept fragment goes:
//   TARGET_ROUTE: the stencil-routed sample (the colour output);
//   TARGET_ROUTE_COUNT: that, and counted per pixel (stencil routing's pass 0);
//   TARGET_LIST_RECORD, TARGET_LIST_SCATTER: the fragment lists
//     (list_write.glsl).
// cell_totals.comp sums the per-pixel counts per cell.
// No early fragment tests and no sample shading: a discarded fragment must
// leave every stencil as it was.
#include "layout.glsl"

flat in uint v_triangle;

layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };

#if TARGET == TARGET_ROUTE || TARGET == TARGET_ROUTE_COUNT
layout(location = 0) out uvec4 o_fragment;
layout(binding = IMAGE_UNIT_COUNTS, r32ui) uniform coherent uimage2D u_counts;
#else
#include "list_write.glsl"
#endif

#include "surface_pixel.glsl"

void main()
{
    const Triangle t = triangles[v_triangle];
    const Cell cell = cells[t.cell];
    float lo, hi;
    if (!keep_fragment(ivec2(gl_FragCoord.xy) - ivec2(cell.x, cell.y), t, cell, lo, hi)) discard;
    const uvec4 fragment = uvec4(t.id, floatBitsToUint(lo), floatBitsToUint(hi), t.cell);

#if TARGET == TARGET_ROUTE_COUNT
    imageAtomicAdd(u_counts, ivec2(gl_FragCoord.xy), 1u);
#endif
#if TARGET == TARGET_ROUTE || TARGET == TARGET_ROUTE_COUNT
    o_fragment = fragment;
#else
    list_write(ivec2(gl_FragCoord.xy), fragment);
#endif
}
