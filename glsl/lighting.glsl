// lighting.glsl: the lecture's local illumination model, shared by every shader stage.
//
// Light and Material follow the lecture's structs; point_light(), directional_light() and
// spotlight() are the lecture's functions, with the point being lit passed in as `p` so that
// one definition serves the vertex stage (Gouraud) and the fragment stage (Phong).
// Where the slide's code is undefined for some input, a one-line comment names the hazard.
// src/lighting/mod.rs is the f64 twin of this file, function for function.
#ifndef LIGHTING_GLSL
#define LIGHTING_GLSL
// [[unroll]]: the light loop is unrolled where its count is a constant.
#extension GL_EXT_control_flow_attributes : require

#define MAX_LIGHTS 7

// uLight[i].type, as in the lecture's switch
#define POINT_LIGHT       1
#define DIRECTIONAL_LIGHT 2
#define SPOTLIGHT         3

// uLight[i].spotMode: the two spotlight approaches of the lecture
#define SPOT_INNER_OUTER 0
#define SPOT_EXPONENT    1

// What this object needs: the renderer specialises these (render::Plan), and the driver drops
// the code the object does not use.
layout(constant_id = 0) const bool TWO_SIDED = false;   // light back faces with the flipped normal
layout(constant_id = 1) const int  MODEL = 0;           // one of the models below
// The lights, as constants: how many, and the kind of each slot (below), so the loop over them
// unrolls with no dynamic indexing and no type switch. NUM_LIGHTS = -1 is the uber pipeline,
// which reads both from the uniforms (uNumLights, uLight[i].type), as the lecture's loop does.
layout(constant_id = 2) const int  NUM_LIGHTS = -1;
layout(constant_id = 3) const int  LIGHT_0 = 0;
layout(constant_id = 4) const int  LIGHT_1 = 0;
layout(constant_id = 5) const int  LIGHT_2 = 0;
layout(constant_id = 6) const int  LIGHT_3 = 0;
layout(constant_id = 7) const int  LIGHT_4 = 0;
layout(constant_id = 8) const int  LIGHT_5 = 0;
layout(constant_id = 9) const int  LIGHT_6 = 0;
// A specular exponent above 1000, where f32's rounding of cos near 1 would show: cos^e by
// pow_cos() (below). Otherwise the slide's pow() is exact to 6e-5 of the highlight.
layout(constant_id = 10) const bool PRECISE_SPECULAR = true;
// Ka, Kd and the surface colour are multiplied at each point by gSurface: the mesh's vertex
// colours (glTF COLOR_0) and, where there is one, its base colour texture.
layout(constant_id = 11) const bool VERTEX_COLOUR = false;
// One part of the equation instead of all of it (vkshade render --term): the sums add up to the
// whole image (unclamped), the factors are of one light. TERM_FULL is the equation itself.
layout(constant_id = 12) const int  TERM = 0;
// The slide's code as written, without the guards below (vkshade's [shading] literal): each
// place it differs says "LITERAL".
layout(constant_id = 13) const bool LITERAL = false;

// TERM's values, in the order of `vkshade render --term` (src/scene/term.rs)
#define TERM_FULL           0
#define TERM_EMISSION       1   // Ke
#define TERM_GLOBAL_AMBIENT 2   // Ka I_a'
#define TERM_AMBIENT        3   // sum of Ia = Ka La
#define TERM_DIFFUSE        4   // sum of att spot Id
#define TERM_SPECULAR       5   // sum of att spot Is
#define TERM_ATTENUATION    6   // att, of the one light
#define TERM_SPOT           7   // spot, of the one light
#define TERM_N_DOT_L        8   // n.l
#define TERM_R_DOT_V        9   // r.v
#define TERM_N_DOT_H       10   // n.h
#define TERM_NORMAL        11   // 0.5 + 0.5 n

