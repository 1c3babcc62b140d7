// Surface buffering: vertices arrive in window pixels (x, y) and world depth,
// already relative to the ROI; the geometry shader does the real work.
layout(location = 0) in vec3 a_position;
layout(location = 1) in uint a_id;

out vec3 v_position;
flat out uint v_id;

void main()
{
    v_position = a_position;
    v_id = a_id;
}
