// The intersection volume, per pixel of the fragment lists (conservative
// fragments: every triangle touching the pixel square, with its depth range
// over it, in depth order of the range's lower end). Along the pixel's
// rays each object is inside where its winding number is positive
// (docs/volume.md has the argument):
// - where no fragment's range reaches (a gap), no surface crosses the pixel
//   square at that depth, so the winding number is the same for every ray
//   of the pixel: known exactly, from the gap before and the net crossings
//   of the overlapping ranges between (a cluster), which every ray counts
//   alike and which is therefore the signed area the cluster's triangles
//   cover in the pixel (a whole number; coverage is clipped in floats and
//   rounded, and a sum that is not near a whole number unsettles the rest
//   of the pixel);
// - inside a cluster, a ray's winding number is the one before it plus
//   some of the cluster's crossings: between the sum of its exits and the
//   sum of its entries, and the pixel centre's own crossings give the
//   estimate, kept within those bounds.
// Each object's depth axis becomes pieces (end depth, lowest, highest and
// centre winding number); both objects' pieces merged give the depth where
// both are surely inside (lower bound), possibly inside (upper) and inside
// at the centre (estimate). Each centre crossing of one object inside the
// other at the centre is a sample of the volume's gradient: the CPU turns
// its pixel and triangle into weights at the triangle's corners.
#include "layout.glsl"
#include "abuffer_read.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

uniform int u_height;
uniform uint u_sample_capacity;
uniform uint u_index_base_b;  // object 1's first index in volume_indices

// Bounds of one pixel's work: fragments of one object (MAX_FRAGMENTS, the
// includer's), and pieces.
const int MAX_PIECES = 2 * MAX_FRAGMENTS + 2;
const float kFar = 3.0e38;

// Per-pixel flags (volume_pass.hpp's VolumeFlag).
const uint FLAG_DEEP = 1u;
const uint FLAG_LOST = 2u;
const uint FLAG_UNSETTLED = 4u;
const uint FLAG_COVERED = 8u;

struct VolumeCell {
    int x, y, width, height;
    float depth;
    uint vertex_base[2];  // each object's first vertex in volume_vertices (3 floats a vertex)
    uint pad;
};

layout(std430, binding = BINDING_VOLUME_CELLS) readonly buffer VolumeCells { VolumeCell volume_cells[]; };
layout(std430, binding = BINDING_VOLUME_VERTICES) readonly buffer VolumeVertices { float volume_vertices[]; };
layout(std430, binding = BINDING_VOLUME_INDICES) readonly buffer VolumeIndices { uint volume_indices[]; };
// Per A-buffer pixel: depth (pixels) surely, possibly and at the centre
// inside both; flags | pieces << 8, for the CPU's rounding bound.
layout(std430, binding = BINDING_VOLUME_PIXELS) writeonly buffer VolumePixels { vec4 volume_pixels[]; };
layout(std430, binding = BINDING_VOLUME_SAMPLES) buffer VolumeSamples {
    uint sample_count;  // may pass u_sample_capacity: the caller grows the buffer and runs again
    uint pad0;
    uvec2 samples[];    // (pixel index, fragment ID with the object bit)
};

float piece_end[2][MAX_PIECES];
ivec3 piece_w[2][MAX_PIECES];  // lowest, highest, centre winding number
int pieces[2];
float crossing_depth[2][MAX_FRAGMENTS];
uint crossing_id[2][MAX_FRAGMENTS];
int crossings[2];

vec3 corner(VolumeCell cell, uint object, uint index)
{
    const uint at = 3u * (cell.vertex_base[object] + index);
    return vec3(volume_vertices[at], volume_vertices[at + 1u], volume_vertices[at + 2u]);
}

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// The mean of clamp(x, 0, 1) as x runs evenly from x0 to x1.
float mean_clamped(float x0, float x1)
{
    const float lo = min(x0, x1), hi = max(x0, x1);
    if (hi <= 0.0) return 0.0;
    if (lo >= 1.0) return 1.0;
    if (hi - lo < 1e-6) return clamp(0.5 * (lo + hi), 0.0, 1.0);
    // The run's parts below 0, in [0, 1] (where the mean is the midpoint's)
    // and above 1.
    const float below = clamp(-lo / (hi - lo), 0.0, 1.0);
    const float inside = clamp((1.0 - lo) / (hi - lo), 0.0, 1.0) - below;
    return inside * 0.5 * (max(lo, 0.0) + min(hi, 1.0)) + (1.0 - below - inside);
}

