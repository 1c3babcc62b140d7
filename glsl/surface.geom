// Surface buffering, per triangle. Stencil routing needs every fragment to
// cover all of a pixel's samples or none: a pixel that a triangle covers only
// partly would decrement only some stencils and break the routing. So each
// triangle is enlarged until it covers whole pixels, and the fragment shader
// decides per whole pixel (centre inside the original triangle) from flat
// copies of the original. Exactly one triangle is emitted per input
// triangle: strips or fans would split pixels along their inner edges.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in vec3 v_position[];
flat in uint v_id[];

uniform vec2 u_viewport_origin; // window position of the viewport's corner (the guard band)
uniform vec2 u_viewport_size;
uniform vec2 u_cell;            // cell size in pixels
uniform float u_depth;          // ROI depth extent, world units

flat out uint g_id;
flat out vec2 g_p0;
flat out vec2 g_p1;
flat out vec2 g_p2;
flat out vec3 g_plane;          // depth gradient per pixel (xy) and depth at g_p0 (z)
flat out vec2 g_range;          // the triangle's own depth range

// Half a pixel square's extent along a unit normal, plus a little so that
// samples on the enlarged edge are not lost to the rasteriser's tie rule.
float half_extent(vec2 n)
{
    return 0.5 * (abs(n.x) + abs(n.y)) + 1.0 / 256.0;
}

vec2 outward(vec2 a, vec2 b)
{
    const vec2 d = normalize(b - a);
    return vec2(d.y, -d.x); // counter-clockwise triangle: right of the edge is outside
}

// The corner where the offset lines of edges (n0, c0) and (n1, c1) meet.
vec2 meet(vec2 n0, float c0, vec2 n1, float c1)
{
    const float det = n0.x * n1.y - n0.y * n1.x;
    return vec2(c0 * n1.y - c1 * n0.y, n0.x * c1 - n1.x * c0) / det;
}

void emit(vec2 p)
{
    gl_Position = vec4((p - u_viewport_origin) / u_viewport_size * 2.0 - 1.0, 0.0, 1.0);
    EmitVertex();
}

void main()
{
    vec3 a = v_position[0];
    vec3 b = v_position[1];
    vec3 c = v_position[2];
    const float zmin = min(a.z, min(b.z, c.z));
    const float zmax = max(a.z, max(b.z, c.z));
    // Triangles wholly in front of or behind the ROI.
    if (zmax < 0.0 || zmin > u_depth) return;
    const vec2 lo = min(a.xy, min(b.xy, c.xy));
    const vec2 hi = max(a.xy, max(b.xy, c.xy));
    if (any(greaterThan(lo, u_cell)) || any(lessThan(hi, vec2(0.0)))) return;

    float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    // Edge-on to the view: no pixel centre can be inside it.
    if (area == 0.0) return;
    if (area < 0.0) {
        const vec3 t = b;
        b = c;
        c = t;
        area = -area;
    }

    const vec2 e1 = b.xy - a.xy;
    const vec2 e2 = c.xy - a.xy;
    const vec2 gradient = vec2((b.z - a.z) * e2.y - (c.z - a.z) * e1.y,
                               (c.z - a.z) * e1.x - (b.z - a.z) * e2.x) / area;

    g_id = v_id[0];
    g_p0 = a.xy;
    g_p1 = b.xy;
    g_p2 = c.xy;
    g_plane = vec3(gradient, a.z);
    g_range = vec2(zmin, zmax);
    gl_PrimitiveID = gl_PrimitiveIDIn;

    // Offset each edge line outwards by half a pixel's extent along its normal.
    const vec2 n0 = outward(a.xy, b.xy);
    const vec2 n1 = outward(b.xy, c.xy);
    const vec2 n2 = outward(c.xy, a.xy);
    const float c0 = dot(n0, a.xy) + half_extent(n0);
    const float c1 = dot(n1, b.xy) + half_extent(n1);
    const float c2 = dot(n2, c.xy) + half_extent(n2);
    const vec2 qa = meet(n2, c2, n0, c0);
    const vec2 qb = meet(n0, c0, n1, c1);
    const vec2 qc = meet(n1, c1, n2, c2);

    // Sharp corners push the enlarged corner far out, and huge triangles
    // would reach past the guard band: both get a triangle around their
    // bounding box (clamped to the cell) instead, which the fragment
    // shader trims back to the original.
    const float limit = 4.0;
    const vec2 band_lo = u_viewport_origin + 1.0;
    const vec2 band_hi = u_viewport_origin + u_viewport_size - 1.0;
    const vec2 qlo = min(qa, min(qb, qc));
    const vec2 qhi = max(qa, max(qb, qc));
    const bool sharp = distance(qa, a.xy) > limit || distance(qb, b.xy) > limit || distance(qc, c.xy) > limit;
    const bool outside = any(lessThan(qlo, band_lo)) || any(greaterThan(qhi, band_hi));
    if (sharp || outside || any(isnan(qlo)) || any(isnan(qhi))) {
        const vec2 box_lo = max(lo - 1.0, vec2(-1.0));
        const vec2 box_hi = min(hi + 1.0, u_cell + 1.0);
        emit(box_lo);
        emit(vec2(2.0 * box_hi.x - box_lo.x, box_lo.y));
        emit(vec2(box_lo.x, 2.0 * box_hi.y - box_lo.y));
    } else {
        emit(qa);
        emit(qb);
        emit(qc);
    }
    EndPrimitive();
}
