// Phong shading, vertex stage (phong_vertex.glsl).
#version 450
#include "phong_vertex.glsl"
