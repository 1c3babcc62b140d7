// Surface buffering, per pass: draws the triangles that surface_setup.comp
// prepared, three vertices each from gl_VertexID, moved from their cell's
// pixels to the A-buffer's, with flat copies of the original triangle (in
// cell pixels) for the fragment shader. Link-time constants: CULLED 1:
// stencil routing's pass >= 1, drawing surface_cull.comp's choice; LISTED 1:
// the fragment lists, drawing surface_setup.comp's draw list.
#include "layout.glsl"

layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = BINDING_DRAWN) readonly buffer Drawn { vec2 drawn[]; }; // pass >= 1: surface_cull.comp's choice
#if LISTED
layout(std430, binding = BINDING_DRAW_LIST) readonly buffer DrawList {
    uint draw_vertices, draw_instances, draw_first, draw_base_instance;
    uint draw_triangles[];
};
#endif

uniform vec2 u_viewport_origin; // window position of the viewport's corner (the guard band)
uniform vec2 u_viewport_size;

flat out uint v_id;
flat out uint v_cell;
flat out vec2 v_p0;
flat out vec2 v_p1;
flat out vec2 v_p2;
flat out vec4 v_plane;
flat out vec2 v_range;

void main()
{
#if LISTED
    const int t = int(draw_triangles[gl_VertexID / 3]);
#else
    const int t = gl_VertexID / 3;
#endif
    const vec2 corner = CULLED == 1 ? drawn[gl_VertexID] : triangles[t].corner[gl_VertexID % 3];
    const uint cell = triangles[t].cell;
    const vec2 at = corner + vec2(cells[cell].x, cells[cell].y);
    gl_Position = vec4((at - u_viewport_origin) / u_viewport_size * 2.0 - 1.0, 0.0, 1.0);
    v_id = triangles[t].id;
    v_cell = cell;
    v_p0 = triangles[t].p[0];
    v_p1 = triangles[t].p[1];
    v_p2 = triangles[t].p[2];
    v_plane = triangles[t].plane;
    v_range = triangles[t].range;
}