// A slot's kind: the light's type, and what the whole object can leave out for it.
#define KIND_TYPE           3   // the bits of POINT_LIGHT, DIRECTIONAL_LIGHT or SPOTLIGHT
#define KIND_EXPONENT       4   // a spotlight of the exponent approach
#define KIND_UNATTENUATED   8   // a, b, c = 1, 0, 0: the attenuation is 1
#define KIND_NO_SPECULAR   16   // Ks Ls = 0: no specular term
#define KIND_PRECISE_SPOT  32   // a cone or ramp too narrow, or an exponent too high: see spot_falloff()
#define KIND_FAR           64   // over 1e18 units of the lighting frame away: see to_light()
// Mixed rate (an error budget's choice, for Phong interpolation; docs/accuracy.md): parts of the
// light evaluated at the vertices (phong_vertex.glsl) and interpolated, the rest per fragment.
#define KIND_VERTEX_DIFFUSE 128 // att, spot and att spot Id at the vertices; the specular per fragment
#define KIND_VERTEX_LIGHT  256  // all of the light at the vertices
// Left out of one region of the object (an error budget's choice): the light adds nothing there.
#define KIND_LEFT_OUT      512

// The slots' mixed-rate bits together: 0 where every light is evaluated per fragment, and
// then the vertex stage passes nothing on and the fragment stage reads nothing of it.
const int VERTEX_KINDS = (LIGHT_0 | LIGHT_1 | LIGHT_2 | LIGHT_3 | LIGHT_4 | LIGHT_5 | LIGHT_6) & (KIND_VERTEX_DIFFUSE | KIND_VERTEX_LIGHT);
const bool MIXED_RATE = NUM_LIGHTS > 0 && VERTEX_KINDS != 0;

#define MODEL_PHONG       0
#define MODEL_BLINN_PHONG 1
#define MODEL_TOON        2
#define MODEL_GOOCH       3
#define MODEL_UNLIT       4

// uGoochMix: how l.n becomes the cool-to-warm mix factor
#define GOOCH_MIX_PAPER   0   // (1 + l.n) / 2, Gooch et al. 1998
#define GOOCH_MIX_LECTURE 1   // max(l.n, 0), the lecture's code

// std140: each vec3 starts a 16-byte row; the scalar after it fills the row's last 4 bytes.
struct Light {
    vec3  La;  int   type;        // La intensity of ambient light
    vec3  Ld;  float innerAngle;  // Ld intensity of diffuse light; spot inner half-angle, radians
    vec3  Ls;  float outerAngle;  // Ls intensity of specular light; spot outer half-angle, radians
    vec3  att; float cutoff;      // a, b, c of 1/(a + b d + c d^2); spot cutoff half-angle, radians
    vec3  pos; float exponent;    // position (point, spot); spot exponent
    vec3  dir; int   spotMode;    // unit direction the light travels (directional, spot)
    float cosInner;               // cos of innerAngle, outerAngle and cutoff, in f64 on the CPU
    float cosOuter;
    float cosCutoff;
};

struct Material {
    vec3 Ka; float shininess;       // Ka ambient reflection coefficient; Phong's alpha
    vec3 Kd; float blinnShininess;  // Kd diffuse reflection coefficient; Blinn-Phong's beta
    vec3 Ks;                        // Ks specular reflection coefficient
    vec3 Ke;                        // emission
    vec3 surfaceColour;             // Gooch's (and unlit's) surface colour
};

layout(std140, set = 0, binding = 0) uniform SceneBlock {
    Light uLight[MAX_LIGHTS];
    vec3  uGlobalAmbient;         // the lecture's global ambient I_a'
    int   uNumLights;
    vec3  uCoolColour;  float uAlpha;            // Gooch: kCool = cool + alpha * surface
    vec3  uWarmColour;  float uBeta;             //        kWarm = warm + beta * surface
    float uEdgeThickness;                        // toon: outline where dot(v, n) < this; 0 = none
    float uSpecularCutoff;                       // toon: specular only above this factor
    float uNumOfThresholds;                      // toon: diffuse bands
    int   uGoochMix;
};

