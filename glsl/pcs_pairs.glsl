// PCS generation (the paper's section 4.3), shared by the geometry-shader and
// compute reductions: every pair of a pixel's fragments of different objects
// whose depth intervals come within the cell's eps is a potentially colliding
// set; in a self-collision cell, pairs of one object's triangles that share
// no vertex index. A pixel's fragments all come from one cell (one query's
// view). The includer defines emit(uvec3 pcs), returning false to stop, and
// calls pixel_pairs(p, skip) to emit the PCSs of pixel p after the first `skip`.
layout(std430, binding = BINDING_PAIRINGS) readonly buffer Pairings { Pairing pairings[]; }; // per cell
layout(std430, binding = BINDING_INDICES) readonly buffer Indices { uint indices[]; };      // 3 a triangle

bool adjacent(uint base, uint s, uint t)
{
    for (uint i = 0u; i < 3u; ++i)
        for (uint j = 0u; j < 3u; ++j)
            if (indices[3u * (base + s) + i] == indices[3u * (base + t) + j]) return true;
    return false;
}

bool emit(uvec3 pcs);

// Most PCSs n fragments can form: floor(n/2) * ceil(n/2) across two objects,
// n(n-1)/2 within one.
uint most_pairs(uint n, bool self) { return self ? n * (n - 1u) / 2u : (n / 2u) * ((n + 1u) / 2u); }

void pixel_pairs(ivec2 p, int skip)
{
    const uint n = open_pixel(p);
    if (n < 2u) return;
    const uint cell = fragment(0u).w;
    const float eps = pairings[cell].eps;
    const bool self = pairings[cell].self_offset >= 0;
    const uint base = uint(max(pairings[cell].self_offset, 0));
    // Pixels too shallow for this round's share of PCSs end at once.
    if (most_pairs(n, self) <= uint(skip)) return;
    int seen = 0;
    for (uint i = 0u; i + 1u < n; ++i) {
        const uvec4 a = fragment(i);
        const float a_lo = uintBitsToFloat(a.y) - eps;
        const float a_hi = uintBitsToFloat(a.z) + eps;
        for (uint j = i + 1u; j < n; ++j) {
            const uvec4 b = fragment(j);
            if (self ? a.x == b.x : ((a.x ^ b.x) & OBJECT_BIT) == 0u) continue;
            if (uintBitsToFloat(b.y) > a_hi || uintBitsToFloat(b.z) < a_lo) continue;
            if (self && adjacent(base, a.x, b.x)) continue;
            if (seen++ < skip) continue;
            const uvec3 pcs = self ? uvec3(cell, min(a.x, b.x), max(a.x, b.x))
                                   : (a.x & OBJECT_BIT) == 0u ? uvec3(cell, a.x, b.x & ~OBJECT_BIT)
                                                               : uvec3(cell, b.x, a.x & ~OBJECT_BIT);
            if (!emit(pcs)) return;
        }
    }
}
