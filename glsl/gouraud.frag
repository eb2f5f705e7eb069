// Gouraud shading, fragment stage: the interpolated vertex colour.
#version 450
#include "lighting.glsl"
// With MSAA, the colours are taken at a point inside the triangle (msaa.glsl): never
// extrapolated past its corners.
#include "msaa.glsl"

layout(location = 0) in vec3 vColor;
layout(location = 1) in vec3 vBackColor;

layout(location = 0) out vec4 fColor;

void main() {
    // With MSAA, the centre or the covered samples' mean (msaa.glsl).
    vec2 mean = covered_mean();
    vec2 offset = same_depth(mean) ? vec2(0.0) : mean;
    vec3 front = at_offset(vColor, offset), back = at_offset(vBackColor, offset);
    vec3 color = TWO_SIDED && !gl_FrontFacing ? back : front;
    fColor = vec4(finish(color), 1.0);
}
