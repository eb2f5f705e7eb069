// lighting.glsl: the lecture's local illumination model, shared by every shader stage.
//
// Light and Material follow the lecture's structs; point_light(), directional_light() and
// spotlight() are the lecture's functions, with the point being lit passed in as `p` so that
// one definition serves the vertex stage (Gouraud) and the fragment stage (Phong).
// Where the slide's code is undefined for some input, a one-line comment names the hazard.
// src/lighting/mod.rs is the f64 twin of this file, function for function.
#ifndef LIGHTING_GLSL
#define LIGHTING_GLSL

#define MAX_LIGHTS 7

// uLight[i].type, as in the lecture's switch
#define POINT_LIGHT       1
#define DIRECTIONAL_LIGHT 2
#define SPOTLIGHT         3

// uLight[i].spotMode: the two spotlight approaches of the lecture
#define SPOT_INNER_OUTER 0
#define SPOT_EXPONENT    1

// What this scene needs: the renderer specialises these, and the driver drops the code of light
// types, models and options the scene does not use.
layout(constant_id = 0) const bool HAS_POINT_LIGHTS = true;
layout(constant_id = 1) const bool HAS_DIRECTIONAL_LIGHTS = true;
layout(constant_id = 2) const bool HAS_SPOTLIGHTS = true;
layout(constant_id = 3) const bool TWO_SIDED = false;   // light back faces with the flipped normal
layout(constant_id = 4) const int  MODEL = 0;           // one of the models below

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
};

const float FLT_MIN = 1.17549435e-38;  // the smallest normal f32

// normalize() of a zero vector is NaN: a light or the eye exactly on the surface gives one.
// dot(x, x) under- or overflows f32 for lengths below 1e-19 or above 1e19: scale x first.
vec3 safe_normalize(vec3 x) {
    float m = max(max(abs(x.x), abs(x.y)), abs(x.z));
    vec3 y = x / max(m, FLT_MIN);
    return m >= FLT_MIN ? y * inversesqrt(dot(y, y)) : vec3(0.0);
}

// length() with the same scaling, for the same reason.
float safe_length(vec3 x) {
    float m = max(max(abs(x.x), abs(x.y)), abs(x.z));
    return m >= FLT_MIN ? m * length(x / m) : 0.0;
}

// max(cos(theta), 0)^e for the angle theta between a and b (any lengths, not zero), with
// pow(0, 0) = 1: the slide's pow(max(dot(a, b), 0), e). Near theta = 0 a dot product of unit
// vectors moves in steps of 2^-24, which a large e turns into rings; sin^2 = |a x b|^2 / (|a|^2
// |b|^2) keeps its relative precision there, and cos^e = exp(e/2 log(1 - sin^2)), with log1p's
// series where sin^2 is small (GLSL's log has only absolute precision near 1).
float pow_cos(vec3 a, vec3 b, float e) {
    float ab2 = dot(a, a) * dot(b, b);
    float c = dot(a, b) * inversesqrt(ab2);
    vec3 s = cross(a, b);
    float s2 = min(dot(s, s) / ab2, 1.0);
    float series = -s2 * (1.0 + s2 * (1.0 / 2.0 + s2 * (1.0 / 3.0 + s2 * (1.0 / 4.0 + s2 * (1.0 / 5.0 + s2 / 6.0)))));
    float logCos2 = s2 < 0.015625 ? series : log(1.0 - s2);
    float near = exp(0.5 * e * logCos2);
    float far = pow(max(c, 0.0), e);
    float factor = s2 < 0.5 ? near : far;
    return e == 0.0 ? 1.0 : (c > 0.0 ? factor : 0.0);
}

// 1/(a + b d + c d^2). With a = 0 and the light on the surface the sum is 0, and a tiny sum
// underflows f32: below the smallest normal f32 it is taken as that (no f32 is larger than its
// inverse); above it the lecture's formula is exact.
float attenuation(int i, float d) {
    vec3 k = uLight[i].att;
    return 1.0 / max(k.x + k.y * d + k.z * d * d, FLT_MIN);
}

// The specular factor: Phong's max(r.v, 0)^alpha, or with the halfway vector h = (l + v)/|l + v|
// Blinn-Phong's max(n.h, 0)^beta; toon uses (n.h)^shininess, as on the slide.
float specular_factor(vec3 l, vec3 n, vec3 v) {
    if (MODEL == MODEL_BLINN_PHONG || MODEL == MODEL_TOON) {
        // pow_cos needs only h's direction: l + v itself. l = -v makes it zero: h is undefined,
        // and there is no highlight.
        vec3 h = l + v;
        float exponent = MODEL == MODEL_TOON ? uMaterial.shininess : uMaterial.blinnShininess;
        return dot(h, h) > 0.0 ? pow_cos(n, h, exponent) : (exponent == 0.0 ? 1.0 : 0.0);
    }
    vec3 r = reflect(-l, n);  // r = 2 (l.n) n - l
    return pow_cos(r, v, uMaterial.shininess);
}

