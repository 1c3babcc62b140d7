// PCS generation: one point per pixel of the cell, from gl_VertexID alone;
// the instance is the round (see pcs_reduce.geom).
uniform int u_width;

flat out ivec2 v_pixel;
flat out int v_round;

void main()
{
    v_pixel = ivec2(gl_VertexID % u_width, gl_VertexID / u_width);
    v_round = gl_InstanceID;
}
