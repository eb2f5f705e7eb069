// Phong shading (per fragment): the illumination model at every fragment, from the
// interpolated normal; with TEXTURED defined, the base colour texture (sRGB, decoded to linear
// by the sampler) times the vertex colour multiplies Ka, Kd and the surface colour; with
// MIXED_RATE_STAGES, what the vertex stage evaluated of the lights is added (mixed rate).
// phong.frag, phong_textured.frag and phong_mixed.frag are this.
#include "lighting.glsl"

// Centroid: with MSAA, a triangle that covers some of a pixel's samples is shaded once, at a
// point inside it; at the pixel centre, outside the triangle, the position and normal would be
// extrapolated (past a light on the surface, say). With one sample it is the centre.
layout(location = 0) centroid in vec3 vPosition;
layout(location = 1) centroid in vec3 vNormal;
layout(location = 2) centroid in vec3 vColour;
#ifdef MIXED_RATE_STAGES
// Mixed rate (phong_vertex.glsl): what the vertices evaluated of the lights.
layout(location = 4) centroid in vec3 vVertexLight;
layout(location = 5) centroid in vec4 vVertexFactors0;
layout(location = 6) centroid in vec3 vVertexFactors1;
#endif
#ifdef TEXTURED
// Not centroid: the texture's level of detail comes from this coordinate's screen derivatives.
layout(location = 3) in vec2 vTexCoord;
layout(set = 1, binding = 0) uniform sampler2D uBaseColour;
#endif

layout(location = 0) out vec4 fColor;

void main() {
    // Interpolation shortens the normal: it must be normalised again.
    vec3 n = safe_normalize(vNormal);
    if (TWO_SIDED && !gl_FrontFacing) n = -n;
    vec3 v = safe_normalize(uViewpoint - vPosition);
    if (VERTEX_COLOUR) gSurface = vColour;
#ifdef MIXED_RATE_STAGES
    gVertexLight = vVertexLight;
    gVertexFactors0 = vVertexFactors0;
    gVertexFactors1 = vVertexFactors1;
#endif
#ifdef TEXTURED
    gSurface *= texture(uBaseColour, vTexCoord).rgb;
#endif
    fColor = vec4(illuminate(vPosition, n, v), 1.0);
}
