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
uniform uint u_canary;  // 2: the iterations of the loop that finds a cut (main)

// Bounds of one pixel's work: fragments of one object (MAX_FRAGMENTS, the
// includer's), and pieces.
const int MAX_PIECES = 2 * MAX_FRAGMENTS + 2;
const float kFar = 3.0e38;

// Per-pixel flags (volume_pass.hpp's VolumeFlag).
const uint FLAG_DEEP = 1u;
const uint FLAG_LOST = 2u;
const uint FLAG_UNSETTLED = 4u;
const uint FLAG_COVERED = 8u;
const uint FLAG_CUT = 16u;

struct VolumeCell {
    int x, y;
    float depth;
    uint triangle_base;       // its view's first triangle in volume_triangles
    uint backward;            // bit o: object o's winding numbers are counted from behind
    float roi_near, roi_far;  // the ROI's depth range, pixels, where the volume is integrated
};

// The cells as gpu::VolumeCell lays them out, 3 uvec4 a cell: read whole
// (on llvmpipe a load costs a loop over the SIMD lanes, whatever its width).
layout(std430, binding = BINDING_VOLUME_CELLS) readonly buffer VolumeCells { uvec4 volume_cells[]; };
// Each view's drawn triangles (the fragments' IDs number them in their
// view, with the object bit), their corners a, b, c in its pixels, 3 vec4 a
// triangle: (a.x, a.y, b.x, b.y), (c.x, c.y, a's depth, b's depth), (c's
// depth, unused): the centre test takes two loads, a crossing's depth one
// more.
layout(std430, binding = BINDING_VOLUME_TRIANGLES) readonly buffer VolumeTriangles { vec4 volume_triangles[]; };
// Per A-buffer pixel: depth (pixels) surely, possibly and at the centre
// inside both; flags | pieces << 8, for the CPU's rounding bound.
layout(std430, binding = BINDING_VOLUME_PIXELS) writeonly buffer VolumePixels { vec4 volume_pixels[]; };
layout(std430, binding = BINDING_VOLUME_SAMPLES) buffer VolumeSamples {
    uint sample_count;  // may pass u_sample_capacity: the caller grows the buffer and runs again
    uint pad0;
    uvec2 samples[];    // (pixel index, fragment ID with the object bit)
};

float piece_end[2][MAX_PIECES];
// Whether the piece's lowest (bit 0), highest (1) and centre (2) winding
// numbers are positive: all the merge asks of them, in one store a piece
// (on llvmpipe each store to a per-lane place is a loop over the lanes).
uint piece_inside[2][MAX_PIECES];
int pieces[2];
float crossing_depth[2][MAX_FRAGMENTS];
// A crossing's fragment ID, its object bit (the array's object tells it)
// standing for whether the ray enters there: one array less to keep sorted.
uint crossing_id[2][MAX_FRAGMENTS];
int crossings[2];

VolumeCell cell_of(uint c)
{
    const uvec4 size = volume_cells[3u * c], view = volume_cells[3u * c + 1u], range = volume_cells[3u * c + 2u];
    return VolumeCell(int(size.x), int(size.y), uintBitsToFloat(view.x), view.y, view.z, uintBitsToFloat(view.w),
                      uintBitsToFloat(range.x));
}

// Where the triangle of fragment ID `id` starts in volume_triangles.
uint triangle_at(VolumeCell cell, uint id) { return 3u * (cell.triangle_base + (id & ~OBJECT_BIT)); }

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
    piece_inside[o][pieces[o]] = (w.x > 0 ? 1u : 0u) | (w.y > 0 ? 2u : 0u) | (w.z > 0 ? 4u : 0u);
    ++pieces[o];
    return true;
}

// The net crossings of fragments first..last of the pixel (one cluster of
// one object) from the area they cover in the pixel square, for a cluster
// where some centre test was too close to call; `settled` false where the
// areas' sum is not near a whole number.
int covered_crossings(VolumeCell cell, vec2 square, uint first, uint last, out bool settled)
{
    float coverage = 0.0;
    for (uint f = first; f <= last; ++f) {
        const uint t = triangle_at(cell, fragment(f).x);
        const vec4 ab = volume_triangles[t], c_depths = volume_triangles[t + 1u];
        const vec2 pa = ab.xy - square, pb = ab.zw - square, pc = c_depths.xy - square;
        // Counter-clockwise seen along +w: the ray leaves there.
        coverage -= clipped_area(pa, pb, pc);
    }
    const float whole = round(coverage);
    settled = abs(coverage - whole) <= 0.25;
    return int(whole);
}

