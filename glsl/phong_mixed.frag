// Phong shading at mixed rate (an error budget's choice), fragment stage (phong_fragment.glsl).
#version 450
#define MIXED_RATE_STAGES
#include "phong_fragment.glsl"
