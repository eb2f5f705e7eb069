// Phong shading (per fragment): the illumination model at every fragment, from the
// interpolated normal.
#version 450
#include "lighting.glsl"

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec3 vColour;

layout(location = 0) out vec4 fColor;

void main() {
    // Interpolation shortens the normal: it must be normalised again.
    vec3 n = safe_normalize(vNormal);
    if (TWO_SIDED && !gl_FrontFacing) n = -n;
    vec3 v = safe_normalize(uViewpoint - vPosition);
    if (VERTEX_COLOUR) gSurface = vColour;
    fColor = vec4(illuminate(vPosition, n, v), 1.0);
}
