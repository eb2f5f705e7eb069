// Flat shading: one colour per polygon. The face normal comes from the triangle itself, and
// the illumination model is evaluated once, at the provoking (first) vertex, so the triangles
// of one planar polygon that share their first vertex (a cube's faces) get the very same colour.
#version 450
#include "lighting.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = 0) in vec3 vObjectPosition[];
layout(location = 1) in vec3 vColour[];

layout(location = 0) flat out vec3 gColor;
layout(location = 1) flat out vec3 gBackColor;

void main() {
    vec3 a = vObjectPosition[0];
    vec3 faceNormal = cross(vObjectPosition[1] - a, vObjectPosition[2] - a);
    // A mirroring model matrix turns the winding (the renderer rewinds such meshes), and with it
    // the cross product: turn it back.
    if (determinant(mat3(uModelMatrix)) < 0.0) faceNormal = -faceNormal;
    vec3 n = safe_normalize(uNormalMatrix * faceNormal);
    vec3 p = (uModelMatrix * vec4(a, 1.0)).xyz;
    vec3 v = safe_normalize(uViewpoint - p);
    if (VERTEX_COLOUR) gSurface = vColour[0];
    vec3 front = illuminate(p, n, v);
    vec3 back = TWO_SIDED ? illuminate(p, -n, v) : front;
    for (int i = 0; i < 3; i++) {
        gl_Position = gl_in[i].gl_Position;
        gColor = front;
        gBackColor = back;
        EmitVertex();
    }
    EndPrimitive();
}
