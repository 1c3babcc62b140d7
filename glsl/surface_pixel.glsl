// Surface buffering's per-pixel decision, shared by the fragment shader
// (surface.frag, the rasterised passes) and the compute rasteriser
// (surface_setup.comp, small triangles of the fragment lists), so that both
// keep exactly the same fragments: whether a pixel of a cell keeps a
// fragment of a prepared triangle, and its depth interval there. `p` is the
// pixel centre in cell pixels; the triangle is the original one
// (Triangle.p, counter-clockwise, or a segment when edge-on), with its depth
// plane and own depth range. The includer defines CONSERVATIVE and
// SLOPE_AWARE (0 or 1).

// Signed distance in pixels of p from the edge a->b (positive inside a
// counter-clockwise triangle), computed relative to a for precision.
float edge(vec2 a, vec2 b, vec2 p)
{
    const vec2 d = b - a;
    return (d.x * (p.y - a.y) - d.y * (p.x - a.x)) / length(d);
}

// Whether the closed pixel square around c (grown by `slack`) meets the
// closed triangle p0 p1 p2: the separating-axis test over the square's axes
// and the triangle's edge normals, which is exact for two convex polygons and
// needs no orientation, so edge-on triangles (a segment) take it too.
bool touches(vec2 p0, vec2 p1, vec2 p2, vec2 c, float slack)
{
    const vec2 a = p0 - c, b = p1 - c, d = p2 - c;
    if (any(greaterThan(min(a, min(b, d)), vec2(0.5 + slack))) || any(lessThan(max(a, max(b, d)), vec2(-0.5 - slack))))
        return false;
    const vec2 edges[3] = vec2[3](b - a, d - b, a - d);
    for (int e = 0; e < 3; ++e) {
        const vec2 n = vec2(-edges[e].y, edges[e].x);
        const float reach = (0.5 + slack) * (abs(n.x) + abs(n.y));
        const float t0 = dot(n, a), t1 = dot(n, b), t2 = dot(n, d);
        if (min(t0, min(t1, t2)) > reach || max(t0, max(t1, t2)) < -reach) return false;
    }
    return true;
}

// Conservative mode: a margin above the float rounding of window positions
// (2.4e-4 px at 4096 px) so that a true touch is never lost; it only adds
// candidates, which the exact narrow phase removes. Fast mode: a centre on a
// shared edge goes to both triangles, never to neither.
#if CONSERVATIVE
const float kPixelSlack = 1.0 / 256.0;
#else
const float kPixelSlack = 1.0 / 4096.0;
#endif

// True where the pixel keeps a fragment: the centre in the triangle (fast
// mode) or the triangle touching the pixel square (conservative mode), and
// the depth interval [lo, hi] meeting the cell's [0, depth].
bool keep_fragment(vec2 p, vec2 p0, vec2 p1, vec2 p2, vec4 plane, vec2 range, float depth, out float lo,
                   out float hi)
{
    lo = range.x;
    hi = range.y;
#if CONSERVATIVE
    if (!touches(p0, p1, p2, p, kPixelSlack)) return false;
#else
    if (edge(p0, p1, p) < -kPixelSlack || edge(p1, p2, p) < -kPixelSlack || edge(p2, p0, p) < -kPixelSlack)
        return false;
#endif
    // The plane's depth range over the pixel square holds the triangle's
    // depth wherever in the pixel it is; its own range bounds that too.
    if (plane.w == 0.0) {
        const float at = plane.z + dot(plane.xy, p - p0);
        const float reach = CONSERVATIVE == 1 ? 0.5 + kPixelSlack : SLOPE_AWARE == 1 ? 0.5 : 0.0;
        const float half_range = reach * (abs(plane.x) + abs(plane.y));
        lo = clamp(at - half_range, range.x, range.y);
        hi = clamp(at + half_range, range.x, range.y);
    }
    return !(hi < 0.0 || lo > depth);
}