// Lighting happens in the object's lighting frame: world axes with the origin at the object's
// own origin. The renderer moves the model matrix, the light positions and the eye there in
// f64, so a scene far from the world origin, or an object far from the eye, keeps f32's
// precision in l and v (the differences that lighting takes).
layout(std140, set = 0, binding = 1) uniform ObjectBlock {
    mat4     uModelViewProjectionMatrix;
    mat4     uModelMatrix;        // object to the lighting frame
    mat3     uNormalMatrix;       // transpose(inverse(M)), upper 3x3, scaled to a largest entry of 1
    vec3     uViewpoint;          // the eye in the lighting frame
    Material uMaterial;
    vec3     uAmbient;            // Ke + Ka I_a' + the sum of Ka La over every light, in f64
    vec3     uAmbientKa;          // the same without Ke: what a vertex colour multiplies
    // Kd Ld and Ks Ls for each light slot, multiplied once on the CPU rather than per point.
    vec3     uKdLd[MAX_LIGHTS];
    vec3     uKsLs[MAX_LIGHTS];
};

// The vertex colour at the point being lit (VERTEX_COLOUR), set by the stage before it lights.
vec3 gSurface = vec3(1.0);

// The material's coefficients at the point: with a vertex colour, Ka, Kd and the surface
// colour times it.
vec3 material_Ka() { return VERTEX_COLOUR ? uMaterial.Ka * gSurface : uMaterial.Ka; }
vec3 material_Kd() { return VERTEX_COLOUR ? uMaterial.Kd * gSurface : uMaterial.Kd; }
vec3 surface_colour() { return VERTEX_COLOUR ? uMaterial.surfaceColour * gSurface : uMaterial.surfaceColour; }

const float FLT_MIN = 1.17549435e-38;  // the smallest normal f32

// The specialised pipelines add all ambient light once, folded on the CPU into uAmbient; the
// uber pipeline adds it per light, as the lecture does.
const bool FOLDED_AMBIENT = NUM_LIGHTS >= 0;

// The kind of light slot i: a constant in a specialised pipeline, from the uniforms in the uber one.
int light_kind(int i) {
    if (NUM_LIGHTS < 0) {
        return uLight[i].type | (uLight[i].spotMode == SPOT_EXPONENT ? KIND_EXPONENT : 0) | KIND_PRECISE_SPOT | KIND_FAR;
    }
    return i == 0 ? LIGHT_0 : i == 1 ? LIGHT_1 : i == 2 ? LIGHT_2 : i == 3 ? LIGHT_3 : i == 4 ? LIGHT_4 : i == 5 ? LIGHT_5 : LIGHT_6;
}

// normalize() of a zero vector is NaN: a light or the eye exactly on the surface gives one.
// dot(x, x) under- or overflows f32 for lengths below 1e-19 or above 1e19: scale x first.
vec3 safe_normalize(vec3 x) {
    if (LITERAL) return normalize(x);
    float m = max(max(abs(x.x), abs(x.y)), abs(x.z));
    vec3 y = x * (1.0 / max(m, FLT_MIN));
    return m >= FLT_MIN ? y * inversesqrt(dot(y, y)) : vec3(0.0);
}

// The unit vector l from p to light i and the distance between them. In the lighting frame the
// object is about 1 across, so dot(x, x) cannot overflow unless the light is over 1e18 units
// away (KIND_FAR: then x is scaled as in safe_normalize first); it is 0 with the light at p.
void to_light(int i, vec3 p, out vec3 l, out float dist) {
    vec3 x = uLight[i].pos - p;
    if (LITERAL) {
        l = normalize(x);
        dist = length(x);
        return;
    }
    if ((light_kind(i) & KIND_FAR) != 0) {
        float m = max(max(abs(x.x), abs(x.y)), abs(x.z));
        vec3 y = x * (1.0 / max(m, FLT_MIN));
        float len = length(y);
        l = m >= FLT_MIN ? y * (1.0 / len) : vec3(0.0);
        dist = m >= FLT_MIN ? m * len : 0.0;
        return;
    }
    float len2 = dot(x, x);
    float inverse = inversesqrt(len2);
    l = len2 > 0.0 ? x * inverse : vec3(0.0);
    dist = len2 > 0.0 ? len2 * inverse : 0.0;
}

