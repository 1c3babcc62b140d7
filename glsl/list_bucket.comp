// Fragment lists, after the recording pass and the prefix sum: each recorded
// fragment is filed at its rank in its pixel's run (list_heads[pixel] +
// rank), one invocation a record: the slot gets the
// fragment's sort key, its record and its pixel, for list_sort.comp. No
// atomics: the rank came from the pixel's counter in the recording pass.
#include "layout.glsl"
#include "list_key.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_FRAGMENTS) readonly buffer ListFragments { uvec4 list_fragments[]; };
layout(std430, binding = BINDING_LIST_PIXELS) readonly buffer ListPixels { uvec2 list_pixels[]; };
layout(std430, binding = BINDING_LIST_RUN_KEYS) writeonly buffer ListRunKeys { uvec2 list_run_keys[]; };
layout(std430, binding = BINDING_LIST_RUN_SOURCES) writeonly buffer ListRunSources { uint list_run_sources[]; };
layout(std430, binding = BINDING_LIST_RUN_PIXELS) writeonly buffer ListRunPixels { uint list_run_pixels[]; };

uniform uint u_records;

void main()
{
    // A grid-stride loop: the dispatch's size is bounded, the records not.
    const uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
    for (uint k = gl_GlobalInvocationID.x; k < u_records; k += stride) {
        const uvec2 at = list_pixels[k];
        const uint slot = list_heads[at.x] + at.y;
        list_run_keys[slot] = sort_key(list_fragments[k]);
        list_run_sources[slot] = k;
        list_run_pixels[slot] = at.x;
    }
}