// One object's clusters (one object at a time): depth range, net crossings,
// entries and exits (each a bound on what part of the cluster a ray
// crosses), whether the net is a whole number, where its centre crossings
// end in crossing_*[o].
// The counts packed (on llvmpipe each store to a per-lane place is a loop
// over the lanes): entries | -exits << 16 in cluster_counts, net + 32768 |
// crossings' end << 16 | settled << 31 in cluster_state; kMostFragmentsHeld
// keeps them below 1 << 15.
float cluster_start[MAX_FRAGMENTS], cluster_end[MAX_FRAGMENTS];
uint cluster_counts[MAX_FRAGMENTS], cluster_state[MAX_FRAGMENTS];
int entries_of(uint counts) { return int(counts & 0xFFFFu); }
int exits_of(uint counts) { return -int(counts >> 16); }
int net_of(uint state) { return int(state & 0xFFFFu) - 32768; }
int crossings_of(uint state) { return int((state >> 16) & 0x7FFFu); }
bool settled_of(uint state) { return (state >> 31) != 0u; }

// Margin for depth comparisons against the ROI's sides: eight units of
// the last place of the cell's depth, above the rounding of any depth in it.
float depth_margin(VolumeCell cell) { return max(cell.depth, 1.0) * 1e-6; }
// A pixel's result where only the trivial bounds hold: none of its depth
// surely inside both, all of the ROI's possibly, no estimate.
vec4 trivial_bounds(VolumeCell cell, uint flags)
{
    return vec4(0.0, cell.roi_far - cell.roi_near + 4.0 * depth_margin(cell), 0.0, uintBitsToFloat(flags));
}
// "Any winding number": neither surely nor possibly ruled out.
const int kUnknown = 1 << 20;
// The most fragments a pixel takes (more: a deep pixel), so that the
// clusters' counts fit their packing.
const uint kMostFragmentsHeld = 32767u;