// max(cos(theta), 0)^e for the angle theta between a and b (any lengths, not zero), with
// pow(0, 0) = 1: the slide's pow(max(dot(a, b), 0), e). Near theta = 0 a dot product of unit
// vectors moves in steps of 2^-24, which a large e turns into rings; sin^2 = |a x b|^2 / (|a|^2
// |b|^2) keeps its relative precision there, and cos^e = exp(e/2 log(1 - sin^2)), with log1p's
// series where sin^2 is small (GLSL's log has only absolute precision near 1).
float pow_cos(vec3 a, vec3 b, float e) {
    float inverse = inversesqrt(dot(a, a) * dot(b, b));
    float c = dot(a, b) * inverse;
    vec3 s = cross(a, b);
    float s2 = min(dot(s, s) * inverse * inverse, 1.0);
    float series = -s2 * (1.0 + s2 * (1.0 / 2.0 + s2 * (1.0 / 3.0 + s2 * (1.0 / 4.0 + s2 * (1.0 / 5.0 + s2 / 6.0)))));
    // Beyond 45 degrees cos^2 itself is the better-rounded of the two.
    float logCos2 = s2 < 0.015625 ? series : log(s2 < 0.5 ? 1.0 - s2 : c * c);
    float factor = exp(0.5 * e * logCos2);
    return e == 0.0 ? 1.0 : (c > 0.0 ? factor : 0.0);
}

// pow(0, 0) is undefined in GLSL: shininess 0 (or spot exponent 0) means the factor is 1.
float clamped_pow(float x, float e) {
    if (LITERAL) return pow(max(x, 0.0), e);
    return e == 0.0 ? 1.0 : pow(max(x, 0.0), e);
}

// 1/(a + b d + c d^2). With a = 0 and the light on the surface the sum is 0, and a tiny sum
// underflows f32: below the smallest normal f32 it is taken as that (no f32 is larger than its
// inverse); above it the lecture's formula is exact.
float attenuation(int i, float d) {
    if ((light_kind(i) & KIND_UNATTENUATED) != 0) {
        return 1.0;
    }
    vec3 k = uLight[i].att;
    if (LITERAL) return 1.0 / (k.x + k.y * d + k.z * d * d);
    return 1.0 / max(k.x + k.y * d + k.z * d * d, FLT_MIN);
}

// The specular factor: Phong's max(r.v, 0)^alpha, or with the halfway vector h = (l + v)/|l + v|
// Blinn-Phong's max(n.h, 0)^beta; toon uses (n.h)^shininess, as on the slide.
float specular_factor(vec3 l, vec3 n, vec3 v) {
    if (MODEL == MODEL_BLINN_PHONG || MODEL == MODEL_TOON) {
        // l = -v makes l + v zero: h is undefined, and there is no highlight. (pow_cos needs
        // only h's direction: l + v itself.)
        vec3 h = l + v;
        float exponent = MODEL == MODEL_TOON ? uMaterial.shininess : uMaterial.blinnShininess;
        if (LITERAL) return clamped_pow(dot(n, normalize(h)), exponent);
        if (dot(h, h) == 0.0) return exponent == 0.0 ? 1.0 : 0.0;
        return PRECISE_SPECULAR ? pow_cos(n, h, exponent) : clamped_pow(dot(n, normalize(h)), exponent);
    }
    vec3 r = reflect(-l, n);  // r = 2 (l.n) n - l
    return PRECISE_SPECULAR && !LITERAL ? pow_cos(r, v, uMaterial.shininess) : clamped_pow(dot(r, v), uMaterial.shininess);
}

