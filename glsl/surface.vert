// Surface buffering, per pass: draws the triangles that triangle_setup.cpp
// prepared, three vertices each from gl_VertexID, moved from their cell's
// pixels to the A-buffer's; the fragment shader reads the rest of the
// triangle itself. Link-time constant CULLED 1: stencil routing's pass >= 1,
// drawing surface_cull.comp's choice.
#include "layout.glsl"

layout(std430, binding = BINDING_TRIANGLES) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = BINDING_CELLS) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = BINDING_DRAWN) readonly buffer Drawn { vec2 drawn[]; }; // pass >= 1: surface_cull.comp's choice

uniform vec2 u_viewport_origin; // window position of the viewport's corner (the guard band)
uniform vec2 u_viewport_size;

flat out uint v_triangle;

void main()
{
    const int t = gl_VertexID / 3;
    const vec2 corner = CULLED == 1 ? drawn[gl_VertexID] : triangles[t].corner[gl_VertexID % 3];
    const uint cell = triangles[t].cell;
    const vec2 at = corner + vec2(cells[cell].x, cells[cell].y);
    gl_Position = vec4((at - u_viewport_origin) / u_viewport_size * 2.0 - 1.0, 0.0, 1.0);
    v_triangle = uint(t);
}