// Object o's pieces from its fragments, begin..end-1 of the pixel's; false
// where they pass the bounds (a deep pixel). Forward (the object's triangles taken from
// its near side), a gap's winding number is that of the gap before it plus
// the cluster's net crossings; backward (taken from the ROI's near side to
// its far side), minus those of every cluster behind it, since past its far
// side nothing is inside it. `unsettled` is set where a cluster's crossings
// that count could not be counted.
bool build_pieces(uint o, VolumeCell cell, vec2 square, uint begin, uint end, inout bool unsettled,
                  inout bool covered)
{
    const int k = int(o);
    const bool backward = (cell.backward & (1u << o)) != 0u;
    pieces[k] = 0;
    crossings[k] = 0;
    int clusters = 0;
    bool open = false, close_call = false;
    uint first = 0u, last = 0u;
    int entries = 0, exits = 0, net = 0, cluster_first = 0;
    float open_start = 0.0, open_end = 0.0;  // the open cluster's depth range
    const float margin = depth_margin(cell);
    for (uint f = begin; f <= end; ++f) {
        uvec4 frag = uvec4(0u);
        float lo = kFar, hi = kFar;
        if (f < end) {
            frag = fragment(f);
            lo = uintBitsToFloat(frag.y);
            hi = uintBitsToFloat(frag.z);
        }
        if (open && (f == end || lo > open_end)) {
            // The cluster closes. The centre's crossings count its net
            // crossings for every ray of the pixel where each test was
            // certain; else the covered areas do.
            bool settled = true;
            if (close_call) {
                net = covered_crossings(cell, square, first, last, settled);
                covered = true;
            }
            cluster_start[clusters] = open_start;
            cluster_end[clusters] = open_end;
            cluster_counts[clusters] = uint(entries) | uint(-exits) << 16;
            cluster_state[clusters] = uint(net + 32768) | uint(crossings[k]) << 16 | (settled ? 1u << 31 : 0u);
            ++clusters;
            open = false;
        }
        if (f == end) break;
        if (crossings[k] >= MAX_FRAGMENTS || clusters >= MAX_FRAGMENTS) return false;
        if (!open) {
            open = true;
            close_call = false;
            open_start = lo;
            open_end = hi;
            first = f;
            entries = exits = net = 0;
            cluster_first = crossings[k];
        }
        open_end = max(open_end, hi);
        last = f;

        const uint t = triangle_at(cell, frag.x);
        const vec4 ab = volume_triangles[t], c_depths = volume_triangles[t + 1u];
        const vec2 pa = ab.xy - square, pb = ab.zw - square, pc = c_depths.xy - square;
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
        const float depth =
            clamp((ea * c_depths.z + eb * c_depths.w + ec * volume_triangles[t + 2u].x) / (ea + eb + ec), lo, hi);
        // Sorted into the cluster's crossings by depth: they are few.
        int i = crossings[k]++;
        crossing_depth[k][i] = depth;
        const uint entry = (frag.x & ~OBJECT_BIT) | (sign > 0 ? OBJECT_BIT : 0u);
        crossing_id[k][i] = entry;
        for (; i > cluster_first && crossing_depth[k][i - 1] > depth; --i) {
            crossing_depth[k][i] = crossing_depth[k][i - 1];
            crossing_id[k][i] = crossing_id[k][i - 1];
            crossing_depth[k][i - 1] = depth;
            crossing_id[k][i - 1] = entry;
        }
    }

    // A cluster lacks triangles where the object's were not all taken:
    // forward, one reaching past the ROI's far side; backward, one reaching
    // in front of its near side. Its net then says nothing past (in front
    // of) it, but nothing there is integrated; its bound from the side
    // that was taken holds wherever it is integrated.
    // Forward: the winding numbers from the front, known until a cluster
    // that counts is unsettled. Backward: from behind, known from the last
    // unsettled cluster that counts on.
    int total = 0;
    int last_unknown = -1;  // backward: the last cluster whose net could not be counted
    for (int i = 0; i < clusters; ++i) {
        const uint state = cluster_state[i];
        total += net_of(state);
        const bool counts = backward ? cluster_start[i] > cell.roi_near + margin
                                     : cluster_end[i] < cell.roi_far - margin;
        if (!settled_of(state) && counts) {
            unsettled = true;
            last_unknown = i;
        }
    }
    // The relative winding number (0 in front of every fragment) plus
    // `shift` is the true one where known.
    const int shift = backward ? -total : 0;
    int relative = 0;
    bool known = true;  // forward: no unsettled cluster so far
    int crossing = 0;
    for (int i = 0; i < clusters; ++i) {
        // Known before and after the cluster?
        const bool before = backward ? i > last_unknown : known;
        const bool complete_front = !backward || cluster_start[i] > cell.roi_near + margin;
        const bool complete_back = backward || cluster_end[i] < cell.roi_far - margin;
        const uint state = cluster_state[i];
        const bool settled = settled_of(state) || (backward ? !complete_front : !complete_back);
        const bool after = backward ? i >= last_unknown : known && settled;
        const int net_i = net_of(state);
        const uint counts = cluster_counts[i];
        const int wb = relative + shift, wa = wb + net_i;
        if (!push_piece(k, cluster_start[i], before ? ivec3(wb) : ivec3(-kUnknown, kUnknown, 0))) return false;
        int least = -kUnknown, most = kUnknown;
        // Each side's bound needs the cluster's triangles all there.
        if (before && complete_front) {
            least = wb + exits_of(counts);
            most = wb + entries_of(counts);
        }
        if (after && complete_back) {
            least = max(least, wa - entries_of(counts));
            most = min(most, wa + -exits_of(counts));
        }
        most = max(most, least);
        int centre = wb;
        const int crossings_end = crossings_of(state);
        for (; crossing < crossings_end; ++crossing) {
            if (!push_piece(k, crossing_depth[k][crossing], ivec3(least, most, clamp(centre, least, most))))
                return false;
            centre += (crossing_id[k][crossing] & OBJECT_BIT) != 0u ? 1 : -1;
        }
        if (!push_piece(k, cluster_end[i], ivec3(least, most, clamp(centre, least, most)))) return false;
        relative += net_i;
        known = known && settled;
    }
    const bool beyond = backward || known;
    return push_piece(k, kFar, beyond ? ivec3(relative + shift) : ivec3(-kUnknown, kUnknown, 0));
}

