// Phong shading, vertex stage: world-space position and normal for the fragment stage (and
// with TEXTURED defined, the texture coordinates). phong.vert and phong_textured.vert are this.
#include "lighting.glsl"

layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColour;     // the vertex colour (VERTEX_COLOUR), else unread
#ifdef TEXTURED
layout(location = 3) in vec2 aTexCoord;
layout(location = 3) out vec2 vTexCoord;
#endif

layout(location = 0) out vec3 vPosition;
layout(location = 1) out vec3 vNormal;
layout(location = 2) out vec3 vColour;

void main() {
    gl_Position = uModelViewProjectionMatrix * vec4(aPosition, 1.0);
    vPosition = (uModelMatrix * vec4(aPosition, 1.0)).xyz;
    vNormal = uNormalMatrix * aNormal;
    vColour = VERTEX_COLOUR ? aColour : vec3(1.0);
#ifdef TEXTURED
    vTexCoord = aTexCoord;
#endif
}