// Edge p -> q's share of a polygon's area inside the unit square: a
// horizontal line's length inside both is the sum, over the edges it
// crosses, of the crossing's direction times clamp(x, 0, 1) (Green's
// theorem on the square's rows), integrated over the edge's rows there.
float edge_share(vec2 p, vec2 q)
{
    if (p.y == q.y) return 0.0;
    const float y0 = max(min(p.y, q.y), 0.0), y1 = min(max(p.y, q.y), 1.0);
    if (y0 >= y1) return 0.0;
    const float slope = (q.x - p.x) / (q.y - p.y);
    const float x0 = p.x + (y0 - p.y) * slope, x1 = p.x + (y1 - p.y) * slope;
    return (q.y > p.y ? 1.0 : -1.0) * (y1 - y0) * mean_clamped(x0, x1);
}

// Signed area of the triangle (a, b, c) inside the unit square, positive
// where it runs counter-clockwise.
float clipped_area(vec2 a, vec2 b, vec2 c) { return edge_share(a, b) + edge_share(b, c) + edge_share(c, a); }

// Twice the signed area of (a, b, p), and whether its sign is certain: the
// products of the differences, which swapping a and b negates exactly (so
// that the two triangles of an edge always disagree on which side p is),
// and Shewchuk's bound on their rounding (floats are correctly rounded in
// GLSL 4.5; precise keeps them from being fused).
bool orient(vec2 a, vec2 b, out float e)
{
    precise float left = (a.x - 0.5) * (b.y - 0.5);
    precise float right = (a.y - 0.5) * (b.x - 0.5);
    e = left - right;
    return abs(e) > 3.0001 * 5.9604645e-8 * (abs(left) + abs(right));
}

bool push_piece(int o, float end, ivec3 w)
{
    if (pieces[o] >= MAX_PIECES) return false;
    piece_end[o][pieces[o]] = end;
    piece_w[o][pieces[o]] = w;
    ++pieces[o];
    return true;
}

// The current cluster's centre crossings, by depth.
float centre_depth[MAX_FRAGMENTS];
int centre_sign[MAX_FRAGMENTS];

// The net crossings of object o's fragments first..last of the pixel (one
// cluster) from the area they cover in the pixel square, for a cluster
// where some centre test was too close to call; `settled` false where the
// areas' sum is not near a whole number.
int covered_crossings(uint o, VolumeCell cell, vec2 square, uint first, uint last, out bool settled)
{
    const uint index_base = o == 0u ? 0u : u_index_base_b;
    float coverage = 0.0;
    for (uint f = first; f <= last; ++f) {
        const uvec4 frag = fragment(f);
        if (((frag.x & OBJECT_BIT) != 0u) != (o == 1u)) continue;
        const uint at = index_base + 3u * (frag.x & ~OBJECT_BIT);
        const vec2 pa = corner(cell, o, volume_indices[at]).xy - square;
        const vec2 pb = corner(cell, o, volume_indices[at + 1u]).xy - square;
        const vec2 pc = corner(cell, o, volume_indices[at + 2u]).xy - square;
        // Counter-clockwise seen along +w: the ray leaves there.
        coverage -= clipped_area(pa, pb, pc);
    }
    const float whole = round(coverage);
    settled = abs(coverage - whole) <= 0.25;
    return int(whole);
}

