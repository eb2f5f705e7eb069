// Gouraud shading, fragment stage: the interpolated vertex colour.
#version 450
#include "lighting.glsl"

// Centroid, as in phong_fragment.glsl: with MSAA the colours are never extrapolated past a
// triangle's corners.
layout(location = 0) centroid in vec3 vColor;
layout(location = 1) centroid in vec3 vBackColor;

layout(location = 0) out vec4 fColor;

void main() {
    // With MSAA a pixel's centre can lie outside the triangle that covers some of its samples;
    // there the vertex colours are extrapolated, past [0, 1]. Inside the triangle they stay in it.
    // (A term, and the slide as written, are not clamped: see finish().)
    vec3 color = TWO_SIDED && !gl_FrontFacing ? vBackColor : vColor;
    fColor = vec4(finish(color), 1.0);
}
