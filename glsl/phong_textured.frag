// Phong shading with a base colour texture, fragment stage (phong_fragment.glsl).
#version 450
#define TEXTURED
#include "phong_fragment.glsl"
