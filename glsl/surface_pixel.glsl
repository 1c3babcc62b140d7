// Surface buffering's per-pixel decision, shared by the fragment shader
// (surface.frag, the drawn triangles) and the compute rasteriser
// (list_raster.comp, small triangles of the fragment lists), so that both
// keep exactly the same fragments: whether a pixel of a cell keeps a
// fragment of a triangle that triangle_setup.cpp prepared, and its depth
// interval there. Every float here has a bound on its rounding that the
// slack and the plane's error bound cover (docs/conservative.md,
// "Rounding"). The includer defines CONSERVATIVE and SLOPE_AWARE (0 or 1).

// How far a pixel square (conservative mode) or a centre's edge test (fast
// mode) is widened: shared_constants.h says why.
#if CONSERVATIVE
const float kPixelSlack = CONSERVATIVE_SLACK;
#else
const float kPixelSlack = FAST_SLACK;
#endif

// True where `pixel` (of the triangle's cell) keeps a fragment: in fast mode
// its centre in the triangle; in conservative mode the triangle touching its
// square (the separating-axis test over the square's axes, the span, and
// the triangle's edge normals: exact for two convex polygons, and
// orientation-free, so that edge-on triangles, segments, take it too); and
// the depth interval [lo, hi] meeting the cell's [0, depth].
bool keep_fragment(ivec2 pixel, Triangle t, Cell cell, out float lo, out float hi)
{
    lo = t.range.x;
    hi = t.range.y;
    if (any(lessThan(pixel, t.span.xy)) || any(greaterThan(pixel, t.span.zw))) return false;
    // The centre, from the cell's centre: exact in floats.
    const vec2 p = vec2(pixel) + 0.5 - 0.5 * vec2(cell.width, cell.height);
    for (int e = 0; e < 3; ++e) {
        const vec4 edge = t.edge[e];
        const float at = dot(edge.xy, p);
        // The square's reach along the normal (of largest component 1),
        // grown by the slack; fast mode: the slack alone, at most that far
        // from the edge.
#if CONSERVATIVE
        const float reach = (0.5 + kPixelSlack) * (abs(edge.x) + abs(edge.y));
#else
        const float reach = kPixelSlack;
#endif
        if (at + reach < edge.z || at - reach > edge.w) return false;
    }
    // The plane's depth range over the pixel square holds the triangle's
    // depth wherever in the pixel it is, widened by the bound on its
    // rounding; its own range bounds that too. An edge-on triangle's plane
    // is flat at the middle of its range with the half-range as its bound:
    // its whole range.
    const float at = t.plane.z + dot(t.plane.xy, p);
#if CONSERVATIVE
    const float half_range = (0.5 + kPixelSlack) * (abs(t.plane.x) + abs(t.plane.y)) + t.plane.w;
#else
    const float half_range = (SLOPE_AWARE == 1 ? 0.5 : 0.0) * (abs(t.plane.x) + abs(t.plane.y));
#endif
    lo = clamp(at - half_range, t.range.x, t.range.y);
    hi = clamp(at + half_range, t.range.x, t.range.y);
    return !(hi < 0.0 || lo > cell.depth);
}