// Ia = Ka La, Id = Kd Ld max(l.n, 0), Is = Ks Ls (specular factor), for the unit vector l to light i.
void phong_terms(int i, vec3 l, vec3 n, vec3 v, out vec3 Ia, out vec3 Id, out vec3 Is) {
    float dotLN = dot(l, n);
    float diffuseFactor = max(dotLN, 0.0);
    if (MODEL == MODEL_TOON) {
        // The slide's thresholdFactor: the diffuse term in uNumOfThresholds bands.
        diffuseFactor = floor(diffuseFactor * uNumOfThresholds) / uNumOfThresholds;
    }
    Ia = uLight[i].La * uMaterial.Ka;
    Id = uLight[i].Ld * uMaterial.Kd * diffuseFactor;
    Is = vec3(0.0);
    // The slide lets specular leak onto the side facing away from the light: gate it on l.n > 0.
    if (dotLN > 0.0) {
        float specularFactor = specular_factor(l, n, v);
        if (MODEL != MODEL_TOON || specularFactor > uSpecularCutoff) {
            Is = uLight[i].Ls * uMaterial.Ks * specularFactor;
        }
    }
}

vec3 point_light(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l = safe_normalize(uLight[i].pos - p);
    vec3 Ia, Id, Is;
    phong_terms(i, l, n, v, Ia, Id, Is);
    float dist = safe_length(uLight[i].pos - p);
    return attenuation(i, dist) * (Id + Is) + Ia;
}

vec3 directional_light(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l = -uLight[i].dir;  // dir was normalised in f64 on the CPU
    vec3 Ia, Id, Is;
    phong_terms(i, l, n, v, Ia, Id, Is);
    return Id + Is + Ia;
}

// The spotlight's falloff for the unit vector l from p to the light. The angle to the axis is
// atan(|l x a|, l.a): acos(l.a) has no result below ~0.02 degrees in f32 (cos rounds to 1) and
// acos is undefined outside [-1, 1], where rounding can put l.a.
float spot_falloff(int i, vec3 l) {
    vec3 axis = -uLight[i].dir;  // unit, normalised in f64 on the CPU
    // l = 0 (the light at p) has no angle, and atan(0, 0) is undefined: take it as on the axis.
    float angle = dot(l, l) > 0.0 ? atan(length(cross(l, axis)), dot(l, axis)) : 0.0;
    if (uLight[i].spotMode == SPOT_EXPONENT) {
        return angle <= uLight[i].cutoff ? pow_cos(l, axis, uLight[i].exponent) : 0.0;
    }
    float inner = uLight[i].innerAngle;
    float outer = uLight[i].outerAngle;
    // inner == outer divides zero by zero: the cone gets a hard edge.
    if (outer <= inner) {
        return angle <= outer ? 1.0 : 0.0;
    }
    return clamp((outer - angle) / (outer - inner), 0.0, 1.0);
}

vec3 spotlight(int i, vec3 p, vec3 n, vec3 v) {
    vec3 l = safe_normalize(uLight[i].pos - p);
    vec3 Ia, Id, Is;
    phong_terms(i, l, n, v, Ia, Id, Is);
    float dist = safe_length(uLight[i].pos - p);
    return attenuation(i, dist) * spot_falloff(i, l) * (Id + Is) + Ia;
}

// I = Ke + Ka I_a' + sum over lights, clamped to [0, 1]; n and v are unit vectors.
// Phong, Blinn-Phong and toon share this loop; they differ in phong_terms().
vec3 phong_illumination(vec3 p, vec3 n, vec3 v) {
    vec3 color = uMaterial.Ke + uMaterial.Ka * uGlobalAmbient;
    for (int i = 0; i < uNumLights; i++) {
        if (HAS_POINT_LIGHTS && uLight[i].type == POINT_LIGHT)
            color += point_light(i, p, n, v);
        else if (HAS_DIRECTIONAL_LIGHTS && uLight[i].type == DIRECTIONAL_LIGHT)
            color += directional_light(i, p, n, v);
        else if (HAS_SPOTLIGHTS && uLight[i].type == SPOTLIGHT)
            color += spotlight(i, p, n, v);
    }
    return clamp(color, 0.0, 1.0);
}

// Gooch's cool-to-warm tone for the key light (light 0; with no light, a headlight at the eye).
vec3 gooch(vec3 p, vec3 n, vec3 v) {
    vec3 l = v;
    if (uNumLights > 0) {
        l = uLight[0].type == DIRECTIONAL_LIGHT ? -uLight[0].dir : safe_normalize(uLight[0].pos - p);
    }
    float dotLN = dot(l, n);
    float t = uGoochMix == GOOCH_MIX_LECTURE ? max(dotLN, 0.0) : 0.5 * (1.0 + dotLN);
    vec3 kCool = uCoolColour + uAlpha * uMaterial.surfaceColour;
    vec3 kWarm = uWarmColour + uBeta * uMaterial.surfaceColour;
    return clamp(mix(kCool, kWarm, t), 0.0, 1.0);
}

// The scene's model at point p with unit normal n and unit vector v to the eye.
vec3 illuminate(vec3 p, vec3 n, vec3 v) {
    if (MODEL == MODEL_UNLIT) {
        return clamp(uMaterial.surfaceColour, 0.0, 1.0);  // "without lighting"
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