// Ia = Ka La, Id = Kd Ld max(l.n, 0), Is = Ks Ls (specular factor), for the unit vector l to light i
// (Kd Ld and Ks Ls from the object block: see uKdLd).
void phong_terms(int i, vec3 l, vec3 n, vec3 v, out vec3 Ia, out vec3 Id, out vec3 Is) {
    float dotLN = dot(l, n);
    float diffuseFactor = max(dotLN, 0.0);
    if (MODEL == MODEL_TOON) {
        // The slide's thresholdFactor: the diffuse term in uNumOfThresholds bands.
        diffuseFactor = floor(diffuseFactor * uNumOfThresholds) / uNumOfThresholds;
    }
    Ia = FOLDED_AMBIENT ? vec3(0.0) : uLight[i].La * material_Ka();
    Id = (VERTEX_COLOUR ? uKdLd[i] * gSurface : uKdLd[i]) * diffuseFactor;
    Is = vec3(0.0);
    // The slide lets specular leak onto the side facing away from the light: gate it on l.n > 0.
    if ((LITERAL || dotLN > 0.0) && (light_kind(i) & KIND_NO_SPECULAR) == 0) {
        float specularFactor = specular_factor(l, n, v);
        if (MODEL != MODEL_TOON || specularFactor > uSpecularCutoff) {
            Is = uKsLs[i] * specularFactor;
        }
    }
}

// Light i's part of the sum, att spot (Id + Is) + Ia, or under TERM one term of it: its
// ambient, diffuse or specular part, or one of its factors.
vec3 light_terms(float att, float spot, vec3 l, vec3 n, vec3 v, vec3 Ia, vec3 Id, vec3 Is) {
    if (TERM == TERM_FULL) return att * spot * (Id + Is) + Ia;
    if (TERM == TERM_AMBIENT) return Ia;
    if (TERM == TERM_DIFFUSE) return att * spot * Id;
    if (TERM == TERM_SPECULAR) return att * spot * Is;
    if (TERM == TERM_ATTENUATION) return vec3(att);
    if (TERM == TERM_SPOT) return vec3(spot);
    if (TERM == TERM_N_DOT_L) return vec3(dot(n, l));
    if (TERM == TERM_R_DOT_V) return vec3(dot(reflect(-l, n), v));
    if (TERM == TERM_N_DOT_H) return vec3(dot(n, safe_normalize(l + v)));
    return vec3(0.0);  // emission, global ambient and the normal are no light's
}

vec3 point_light(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l;
    float dist;
    to_light(i, p, l, dist);
    vec3 Ia, Id, Is;
    phong_terms(i, l, n, v, Ia, Id, Is);
    return light_terms(attenuation(i, dist), 1.0, l, n, v, Ia, Id, Is);
}

vec3 directional_light(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l = -uLight[i].dir;  // dir was normalised in f64 on the CPU
    vec3 Ia, Id, Is;
    phong_terms(i, l, n, v, Ia, Id, Is);
    return light_terms(1.0, 1.0, l, n, v, Ia, Id, Is);
}

// The spotlight's falloff for the unit vector l from p to the light. Which side of a cone's edge
// p lies on is decided on cosines made in f64 on the CPU (exact to 1e-7 here); only the ramp
// between the inner and outer cones needs the angle, acos(l.a), which is within about 1e-4 of it
// (acos is undefined outside [-1, 1], where rounding can put l.a). A narrow cone, ramp or high
// exponent (KIND_PRECISE_SPOT) takes the angle as atan(|l x a|, l.a) instead: cos rounds to 1 in
// f32 below ~0.02 degrees, where acos has no result at all.
float spot_falloff(int i, vec3 l) {
    vec3 axis = -uLight[i].dir;  // unit, normalised in f64 on the CPU
    float cosAngle = dot(l, axis);
    if (LITERAL) {
        if ((light_kind(i) & KIND_EXPONENT) != 0) return cosAngle >= uLight[i].cosCutoff ? pow(cosAngle, uLight[i].exponent) : 0.0;
        float angle = acos(cosAngle);
        return clamp((uLight[i].outerAngle - angle) / (uLight[i].outerAngle - uLight[i].innerAngle), 0.0, 1.0);
    }
    if ((light_kind(i) & KIND_PRECISE_SPOT) != 0) {
        // l = 0 (the light at p) has no angle, and atan(0, 0) is undefined: take it as on the axis.
        float angle = dot(l, l) > 0.0 ? atan(length(cross(l, axis)), cosAngle) : 0.0;
        if ((light_kind(i) & KIND_EXPONENT) != 0) {
            return angle <= uLight[i].cutoff ? pow_cos(l, axis, uLight[i].exponent) : 0.0;
        }
        float inner = uLight[i].innerAngle;
        float outer = uLight[i].outerAngle;
        // inner == outer divides zero by zero: the cone gets a hard edge.
        if (outer <= inner) return angle <= outer ? 1.0 : 0.0;
        return clamp((outer - angle) / (outer - inner), 0.0, 1.0);
    }
    if ((light_kind(i) & KIND_EXPONENT) != 0) {
        return cosAngle >= uLight[i].cosCutoff ? clamped_pow(cosAngle, uLight[i].exponent) : 0.0;
    }
    if (cosAngle >= uLight[i].cosInner) return 1.0;  // also the hard edge of inner == outer
    if (cosAngle <= uLight[i].cosOuter) return 0.0;
    float angle = acos(clamp(cosAngle, -1.0, 1.0));
    return clamp((uLight[i].outerAngle - angle) / (uLight[i].outerAngle - uLight[i].innerAngle), 0.0, 1.0);
}

