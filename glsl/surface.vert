// Surface buffering, per pass: draws the triangles that surface_setup.comp
// prepared, three vertices each from gl_VertexID, moved from their cell's
// pixels to the A-buffer's, with flat copies of the original triangle (in
// cell pixels) for the fragment shader.
struct Triangle {
    vec2 corner[3];
    vec2 p[3];
    vec4 plane;
    vec2 range;
    uint id;
    uint cell;
};
struct Cell {
    int x, y;
    int width, height;
    float depth;
    float pad;
};
layout(std430, binding = 3) readonly buffer Triangles { Triangle triangles[]; };
layout(std430, binding = 6) readonly buffer Cells { Cell cells[]; };
layout(std430, binding = 4) readonly buffer Drawn { vec2 drawn[]; }; // pass >= 1: surface_cull.comp's choice

uniform vec2 u_viewport_origin; // window position of the viewport's corner (the guard band)
uniform vec2 u_viewport_size;
uniform bool u_culled;          // draw `drawn` rather than every triangle

flat out uint g_id;
flat out uint g_cell;
flat out vec2 g_p0;
flat out vec2 g_p1;
flat out vec2 g_p2;
flat out vec4 g_plane;
flat out vec2 g_range;

void main()
{
    const int t = gl_VertexID / 3;
    const vec2 corner = u_culled ? drawn[gl_VertexID] : triangles[t].corner[gl_VertexID % 3];
    const uint cell = triangles[t].cell;
    const vec2 at = corner + vec2(cells[cell].x, cells[cell].y);
    gl_Position = vec4((at - u_viewport_origin) / u_viewport_size * 2.0 - 1.0, 0.0, 1.0);
    g_id = triangles[t].id;
    g_cell = cell;
    g_p0 = triangles[t].p[0];
    g_p1 = triangles[t].p[1];
    g_p2 = triangles[t].p[2];
    g_plane = triangles[t].plane;
    g_range = triangles[t].range;
}
