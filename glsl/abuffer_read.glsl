// Reading one pixel's captured fragments from either A-buffer, so that one
// reduction serves both: open_pixel(p) returns how many fragments pixel p
// holds, then fragment(f) gives the f-th of them (f < that count). The lists
// also open all their slots at once (open_slots()), each pixel's run sorted
// (list_sort.comp), with each slot's sweep range (sweep_of(s)); stencil
// routing holds a pixel's fragments in arrival order.
// ABUFFER_LISTS 1: the fragment lists (fragment_lists.cpp); 0: the
// stencil-routed multisample layers (stencil_routing.cpp); each A-buffer
// names its variant (ABuffer::read_defines).
uniform int u_width;            // A-buffer width in pixels
uniform uint u_capacity;        // stencil: K * passes a pixel; lists: fragments the lists hold

#if ABUFFER_LISTS
// The sorted runs (list_sort.comp) and per slot its sweep's range.
layout(std430, binding = BINDING_LIST_COUNTS) readonly buffer ListCounts { uint list_counts[]; };
layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_SORTED) readonly buffer ListSorted { uvec4 list_sorted[]; };
layout(std430, binding = BINDING_LIST_PIXELS) readonly buffer ListPixels { uvec2 list_sweeps[]; };

uint g_first;

uint open_pixel(ivec2 p)
{
    const uint i = uint(p.y) * uint(u_width) + uint(p.x);
    const uint n = list_counts[i];
    g_first = list_heads[i];
    // Past the buffer's end (a memory bound reached): only what fits.
    return g_first >= u_capacity ? 0u : min(n, u_capacity - g_first);
}

// The slots as one array: fragment(s) is slot s.
void open_slots() { g_first = 0u; }

// The range of slots slot s's two-object sweep covers (list_sort.comp).
uvec2 sweep_of(uint s) { return list_sweeps[s]; }

uvec4 fragment(uint f) { return list_sorted[g_first + f]; }
#else
layout(binding = TEXTURE_UNIT_FRAGMENTS) uniform usampler2DMSArray u_fragments;
layout(binding = TEXTURE_UNIT_COUNTS) uniform usampler2D u_counts;
uniform int u_samples;

ivec2 g_pixel;

uint open_pixel(ivec2 p)
{
    g_pixel = p;
    return min(texelFetch(u_counts, p, 0).r, u_capacity);
}

uvec4 fragment(uint f) { return texelFetch(u_fragments, ivec3(g_pixel, int(f) / u_samples), int(f) % u_samples); }
#endif