vec3 spotlight(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l;
    float dist;
    to_light(i, p, l, dist);
    vec3 Ia, Id, Is;
    phong_terms(i, l, n, v, Ia, Id, Is);
    return light_terms(attenuation(i, dist), spot_falloff(i, l), l, n, v, Ia, Id, Is);
}

// Light i's whole part of the sum, by its kind.
vec3 whole_light(int i, vec3 p, vec3 n, vec3 v) {
    int type = light_kind(i) & KIND_TYPE;
    if (type == POINT_LIGHT) return point_light(i, p, n, v);
    if (type == DIRECTIONAL_LIGHT) return directional_light(i, p, n, v);
    return spotlight(i, p, n, v);
}

// Mixed rate, in the fragment stage: the sum of the vertices' parts, and att spot of each
// KIND_VERTEX_DIFFUSE slot (slots 0 to 3, then 4 to 6), interpolated; set before lighting.
vec3 gVertexLight = vec3(0.0);
vec4 gVertexFactors0 = vec4(1.0);
vec3 gVertexFactors1 = vec3(1.0);

// The unit vector l from p to light i, its attenuation and its spotlight falloff.
void light_factors(int i, vec3 p, out vec3 l, out float att, out float spot) {
    int type = light_kind(i) & KIND_TYPE;
    float dist = 0.0;
    att = 1.0;
    spot = 1.0;
    if (type == DIRECTIONAL_LIGHT) {
        l = -uLight[i].dir;
        return;
    }
    to_light(i, p, l, dist);
    att = attenuation(i, dist);
    if (type == SPOTLIGHT) spot = spot_falloff(i, l);
}

// Mixed rate, at a vertex: light i's part evaluated there (all of it, or att spot Id), and
// att spot, which the fragment stage's specular term is multiplied by.
vec3 vertex_part(int i, vec3 p, vec3 n, vec3 v, out float factor) {
    factor = 1.0;
    int kind = light_kind(i);
    if ((kind & KIND_LEFT_OUT) != 0) return vec3(0.0);
    if ((kind & KIND_VERTEX_LIGHT) != 0) return whole_light(i, p, n, v);
    if ((kind & KIND_VERTEX_DIFFUSE) == 0) return vec3(0.0);
    vec3 l;
    float att, spot;
    light_factors(i, p, l, att, spot);
    factor = att * spot;
    return factor * (uKdLd[i] * max(dot(l, n), 0.0));
}

// Mixed rate, per fragment: light i's specular term, att spot Ks Ls (specular factor), with att
// spot from the vertices.
vec3 fragment_part(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l;
    if ((light_kind(i) & KIND_TYPE) == DIRECTIONAL_LIGHT) {
        l = -uLight[i].dir;
    } else {
        float dist;
        to_light(i, p, l, dist);
    }
    float factor = i < 4 ? gVertexFactors0[i] : gVertexFactors1[i - 4];
    if (dot(l, n) <= 0.0 || (light_kind(i) & KIND_NO_SPECULAR) != 0) return vec3(0.0);
    return factor * (uKsLs[i] * specular_factor(l, n, v));
}

