// Flat shading, vertex stage: positions only; flat shading needs no vertex normals.
#version 450
#include "lighting.glsl"

layout(location = 0) in vec3 aPosition;

layout(location = 0) out vec3 vObjectPosition;

void main() {
    gl_Position = uModelViewProjectionMatrix * vec4(aPosition, 1.0);
    vObjectPosition = aPosition;
}
