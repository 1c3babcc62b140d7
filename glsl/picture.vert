// abcd::draw (lib/src/picture/picture.cpp): a picture's flat-shaded faces. Shading
// scales the colour by ambient..1 and nothing else, so that hue and
// saturation stay the palette's; the light comes from the camera, a little
// above and to the left, and lights both sides (meshes need not be closed
// or consistently wound).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 colour;
uniform mat4 mvp;
uniform mat3 to_view;
uniform float ambient;  // 1: unlit
out vec3 shaded;

void main()
{
    gl_Position = mvp * vec4(position, 1.0);
    vec3 n = to_view * normal;
    float lambert = length(n) > 0.0 ? abs(dot(normalize(n), normalize(vec3(-0.3, 0.5, 1.0)))) : 0.0;
    shaded = colour * (ambient + (1.0 - ambient) * lambert);
}
