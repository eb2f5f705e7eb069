// Gouraud shading (per vertex): the illumination model at each vertex; the rasteriser
// interpolates the colours across the polygon (gouraud.frag).
#version 450
#include "lighting.glsl"

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;     // the vertex colour (VERTEX_COLOUR), else unread

layout(location = 0) out vec3 vColor;
layout(location = 1) out vec3 vBackColor;  // two-sided: the back face's colour, chosen per fragment

void main() {
    gl_Position = uModelViewProjectionMatrix * vec4(aPosition, 1.0);
    vec3 p = (uModelMatrix * vec4(aPosition, 1.0)).xyz;
    vec3 n = safe_normalize(uNormalMatrix * aNormal);
    vec3 v = safe_normalize(uViewpoint - p);
    if (VERTEX_COLOUR) gSurface = aColour;
    vColor = illuminate(p, n, v);
    vBackColor = TWO_SIDED ? illuminate(p, -n, v) : vColor;
}