// Object o's pieces from the pixel's n fragments; false where they pass
// the bounds (a deep pixel). `unsettled` is set where a cluster's crossings
// could not be counted.
bool build_pieces(uint o, VolumeCell cell, vec2 square, uint n, inout bool unsettled, inout bool covered)
{
    const int k = int(o);
    pieces[k] = 0;
    crossings[k] = 0;
    int w = 0;  // the winding number in the gap being crossed
    bool known = true;
    bool open = false, close_call = false;
    float start = 0.0, end = 0.0;
    uint first = 0u, last = 0u;
    int entries = 0, exits = 0, centres = 0, net = 0;
    const uint index_base = o == 0u ? 0u : u_index_base_b;
    for (uint f = 0u; f <= n; ++f) {
        uvec4 frag = uvec4(0u);
        float lo = kFar, hi = kFar;
        if (f < n) {
            frag = fragment(f);
            if (((frag.x & OBJECT_BIT) != 0u) != (o == 1u)) continue;
            lo = uintBitsToFloat(frag.y);
            hi = uintBitsToFloat(frag.z);
        }
        if (open && (f == n || lo > end)) {
            // The cluster [start, end] closes: the gap before it, then its
            // pieces between centre crossings.
            const ivec3 gap = known ? ivec3(w) : ivec3(0, 1, clamp(w, 0, 1));
            if (!push_piece(k, start, gap)) return false;
            const int least = known ? w + exits : 0, most = known ? w + entries : max(w + entries, 1);
            int centre = w;
            for (int i = 0; i < centres; ++i) {
                if (!push_piece(k, centre_depth[i], ivec3(least, most, clamp(centre, least, most)))) return false;
                centre += centre_sign[i];
            }
            if (!push_piece(k, end, ivec3(least, most, clamp(centre, least, most)))) return false;
            // The centre's crossings count the cluster's for every ray of
            // the pixel where each test was certain; else the covered areas
            // do. A cluster that reaches past the cell's far side may have
            // lost triangles there, and nothing after it counts.
            if (close_call && end < cell.depth) {
                bool settled;
                net = covered_crossings(o, cell, square, first, last, settled);
                covered = true;
                if (!settled) known = false;
            }
            if (!known) unsettled = true;
            w += net;
            open = false;
        }
        if (f == n) break;
        if (crossings[k] >= MAX_FRAGMENTS || centres >= MAX_FRAGMENTS) return false;
        if (!open) {
            open = true;
            close_call = false;
            start = lo;
            end = hi;
            first = f;
            entries = exits = centres = net = 0;
        }
        end = max(end, hi);
        last = f;

        const uint at = index_base + 3u * (frag.x & ~OBJECT_BIT);
        const vec3 a = corner(cell, o, volume_indices[at]);
        const vec3 b = corner(cell, o, volume_indices[at + 1u]);
        const vec3 c = corner(cell, o, volume_indices[at + 2u]);
        const vec2 pa = a.xy - square, pb = b.xy - square, pc = c.xy - square;
        // Seen along +w, a counter-clockwise triangle faces away from the
        // eye: the ray leaves the object there. A nearly edge-on triangle
        // may be either.
        const float doubled = cross2(pb - pa, pc - pa);
        const vec2 extent = max(pa, max(pb, pc)) - min(pa, min(pb, pc));
        if (abs(doubled) <= 1e-6 * dot(extent, extent)) {
            ++entries;
            --exits;
        } else if (doubled > 0.0) {
            --exits;
        } else {
            ++entries;
        }

        // Does the triangle hold the pixel centre? Its three edges' signs
        // there, each certain or not.
        float ea, eb, ec;
        const bool certain = orient(pb, pc, ea) && orient(pc, pa, eb) && orient(pa, pb, ec);
        if (!certain) {
            close_call = true;
            continue;
        }
        const bool inside = (ea > 0.0 && eb > 0.0 && ec > 0.0) || (ea < 0.0 && eb < 0.0 && ec < 0.0);
        if (!inside) continue;
        const int sign = ea > 0.0 ? -1 : 1;
        net += sign;
        // Barycentric depth: a corner's weight is the opposite edge's function.
        const float depth = clamp((ea * a.z + eb * b.z + ec * c.z) / (ea + eb + ec), lo, hi);
        // Sorted in by depth: the cluster's crossings are few.
        centre_depth[centres] = depth;
        centre_sign[centres] = sign;
        for (int i = centres++; i > 0 && centre_depth[i - 1] > depth; --i) {
            centre_depth[i] = centre_depth[i - 1];
            centre_sign[i] = centre_sign[i - 1];
            centre_depth[i - 1] = depth;
            centre_sign[i - 1] = sign;
        }
        crossing_depth[k][crossings[k]] = depth;
        crossing_id[k][crossings[k]] = frag.x;
        ++crossings[k];
    }
    const ivec3 after = known ? ivec3(w) : ivec3(0, 1, clamp(w, 0, 1));
    return push_piece(k, kFar, after);
}

