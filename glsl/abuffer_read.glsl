// Reading one pixel's captured fragments from either A-buffer, so that one
// reduction serves both: open_pixel(p) returns how many fragments pixel p
// holds, then fragment(f) gives the f-th of them (f < that count). The lists
// also open the pixel of a run's slot: open_slot(s, rank) returns the count
// of the pixel that slot s belongs to, and its rank there.
// ABUFFER_LISTS 1: the fragment lists (fragment_lists.cpp); 0: the
// stencil-routed multisample layers (abuffer.cpp).
uniform int u_width;            // A-buffer width in pixels
uniform uint u_capacity;        // stencil: K * passes a pixel; lists: fragments the lists hold

#if ABUFFER_LISTS
layout(std430, binding = BINDING_LIST_COUNTS) readonly buffer ListCounts { uint list_counts[]; };
layout(std430, binding = BINDING_LIST_HEADS) readonly buffer ListHeads { uint list_heads[]; };
layout(std430, binding = BINDING_LIST_ROWS) readonly buffer ListRows { uint list_rows[]; };
layout(std430, binding = BINDING_LIST_FRAGMENTS) readonly buffer ListFragments { uvec4 list_fragments[]; };
layout(std430, binding = BINDING_LIST_INDEX) readonly buffer ListIndex { uint list_index[]; };
layout(std430, binding = BINDING_LIST_PIXELS) readonly buffer ListPixels { uvec2 list_pixels[]; };

uint g_first;

uint open_pixel(ivec2 p)
{
    const uint i = uint(p.y) * uint(u_width) + uint(p.x);
    const uint n = list_counts[i];
    g_first = list_rows[p.y] + list_heads[i];
    // Past the buffer's end (a memory bound reached): only what fits.
    return g_first >= u_capacity ? 0u : min(n, u_capacity - g_first);
}

uint open_slot(uint s, out uint rank)
{
    const uvec2 at = list_pixels[list_index[s]];
    rank = at.y;
    g_first = s - at.y;
    return min(list_counts[at.x], u_capacity - g_first);
}

uvec4 fragment(uint f) { return list_fragments[list_index[g_first + f]]; }
#else
layout(binding = 0) uniform usampler2DMSArray u_fragments;
layout(binding = 1) uniform usampler2D u_counts;
uniform int u_samples;

ivec2 g_pixel;

uint open_pixel(ivec2 p)
{
    g_pixel = p;
    return min(texelFetch(u_counts, p, 0).r, u_capacity);
}

uvec4 fragment(uint f) { return texelFetch(u_fragments, ivec3(g_pixel, int(f) / u_samples), int(f) % u_samples); }
#endif
