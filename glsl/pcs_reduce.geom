// PCS stream reduction by transform feedback (the paper's section 4.3): one
// invocation per pixel emits each of its PCSs (pcs_pairs.glsl) as one point
// into the feedback buffer, so only PCSs are read back. A pixel can hold more
// PCSs than one invocation may emit (PCS_PER_ROUND, bounded by
// GL_MAX_GEOMETRY_OUTPUT_VERTICES): round r, the instance, emits the r-th
// PCS_PER_ROUND of them.
#include "layout.glsl"
#include "abuffer_read.glsl"

layout(points) in;
layout(points, max_vertices = PCS_PER_ROUND) out;

flat in ivec2 v_pixel[];
flat in int v_round[];

// (cell, triangle of object 0, of object 1), or (cell, lower, higher)
layout(xfb_buffer = FEEDBACK_BUFFER, xfb_offset = 0) out uvec3 o_pcs;

int g_emitted = 0;

#include "pcs_pairs.glsl"

bool emit(uvec3 pcs)
{
    o_pcs = pcs;
    EmitVertex();
    return ++g_emitted < PCS_PER_ROUND;
}

void main() { pixel_pairs(v_pixel[0], v_round[0] * PCS_PER_ROUND); }
