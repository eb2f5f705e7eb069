// Flat shading, vertex stage: positions only; flat shading needs no vertex normals.
#version 450
#include "lighting.glsl"

layout(location = 0) in vec3 aPosition;
layout(location = 2) in vec3 aColour;     // the vertex colour (VERTEX_COLOUR), else unread

layout(location = 0) out vec3 vObjectPosition;
layout(location = 1) out vec3 vColour;

void main() {
    gl_Position = uModelViewProjectionMatrix * vec4(aPosition, 1.0);
    vObjectPosition = aPosition;
    vColour = VERTEX_COLOUR ? aColour : vec3(1.0);
}
