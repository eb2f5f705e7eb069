// Phong shading, vertex stage: world-space position and normal for the fragment stage (and
// with TEXTURED defined, the texture coordinates; with MIXED_RATE_STAGES, the lights' parts that
// mixed rate evaluates at the vertices). phong.vert, phong_textured.vert and phong_mixed.vert
// are this.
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
#ifdef MIXED_RATE_STAGES
// Mixed rate (phong_mixed.vert): the lights' parts evaluated here, and att spot of each
// KIND_VERTEX_DIFFUSE slot (slots 0 to 3, then 4 to 6).
layout(location = 4) out vec3 vVertexLight;
layout(location = 5) out vec4 vVertexFactors0;
layout(location = 6) out vec3 vVertexFactors1;

// The lights' parts evaluated at this vertex: at p, with unit normal n.
void mixed_rate(vec3 p, vec3 n) {
    vec3 v = safe_normalize(uViewpoint - p);
    vec3 sum = vec3(0.0);
    float f[MAX_LIGHTS] = float[](1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    [[unroll]] for (int i = 0; i < NUM_LIGHTS; i++)
        sum += vertex_part(i, p, n, v, f[i]);
    vVertexLight = sum;
    vVertexFactors0 = vec4(f[0], f[1], f[2], f[3]);
    vVertexFactors1 = vec3(f[4], f[5], f[6]);
}
#endif

void main() {
    gl_Position = uModelViewProjectionMatrix * vec4(aPosition, 1.0);
    vPosition = (uModelMatrix * vec4(aPosition, 1.0)).xyz;
    vNormal = uNormalMatrix * aNormal;
    vColour = VERTEX_COLOUR ? aColour : vec3(1.0);
#ifdef MIXED_RATE_STAGES
    mixed_rate(vPosition, safe_normalize(vNormal));
#endif
#ifdef TEXTURED
    vTexCoord = aTexCoord;
#endif
}
