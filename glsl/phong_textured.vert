// Phong shading with a base colour texture, vertex stage (phong_vertex.glsl).
#version 450
#define TEXTURED
#include "phong_vertex.glsl"