// Whether object o's centre winding number at depth z is positive, from
// its piece `from` on (z at or past the pieces before it), and the piece z
// ends in: depths in order walk the pieces once.
bool centre_inside(int o, float z, inout int from)
{
    for (; from < pieces[o]; ++from)
        if (z <= piece_end[o][from]) return (piece_inside[o][from] & 4u) != 0u;
    return false;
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
    // A run holds object 0's fragments, then object 1's (list_sort.comp):
    // where object 1's part starts.
    uint split = 0u, end = n;
    while (split < end) {
        const uint mid = (split + end) / 2u;
        if ((fragment(mid).x & OBJECT_BIT) != 0u)
            end = mid;
        else
            split = mid + 1u;
    }
    // Where one object has no fragment, nothing is inside both.
    const uint count = list_counts[pixel];
    if ((split == 0u || split == n) && n == count) {
        volume_pixels[pixel] = vec4(0.0);
        return;
    }
    const VolumeCell cell = cell_of(fragment(0u).w);
    const vec2 square = vec2(p - ivec2(cell.x, cell.y));
    uint flags = n < count ? FLAG_LOST : 0u;
    bool unsettled = false, covered = false;
    const bool fits = n <= kMostFragmentsHeld && build_pieces(0u, cell, square, 0u, split, unsettled, covered) &&
                      build_pieces(1u, cell, square, split, n, unsettled, covered);
    if (unsettled) flags |= FLAG_UNSETTLED;
    if (covered) flags |= FLAG_COVERED;
    if (!fits) flags |= FLAG_DEEP;
    if ((flags & (FLAG_DEEP | FLAG_LOST)) != 0u) {
        // Fragments left out: only the trivial bounds hold.
        volume_pixels[pixel] = trivial_bounds(cell, flags);
        return;
    }

    // Both objects' pieces merged over the cell's depth.
    float lower = 0.0, upper = 0.0, estimate = 0.0;
    // Only the ROI's depth: outside it nothing is inside both, and there
    // an object's winding numbers may lack triangles that were not taken.
    // Within a margin of its sides they may too: the lower bound leaves the
    // margins out, the upper bound counts them whole.
    const float margin = depth_margin(cell);
    const float near = cell.roi_near - margin, far = cell.roi_far + margin;
    float z = near;
    int i = 0, j = 0;
    while (z < far && i < pieces[0] && j < pieces[1]) {
        const float e = min(min(piece_end[0][i], piece_end[1][j]), far);
        if (e > z) {
            const uint both = piece_inside[0][i] & piece_inside[1][j];
            const float length = e - z;
            if ((both & 1u) != 0u) lower += max(min(e, far - 2.0 * margin) - max(z, near + 2.0 * margin), 0.0);
            if ((both & 2u) != 0u) upper += length;
            if ((both & 4u) != 0u) estimate += length;
            z = e;
        }
        if (piece_end[0][i] <= e) ++i;
        if (piece_end[1][j] <= e) ++j;
    }
    upper += 4.0 * margin;

#if GRADIENT
    for (int o = 0; o < 2; ++o) {
        // The crossings are in depth order (clusters do not overlap).
        int piece = 0;
        for (int c = 0; c < crossings[o]; ++c) {
            // Outside the ROI's depth nothing is inside both, and the other
            // object's winding numbers there may lack triangles not taken.
            const float depth = crossing_depth[o][c];
            if (depth < near || depth > far || !centre_inside(1 - o, depth, piece)) continue;
            const uint k = atomicAdd(sample_count, 1u);
            if (k < u_sample_capacity)
                samples[k] = uvec2(pixel, (crossing_id[o][c] & ~OBJECT_BIT) | (o == 1 ? OBJECT_BIT : 0u));
        }
    }
#endif

    // llvmpipe ends the loops of a SIMD group of invocations (8 pixels on
    // 256 bits) after 65,535 iterations in all, without a word, the divergent
    // ones counted once for the group; past that every loop runs once. A
    // loop of two iterations that runs once says so: the pixel's results (and
    // its gradient samples, which the CPU drops) may be cut short, and only
    // the trivial bounds hold. A real GPU has no such budget.
    uint canary = 0u;
    for (uint q = 0u; q < u_canary; ++q) ++canary;
    if (canary != u_canary) {
        volume_pixels[pixel] = trivial_bounds(cell, flags | FLAG_DEEP | FLAG_CUT);
        return;
    }
    volume_pixels[pixel] = vec4(lower, upper, estimate, uintBitsToFloat(flags | uint(pieces[0] + pieces[1]) << 8));
}
