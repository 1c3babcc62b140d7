// PCS generation and stream reduction (the paper's section 4.3): for one
// pixel, every pair of fragments of different objects whose depth intervals
// come within u_eps is a potentially colliding set; each is emitted as one
// point into the transform-feedback buffer, so only PCSs are read back.
// A pixel can hold more PCSs than one invocation may emit (PCS_PER_ROUND,
// bounded by GL_MAX_GEOMETRY_OUTPUT_VERTICES): round r, the instance, emits
// the r-th PCS_PER_ROUND of them.
layout(points) in;
layout(points, max_vertices = PCS_PER_ROUND) out;

flat in ivec2 v_pixel[];
flat in int v_round[];

layout(binding = 0) uniform usampler2DMSArray u_fragments;
layout(binding = 1) uniform usampler2D u_counts;
uniform int u_samples;
uniform uint u_capacity;        // fragments a pixel holds: K * passes
uniform float u_eps;            // world units

layout(xfb_buffer = 0, xfb_offset = 0) out uvec2 o_pcs; // (triangle of object 0, triangle of object 1)

uvec4 fragment(ivec2 p, uint f)
{
    return texelFetch(u_fragments, ivec3(p, int(f) / u_samples), int(f) % u_samples);
}

void main()
{
    const ivec2 p = v_pixel[0];
    const uint n = min(texelFetch(u_counts, p, 0).r, u_capacity);
    if (n < 2u) return;
    const int skip = v_round[0] * PCS_PER_ROUND;
    // Pixels too shallow for this round's share of PCSs end at once.
    if ((n / 2u) * ((n + 1u) / 2u) <= uint(skip)) return;
    int seen = 0;
    int emitted = 0;
    for (uint i = 0u; i + 1u < n; ++i) {
        const uvec4 a = fragment(p, i);
        const float a_lo = uintBitsToFloat(a.y) - u_eps;
        const float a_hi = uintBitsToFloat(a.z) + u_eps;
        for (uint j = i + 1u; j < n; ++j) {
            const uvec4 b = fragment(p, j);
            if (((a.x ^ b.x) & OBJECT_BIT) == 0u) continue;
            if (uintBitsToFloat(b.y) > a_hi || uintBitsToFloat(b.z) < a_lo) continue;
            if (seen++ < skip) continue;
            o_pcs = (a.x & OBJECT_BIT) == 0u ? uvec2(a.x, b.x & ~OBJECT_BIT)
                                             : uvec2(b.x, a.x & ~OBJECT_BIT);
            EmitVertex();
            if (++emitted == PCS_PER_ROUND) return;
        }
    }
}
