// PCS generation and stream reduction (the paper's section 4.3): for one
// pixel, every pair of fragments of different objects whose depth intervals
// come within u_eps is a potentially colliding set; each is emitted as one
// point into the transform-feedback buffer, so only PCSs are read back.
// A pixel can hold more PCSs than one invocation may emit (PCS_PER_ROUND,
// bounded by GL_MAX_GEOMETRY_OUTPUT_VERTICES): round r, the instance, emits
// the r-th PCS_PER_ROUND of them. A pixel's fragments all come from one
// cell (one query's view), whose pairing says its eps and whether the pairs
// are of one object instead (self-collision), from triangles that share no
// vertex index.
layout(points) in;
layout(points, max_vertices = PCS_PER_ROUND) out;

flat in ivec2 v_pixel[];
flat in int v_round[];

layout(binding = 0) uniform usampler2DMSArray u_fragments;
layout(binding = 1) uniform usampler2D u_counts;
uniform int u_samples;
uniform uint u_capacity;        // fragments a pixel holds: K * passes

struct Pairing {
    float eps;                  // world units
    int self_offset;            // -1: pairs across two objects; else the object's first triangle in indices[]
};
layout(std430, binding = 7) readonly buffer Pairings { Pairing pairings[]; }; // per cell
layout(std430, binding = 5) readonly buffer Indices { uint indices[]; };      // self-collision: 3 a triangle

bool adjacent(uint base, uint s, uint t)
{
    for (uint i = 0u; i < 3u; ++i)
        for (uint j = 0u; j < 3u; ++j)
            if (indices[3u * (base + s) + i] == indices[3u * (base + t) + j]) return true;
    return false;
}

// (cell, triangle of object 0, of object 1), or (cell, lower, higher)
layout(xfb_buffer = 0, xfb_offset = 0) out uvec3 o_pcs;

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
    const uint cell = fragment(p, 0u).w;
    const float eps = pairings[cell].eps;
    const bool self = pairings[cell].self_offset >= 0;
    const uint base = uint(max(pairings[cell].self_offset, 0));
    // Pixels too shallow for this round's share of PCSs end at once.
    const uint most = self ? n * (n - 1u) / 2u : (n / 2u) * ((n + 1u) / 2u);
    if (most <= uint(skip)) return;
    int seen = 0;
    int emitted = 0;
    for (uint i = 0u; i + 1u < n; ++i) {
        const uvec4 a = fragment(p, i);
        const float a_lo = uintBitsToFloat(a.y) - eps;
        const float a_hi = uintBitsToFloat(a.z) + eps;
        for (uint j = i + 1u; j < n; ++j) {
            const uvec4 b = fragment(p, j);
            if (self ? a.x == b.x : ((a.x ^ b.x) & OBJECT_BIT) == 0u) continue;
            if (uintBitsToFloat(b.y) > a_hi || uintBitsToFloat(b.z) < a_lo) continue;
            if (self && adjacent(base, a.x, b.x)) continue;
            if (seen++ < skip) continue;
            if (self)
                o_pcs = uvec3(cell, min(a.x, b.x), max(a.x, b.x));
            else
                o_pcs = (a.x & OBJECT_BIT) == 0u ? uvec3(cell, a.x, b.x & ~OBJECT_BIT)
                                                  : uvec3(cell, b.x, a.x & ~OBJECT_BIT);
            EmitVertex();
            if (++emitted == PCS_PER_ROUND) return;
        }
    }
}