// Light i's part of the sum; under mixed rate (which only Phong interpolation's fragment stage
// lights with: see phong_fragment.glsl), its part per fragment.
vec3 light_contribution(int i, vec3 p, vec3 n, vec3 v) {
    if ((light_kind(i) & KIND_LEFT_OUT) != 0) return vec3(0.0);
    if (MIXED_RATE) {
        if ((light_kind(i) & KIND_VERTEX_LIGHT) != 0) return vec3(0.0);
        if ((light_kind(i) & KIND_VERTEX_DIFFUSE) != 0) return fragment_part(i, p, n, v);
    }
    return whole_light(i, p, n, v);
}

// The colour the equation ends with: clamped to [0, 1]; a term, and the slide, as they are.
vec3 finish(vec3 color) {
    return TERM == TERM_FULL && !LITERAL ? clamp(color, 0.0, 1.0) : color;
}

// I = Ke + Ka I_a' + sum over lights, clamped to [0, 1]; n and v are unit vectors.
// Phong, Blinn-Phong and toon share this loop; they differ in phong_terms().
vec3 phong_illumination(vec3 p, vec3 n, vec3 v) {
    // Under TERM, the emission only where it is the term (the CPU folds uAmbient and
    // uAmbientKa to the term's own part).
    vec3 Ke = TERM == TERM_FULL || TERM == TERM_EMISSION ? uMaterial.Ke : vec3(0.0);
    if (NUM_LIGHTS < 0) {
        vec3 Ka = TERM == TERM_FULL || TERM == TERM_GLOBAL_AMBIENT ? material_Ka() : vec3(0.0);
        vec3 color = Ke + Ka * uGlobalAmbient;
        for (int i = 0; i < uNumLights; i++)
            color += light_contribution(i, p, n, v);
        return finish(color);
    }
    // The loop over the slots, unrolled by the driver once NUM_LIGHTS is known ([[unroll]]):
    // each slot's index and kind are then constants, and a slot past NUM_LIGHTS is no code.
    vec3 color = VERTEX_COLOUR ? Ke + gSurface * uAmbientKa : uAmbient;
    if (MIXED_RATE) color += gVertexLight;
    [[unroll]] for (int i = 0; i < NUM_LIGHTS; i++)
        color += light_contribution(i, p, n, v);
    return finish(color);
}

// Gooch's cool-to-warm tone for the key light (light 0; with no light, a headlight at the eye).
vec3 gooch(vec3 p, vec3 n, vec3 v) {
    vec3 l = v;
    if (uNumLights > 0) {
        l = uLight[0].type == DIRECTIONAL_LIGHT ? -uLight[0].dir : safe_normalize(uLight[0].pos - p);
    }
    float dotLN = dot(l, n);
    float t = uGoochMix == GOOCH_MIX_LECTURE || LITERAL ? max(dotLN, 0.0) : 0.5 * (1.0 + dotLN);
    vec3 kCool = uCoolColour + uAlpha * surface_colour();
    vec3 kWarm = uWarmColour + uBeta * surface_colour();
    return clamp(mix(kCool, kWarm, t), 0.0, 1.0);
}

// The scene's model at point p with unit normal n and unit vector v to the eye.
vec3 illuminate(vec3 p, vec3 n, vec3 v) {
    if (TERM == TERM_NORMAL) {
        return 0.5 + 0.5 * n;
    }
    if (MODEL == MODEL_UNLIT) {
        return clamp(surface_colour(), 0.0, 1.0);  // "without lighting"
    }
    if (MODEL == MODEL_GOOCH) {
        return gooch(p, n, v);
    }
    if (MODEL == MODEL_TOON && uEdgeThickness > 0.0 && dot(v, n) < uEdgeThickness) {
        return vec3(0.0);  // the toon outline
    }
    return phong_illumination(p, n, v);
}

#endif
