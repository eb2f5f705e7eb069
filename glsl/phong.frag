// Phong shading, fragment stage (phong_fragment.glsl).
#version 450
#include "phong_fragment.glsl"
