// Flat shading, fragment stage: the polygon's one colour.
#version 450
#include "lighting.glsl"

layout(location = 0) flat in vec3 gColor;
layout(location = 1) flat in vec3 gBackColor;

layout(location = 0) out vec4 fColor;

void main() {
    fColor = vec4(TWO_SIDED && !gl_FrontFacing ? gBackColor : gColor, 1.0);
}
