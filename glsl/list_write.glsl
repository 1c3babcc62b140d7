// Fragment lists: a kept fragment into the lists, shared by the fragment
// shader (surface.frag) and the compute rasteriser (list_raster.comp).
// TARGET (the includer's) picks how:
//   TARGET_LIST_RECORD: counted in its pixel and recorded in arrival order
//     with its pixel and its rank there (list_bucket.comp then files each
//     record at its rank in its pixel's run);
//   TARGET_LIST_SCATTER: counted and filed straight into its pixel's run (a
//     second pass, only where the records did not all fit: the kept runs are
//     then the first ones in row-major order, whatever the arrival order).
// A pixel's rank is its counter before the fragment. list_sort.comp then
// sorts each run.
#include "list_key.glsl"

uniform int u_width;             // A-buffer width: pixel index = y * u_width + x
uniform uint u_capacity;         // fragments the lists hold
layout(std430, binding = BINDING_LIST_COUNTS) buffer ListCounts { uint list_counts[]; };
layout(std430, binding = BINDING_LIST_FRAGMENTS) writeonly buffer ListFragments { uvec4 list_fragments[]; };
#if TARGET == TARGET_LIST_RECORD
layout(std430, binding = BINDING_LIST_PIXELS) writeonly buffer ListPixels { uvec2 list_pixels[]; };
layout(std430, binding = BINDING_LIST_RECORDED) buffer ListRecorded { uint list_recorded; };
#else
layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_RUN_KEYS) writeonly buffer ListRunKeys { uvec2 list_run_keys[]; };
layout(std430, binding = BINDING_LIST_RUN_SOURCES) writeonly buffer ListRunSources { uint list_run_sources[]; };
layout(std430, binding = BINDING_LIST_RUN_PIXELS) writeonly buffer ListRunPixels { uint list_run_pixels[]; };
#endif

// The fragment of A-buffer pixel `pixel`.
void list_write(ivec2 pixel, uvec4 fragment)
{
    const uint i = uint(pixel.y) * uint(u_width) + uint(pixel.x);
    const uint rank = atomicAdd(list_counts[i], 1u);
#if TARGET == TARGET_LIST_RECORD
    const uint k = atomicAdd(list_recorded, 1u);
    if (k < u_capacity) {
        list_fragments[k] = fragment;
        list_pixels[k] = uvec2(i, rank);
    }
#else
    // The slot is its own record.
    const uint slot = list_heads[i] + rank;
    if (slot < u_capacity) {
        list_fragments[slot] = fragment;
        list_run_keys[slot] = sort_key(fragment);
        list_run_sources[slot] = slot;
        list_run_pixels[slot] = i;
    }
#endif
}
