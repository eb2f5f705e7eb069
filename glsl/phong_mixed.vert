// Phong shading at mixed rate (an error budget's choice), vertex stage (phong_vertex.glsl).
#version 450
#define MIXED_RATE_STAGES
#include "phong_vertex.glsl"
