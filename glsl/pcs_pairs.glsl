// PCS generation (the paper's section 4.3), shared by the geometry-shader and
// compute reductions: every pair of a pixel's fragments of different objects
// whose depth intervals come within the cell's eps is a potentially colliding
// set; in a self-collision cell, pairs of one object's triangles that share
// no vertex index. A pixel's fragments all come from one cell (one query's
// view). The includer defines emit(uvec3 pcs), returning false to stop, and
// calls pixel_pairs(p, skip) for the PCSs of pixel p after its first `skip`,
// or (fragment lists) sweep_pairs() for those of one slot.
layout(std430, binding = BINDING_PAIRINGS) readonly buffer Pairings { Pairing pairings[]; }; // per cell
layout(std430, binding = BINDING_INDICES) readonly buffer Indices { uint indices[]; };      // 3 a triangle

// Written out, not as loops: llvmpipe ends a shader's loops silently after
// 65535 iterations in all (LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop
// of an invocation), and the pair loops below must keep all of that budget.
uvec3 corners(uint base, uint t)
{
    return uvec3(indices[3u * (base + t)], indices[3u * (base + t) + 1u], indices[3u * (base + t) + 2u]);
}

bool adjacent(uvec3 a, uint base, uint t)
{
    const uvec3 b = corners(base, t);
    return any(equal(a, b.xxx)) || any(equal(a, b.yyy)) || any(equal(a, b.zzz));
}

bool emit(uvec3 pcs);

// Most PCSs n fragments can form: floor(n/2) * ceil(n/2) across two objects,
// n(n-1)/2 within one.
uint most_pairs(uint n, bool self) { return self ? n * (n - 1u) / 2u : (n / 2u) * ((n + 1u) / 2u); }

// The PCSs of the open pixel's fragment i with its fragments from .. to-1
// (not i), emitted after the first `skip` that `seen` counts. With `sweep`
// the fragments from .. to-1 are in depth order (list_sort.comp) and the
// loop ends at the first one too deep to pair, since the later ones are
// deeper still. False once emit() stops.
bool later_pairs_in(uint i, uint from, uint to, int skip, inout int seen, bool sweep)
{
    const uvec4 a = fragment(i);
    const uint cell = a.w;
    const float eps = pairings[cell].eps;
    const bool self = pairings[cell].self_offset >= 0;
    const uint base = uint(max(pairings[cell].self_offset, 0));
    const float a_lo = uintBitsToFloat(a.y) - eps;
    const float a_hi = uintBitsToFloat(a.z) + eps;
    // Fragment i's corners, read once for all its pairs.
    const uvec3 a_corners = self ? corners(base, a.x) : uvec3(0u);
    for (uint j = from; j < to; ++j) {
        const uvec4 b = fragment(j);
        if (sweep && uintBitsToFloat(b.y) > a_hi) break;
        if (self ? a.x == b.x : ((a.x ^ b.x) & OBJECT_BIT) == 0u) continue;
        if (uintBitsToFloat(b.y) > a_hi || uintBitsToFloat(b.z) < a_lo) continue;
        if (self && adjacent(a_corners, base, b.x)) continue;
        if (seen++ < skip) continue;
        const uvec3 pcs = self ? uvec3(cell, min(a.x, b.x), max(a.x, b.x))
                               : (a.x & OBJECT_BIT) == 0u ? uvec3(cell, a.x, b.x & ~OBJECT_BIT)
                                                           : uvec3(cell, b.x, a.x & ~OBJECT_BIT);
        if (!emit(pcs)) return false;
    }
    return true;
}

bool later_pairs(uint i, uint n, int skip, inout int seen) { return later_pairs_in(i, i + 1u, n, skip, seen, false); }

void pixel_pairs(ivec2 p, int skip)
{
    const uint n = open_pixel(p);
    if (n < 2u) return;
    // Pixels too shallow for this round's share of PCSs end at once.
    if (most_pairs(n, pairings[fragment(0u).w].self_offset >= 0) <= uint(skip)) return;
    int seen = 0;
    for (uint i = 0u; i + 1u < n; ++i)
        if (!later_pairs(i, n, skip, seen)) return;
}

#if ABUFFER_LISTS
// The PCSs of slot s with the slots of its sweep (list_sort.comp), from its
// sweep's start + `skip`, at most `most` of them: a self-collision cell's
// slot meets the later slots of its run, a two-object cell's those of the
// other object's part that come after it in key order.
void sweep_pairs(uint s, uint skip, uint most)
{
    open_slots();
    const uvec2 sweep = sweep_of(s);
    const bool self = pairings[fragment(s).w].self_offset >= 0;
    const uint from = (self ? s + 1u : sweep.x) + skip;
    int seen = 0;
    if (from < sweep.y) later_pairs_in(s, from, min(sweep.y, from + most), 0, seen, true);
}
#endif
