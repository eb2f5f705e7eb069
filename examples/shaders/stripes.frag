// An engine's own fragment stage shading with vkshade's model (docs/engine.md): vkshade's
// uniforms and specialisation constants through lighting.glsl, its own surface pattern in
// gSurface (read where VERTEX_COLOUR, constant 11, is true). Meant after vkshade's phong.vert.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "lighting.glsl"

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec3 vColour;  // the vertex colour (white where the mesh has none)

layout(location = 0) out vec4 colour;

void main() {
    vec3 n = safe_normalize(vNormal);
    gSurface = vColour * (0.5 + 0.5 * step(0.0, sin(8.0 * vPosition.x)));  // the engine's own stripes
    colour = vec4(illuminate(vPosition, n, safe_normalize(uViewpoint - vPosition)), 1.0);
}
