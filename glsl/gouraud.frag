// Gouraud shading, fragment stage: the interpolated vertex colour.
#version 450
#include "lighting.glsl"

layout(location = 0) in vec3 vColor;
layout(location = 1) in vec3 vBackColor;

layout(location = 0) out vec4 fColor;

void main() {
    fColor = vec4(TWO_SIDED && !gl_FrontFacing ? vBackColor : vColor, 1.0);
}
