// Fragment lists, after the recording pass and the prefix sum: each recorded
// fragment is filed at its rank in its pixel's run (list_rows[y] +
// list_heads[pixel] + rank), one invocation a record. The slot holds the
// record's index; the fragment stays where it was recorded. No atomics: the
// rank came from the pixel's counter in the recording pass.
#include "layout.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_ROWS) readonly buffer ListRows { uint list_rows[]; };
layout(std430, binding = BINDING_LIST_PIXELS) readonly buffer ListPixels { uvec2 list_pixels[]; };
layout(std430, binding = BINDING_LIST_INDEX) writeonly buffer ListIndex { uint list_index[]; };

uniform int u_width;
uniform uint u_records;

void main()
{
    // A grid-stride loop: the dispatch's size is bounded, the records not.
    const uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
    for (uint k = gl_GlobalInvocationID.x; k < u_records; k += stride) {
        const uvec2 at = list_pixels[k];
        list_index[list_rows[at.x / uint(u_width)] + list_heads[at.x] + at.y] = k;
    }
}
