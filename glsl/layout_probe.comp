// Test probe: writes every field of the two uniform blocks, in declaration order, as floats, so
// a test can check that the host's #[repr(C)] structs put each field where std140 does.
#version 450
#include "lighting.glsl"

layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 2) buffer Probe { float values[]; };

int k = 0;
void put(float x) { values[k++] = x; }
void put3(vec3 x) { put(x.x); put(x.y); put(x.z); }
void put4(vec4 x) { put3(x.xyz); put(x.w); }

void main() {
    for (int i = 0; i < MAX_LIGHTS; i++) {
        put3(uLight[i].La);  put(float(uLight[i].type));
        put3(uLight[i].Ld);  put(uLight[i].innerAngle);
        put3(uLight[i].Ls);  put(uLight[i].outerAngle);
        put3(uLight[i].att); put(uLight[i].cutoff);
        put3(uLight[i].pos); put(uLight[i].exponent);
        put3(uLight[i].dir); put(float(uLight[i].spotMode));
        put(uLight[i].cosInner); put(uLight[i].cosOuter); put(uLight[i].cosCutoff);
    }
    put3(uGlobalAmbient); put(float(uNumLights));
    put3(uCoolColour); put(uAlpha);
    put3(uWarmColour); put(uBeta);
    put(uEdgeThickness); put(uSpecularCutoff); put(uNumOfThresholds); put(float(uGoochMix));
    for (int c = 0; c < 4; c++) put4(uModelViewProjectionMatrix[c]);
    for (int c = 0; c < 4; c++) put4(uModelMatrix[c]);
    for (int c = 0; c < 3; c++) put3(uNormalMatrix[c]);
    put3(uViewpoint);
    put3(uMaterial.Ka); put(uMaterial.shininess);
    put3(uMaterial.Kd); put(uMaterial.blinnShininess);
    put3(uMaterial.Ks);
    put3(uMaterial.Ke);
    put3(uMaterial.surfaceColour);
    put3(uAmbient);
    put3(uAmbientKa);
    for (int i = 0; i < MAX_LIGHTS; i++) put3(uKdLd[i]);
    for (int i = 0; i < MAX_LIGHTS; i++) put3(uKsLs[i]);
}
