// Phong shading (per fragment): the illumination model at every fragment, from the
// interpolated normal; with TEXTURED defined, the base colour texture (sRGB, decoded to linear
// by the sampler) times the vertex colour multiplies Ka, Kd and the surface colour; with
// MIXED_RATE_STAGES, what the vertex stage evaluated of the lights is added (mixed rate).
// phong.frag, phong_textured.frag and phong_mixed.frag are this.
#include "lighting.glsl"
// With MSAA, each is taken at a point inside the triangle (msaa.glsl).
#include "msaa.glsl"

layout(location = 0) in vec3 vPosition;
layout(location = 1) in vec3 vNormal;
layout(location = 2) in vec3 vColour;
#ifdef MIXED_RATE_STAGES
// Mixed rate (phong_vertex.glsl): what the vertices evaluated of the lights.
layout(location = 4) in vec3 vVertexLight;
layout(location = 5) in vec4 vVertexFactors0;
layout(location = 6) in vec3 vVertexFactors1;
#endif
#ifdef TEXTURED
// At the pixel's centre: the texture's level of detail comes from this coordinate's screen
// derivatives, and an extrapolated coordinate only samples a texel beside the triangle's.
layout(location = 3) in vec2 vTexCoord;
layout(set = 1, binding = 0) uniform sampler2D uBaseColour;
#endif

layout(location = 0) out vec4 fColor;

void main() {
    // With MSAA, the centre or the covered samples' mean (msaa.glsl).
    vec2 mean = covered_mean();
    vec3 inside = at_offset(vPosition, mean), inside_normal = at_offset(vNormal, mean);
    bool faces_alike = dot(vNormal, uViewpoint - vPosition) > 0.0 == dot(inside_normal, uViewpoint - inside) > 0.0;
    bool centre = SAMPLES == 1 || (same_depth(mean) && faces_alike);
    vec2 offset = centre ? vec2(0.0) : mean;
    vec3 position = centre ? vPosition : inside;
    // Interpolation shortens the normal: it must be normalised again.
    vec3 n = safe_normalize(centre ? vNormal : inside_normal);
    if (TWO_SIDED && !gl_FrontFacing) n = -n;
    vec3 v = safe_normalize(uViewpoint - position);
    if (VERTEX_COLOUR) gSurface = at_offset(vColour, offset);
#ifdef MIXED_RATE_STAGES
    gVertexLight = at_offset(vVertexLight, offset);
    gVertexFactors0 = at_offset(vVertexFactors0, offset);
    gVertexFactors1 = at_offset(vVertexFactors1, offset);
#endif
#ifdef TEXTURED
    gSurface *= texture(uBaseColour, vTexCoord).rgb;
#endif
    fColor = vec4(illuminate(position, n, v), 1.0);
}
