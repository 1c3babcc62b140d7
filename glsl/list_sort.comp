// Fragment lists, last step: each pixel's run sorted, so that the PCS
// reduction meets only the fragments that can pair instead of every pair:
// object 0's fragments first, then object 1's, each part in depth order
// (list_key.glsl). A fragment of object 0 then pairs only with object 1's
// from the first one after it in key order up to where their depths pass
// its own by more than eps, and the other way round, so that each pair of
// the two objects is met once, from the fragment first in key order; in a
// self-collision run (one object) a fragment meets the ones after it.
// One invocation a slot of the runs (list_bucket.comp's arrival order):
// counting the run's keys below its own in its object's part gives its
// place, and in the other object's part where its sweep starts. The
// fragment goes to its place in list_sorted, the range of its two-object
// sweep (first slot, end) to list_pixels; a self-collision sweep runs from
// the next slot to the same end.
#include "layout.glsl"
#include "list_key.glsl"

// Eight SIMD groups (of 8 lanes on llvmpipe's 256 bits) a workgroup, which
// spreads llvmpipe's fixed cost per workgroup (about 0.12 us). llvmpipe
// ends a shader's loops silently after 65535 iterations in all, so runs
// longer than CHUNK are counted a CHUNK at a time, gl_WorkGroupID.z choosing
// which, into list_ranks (CHUNKED 1), and a second step (u_step 2) files
// the fragments. In a run of LONG slots or more, the BLOCKED 1 variant files
// each block of SLOTS slots (slots SLOTS * i to SLOTS * i + SLOTS - 1) that
// lies in it, one invocation a block with one loop over the run: each key
// read serves SLOTS comparisons, and on llvmpipe the read (a gather over the
// lanes) is most of what a step of that loop costs. The other slots, one
// invocation each, as before.
layout(local_size_x = 64) in;
const uint CHUNK = LIST_SORT_CHUNK;

layout(std430, binding = BINDING_LIST_COUNTS) readonly buffer ListCounts { uint list_counts[]; };
layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_FRAGMENTS) readonly buffer ListFragments { uvec4 list_fragments[]; };
layout(std430, binding = BINDING_LIST_PIXELS) writeonly buffer ListPixels { uvec2 list_pixels[]; };
layout(std430, binding = BINDING_LIST_RUN_KEYS) readonly buffer ListRunKeys { uvec2 list_run_keys[]; };
layout(std430, binding = BINDING_LIST_RUN_SOURCES) readonly buffer ListRunSources { uint list_run_sources[]; };
layout(std430, binding = BINDING_LIST_RUN_PIXELS) readonly buffer ListRunPixels { uint list_run_pixels[]; };
layout(std430, binding = BINDING_LIST_SORTED) writeonly buffer ListSorted { uvec4 list_sorted[]; };
#if CHUNKED
layout(std430, binding = BINDING_LIST_RANKS) buffer ListRanks { uvec4 list_ranks[]; };
uniform int u_step;
#endif

uniform uint u_slots;           // fragments held
uniform uint u_long;            // LONG where the BLOCKED variant runs, else more than any run
const uint SLOTS = LIST_SORT_SLOTS, LONG = LIST_SORT_LONG;

// Over slots from..to of a run: the keys below `key` in its own object's
// part and in the other's, and the fragments of the second object.
uvec3 count_ranks(uvec2 key, bool second, uint from, uint to)
{
    uvec3 ranks = uvec3(0u);
    for (uint j = from; j < to; ++j) {
        const uvec2 other = list_run_keys[j];
        const bool other_second = (other.y & OBJECT_BIT) != 0u;
        const uint below = key_before(other, key) ? 1u : 0u;
        ranks += uvec3(other_second == second ? below : 0u, other_second == second ? 0u : below, uint(other_second));
    }
    return ranks;
}

// Slot s of the run of n slots from `first` to its place, with its sweep.
void file(uint s, bool second, uint first, uint n, uvec3 ranks)
{
    const uint firsts = n - ranks.z;  // object 0's fragments
    const uint place = first + (second ? firsts : 0u) + ranks.x;
    list_sorted[place] = list_fragments[list_run_sources[s]];
    list_pixels[place] = second ? uvec2(first + ranks.y, first + firsts) : uvec2(first + firsts + ranks.y, first + n);
}

// A slot's run: its first slot and its length (past the buffer's end, a
// memory bound reached, only what fits).
uvec2 run_of(uint s)
{
    const uint pixel = list_run_pixels[s];
    const uint first = list_heads[pixel];
    return uvec2(first, min(list_counts[pixel], u_slots - first));
}

// Whether slot s's block of SLOTS slots lies in one run of `run`'s length
// (s's), long enough for the BLOCKED variant.
bool blocked(uint s, uvec2 run, uint least)
{
    const uint base = s - s % SLOTS, last = min(base + SLOTS, u_slots) - 1u;
    return run.y >= least && base >= run.x && last < run.x + run.y;
}

#if BLOCKED
void main()
{
    const uint base = ((gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x +
                       gl_LocalInvocationID.x) *
                      SLOTS;
    if (base >= u_slots) return;
    const uint last = min(base + SLOTS, u_slots) - 1u;
    const uvec2 run = run_of(base);
    if (!blocked(base, run, LONG)) return;
    uvec2 keys[SLOTS];
    uvec3 ranks[SLOTS];
    for (uint q = 0u; q < SLOTS; ++q) {
        keys[q] = list_run_keys[min(base + q, last)];
        ranks[q] = uvec3(0u);
    }
    for (uint j = run.x; j < run.x + run.y; ++j) {
        const uvec2 other = list_run_keys[j];
        const bool other_second = (other.y & OBJECT_BIT) != 0u;
        for (uint q = 0u; q < SLOTS; ++q) {
            const uint below = key_before(other, keys[q]) ? 1u : 0u;
            const bool same = other_second == ((keys[q].y & OBJECT_BIT) != 0u);
            ranks[q] += uvec3(same ? below : 0u, same ? 0u : below, uint(other_second));
        }
    }
    for (uint q = 0u; q < SLOTS; ++q)
        if (base + q <= last) file(base + q, (keys[q].y & OBJECT_BIT) != 0u, run.x, run.y, ranks[q]);
}
#else
void main()
{
    const uint s = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * gl_WorkGroupSize.x +
                   gl_LocalInvocationID.x;
    if (s >= u_slots) return;
    const uvec2 run = run_of(s);
    const uint first = run.x, n = run.y;
#if !CHUNKED
    if (blocked(s, run, u_long)) return;  // the BLOCKED variant's
#endif
    const uvec2 key = list_run_keys[s];
    const bool second = (key.y & OBJECT_BIT) != 0u;
#if CHUNKED
    if (u_step == 1) {
        const uint from = first + gl_WorkGroupID.z * CHUNK;
        const uvec3 part = count_ranks(key, second, from, min(first + n, from + CHUNK));
        if (part.x > 0u) atomicAdd(list_ranks[s].x, part.x);
        if (part.y > 0u) atomicAdd(list_ranks[s].y, part.y);
        if (part.z > 0u) atomicAdd(list_ranks[s].z, part.z);
        return;
    }
    const uvec3 ranks = list_ranks[s].xyz;
#else
    const uvec3 ranks = count_ranks(key, second, first, first + n);
#endif
    file(s, second, first, n, ranks);
}
#endif