// Object o's centre winding number at depth z.
int centre_winding(int o, float z)
{
    for (int i = 0; i < pieces[o]; ++i)
        if (z <= piece_end[o][i]) return piece_w[o][i].z;
    return 0;
}

void main()
{
    const ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= u_width || p.y >= u_height) return;
    const uint pixel = uint(p.y) * uint(u_width) + uint(p.x);
    const uint n = open_pixel(p);
    if (n == 0u) {
        volume_pixels[pixel] = vec4(0.0);
        return;
    }
    // Where one object has no fragment, nothing is inside both.
    uint objects = 0u;
    for (uint f = 0u; f < n && objects != 3u; ++f) objects |= (fragment(f).x & OBJECT_BIT) != 0u ? 2u : 1u;
    if (objects != 3u && n == list_counts[pixel]) {
        volume_pixels[pixel] = vec4(0.0);
        return;
    }
    const VolumeCell cell = volume_cells[fragment(0u).w];
    const vec2 square = vec2(p - ivec2(cell.x, cell.y));
    uint flags = n < list_counts[pixel] ? FLAG_LOST : 0u;
    bool unsettled = false, covered = false;
    const bool fits = build_pieces(0u, cell, square, n, unsettled, covered) &&
                      build_pieces(1u, cell, square, n, unsettled, covered);
    if (unsettled) flags |= FLAG_UNSETTLED;
    if (covered) flags |= FLAG_COVERED;
    if (!fits) flags |= FLAG_DEEP;
    if ((flags & (FLAG_DEEP | FLAG_LOST)) != 0u) {
        // Fragments left out: only the trivial bounds hold.
        volume_pixels[pixel] = vec4(0.0, cell.depth, 0.0, uintBitsToFloat(flags));
        return;
    }

    // Both objects' pieces merged over the cell's depth.
    float lower = 0.0, upper = 0.0, estimate = 0.0;
    float z = 0.0;
    int i = 0, j = 0;
    while (z < cell.depth && i < pieces[0] && j < pieces[1]) {
        const float e = min(min(piece_end[0][i], piece_end[1][j]), cell.depth);
        if (e > z) {
            const ivec3 a = piece_w[0][i], b = piece_w[1][j];
            const float length = e - z;
            if (a.x > 0 && b.x > 0) lower += length;
            if (a.y > 0 && b.y > 0) upper += length;
            if (a.z > 0 && b.z > 0) estimate += length;
            z = e;
        }
        if (piece_end[0][i] <= e) ++i;
        if (piece_end[1][j] <= e) ++j;
    }
    volume_pixels[pixel] = vec4(lower, upper, estimate, uintBitsToFloat(flags | uint(pieces[0] + pieces[1]) << 8));

#if GRADIENT
    for (int o = 0; o < 2; ++o) {
        for (int c = 0; c < crossings[o]; ++c) {
            if (centre_winding(1 - o, crossing_depth[o][c]) <= 0) continue;
            const uint k = atomicAdd(sample_count, 1u);
            if (k < u_sample_capacity) samples[k] = uvec2(pixel, crossing_id[o][c]);
        }
    }
#endif
}
