// msaa.glsl: where a fragment is shaded with MSAA.
//
// With SAMPLES > 1 a triangle that covers some of a pixel's samples is shaded once for them,
// at the pixel's centre as with one sample, or at the mean of those samples, which lies inside
// the triangle (below, CENTRE_DEPTH): at an outline or a grazing view, a centre outside the
// triangle would have its position, normal and colours extrapolated past the surface. A value
// is carried to the mean along its screen derivatives (at_offset).
#ifndef MSAA_GLSL
#define MSAA_GLSL

// The samples per pixel (render::Plan): 1 leaves all of this out.
layout(constant_id = 14) const int SAMPLES = 1;

// Vulkan's standard sample positions (x right, y down, in the pixel: src/pixel.rs).
const vec2 SAMPLES_2[2] = vec2[](vec2(0.75, 0.75), vec2(0.25, 0.25));
const vec2 SAMPLES_4[4] = vec2[](vec2(0.375, 0.125), vec2(0.875, 0.375), vec2(0.125, 0.625), vec2(0.625, 0.875));
const vec2 SAMPLES_8[8] = vec2[](vec2(0.5625, 0.3125), vec2(0.4375, 0.6875), vec2(0.8125, 0.5625), vec2(0.3125, 0.1875),
                                 vec2(0.1875, 0.8125), vec2(0.0625, 0.4375), vec2(0.6875, 0.9375), vec2(0.9375, 0.0625));
// Bit m: whether the pixel's centre lies in the hull of the samples in mask m (src/pixel.rs
// computes them from the positions and checks these).
const uint CENTRE_IN_HULL_2 = 0x8u;
const uint CENTRE_IN_HULL_4 = 0xeac0u;
const uint CENTRE_IN_HULL_8[8] = uint[](0xf8a8c888u, 0xf8a8f8a8u, 0xfaaafa88u, 0xfaaafaaau, 0xffffcc88u, 0xfffffcfcu, 0xffffff88u, 0xffffffffu);

vec2 sample_position(int i) {
    if (SAMPLES == 2) return SAMPLES_2[i];
    if (SAMPLES == 4) return SAMPLES_4[i];
    return SAMPLES_8[i & 7];
}

bool centre_in_hull(uint mask) {
    if (SAMPLES == 2) return ((CENTRE_IN_HULL_2 >> mask) & 1u) != 0u;
    if (SAMPLES == 4) return ((CENTRE_IN_HULL_4 >> mask) & 1u) != 0u;
    return ((CENTRE_IN_HULL_8[(mask >> 5) & 7u] >> (mask & 31u)) & 1u) != 0u;
}

// Where a fragment is shaded, from the pixel's centre: the centre where it lies in the hull of
// the samples covered; where it does not, still the centre where the triangle goes on to it as
// the surface does (its depth changes by less than CENTRE_DEPTH of itself between the centre
// and those samples' mean, and it faces the eye alike at both: its neighbour on the surface
// shows about that there, as with one sample); else, at an outline or where the view grazes the
// triangle, the mean. The stages decide with covered_mean() and same_depth().
const float CENTRE_DEPTH = 0.01;

// The mean of the covered samples, from the pixel's centre; 0 where the centre lies in their
// hull, and with one sample.
vec2 covered_mean() {
    if (SAMPLES == 1) return vec2(0.0);
    uint mask = uint(gl_SampleMaskIn[0]) & ((1u << uint(SAMPLES)) - 1u);
    if (mask == 0u || centre_in_hull(mask)) return vec2(0.0);
    vec2 sum = vec2(0.0);
    float covered = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        if (((mask >> uint(i)) & 1u) != 0u) {
            sum += sample_position(i);
            covered += 1.0;
        }
    }
    return sum / covered - 0.5;
}

// Whether the triangle's depth changes by at most CENTRE_DEPTH of itself from the pixel's centre
// to `offset` (1/w, gl_FragCoord.w, is linear on the screen). In uniform control flow.
bool same_depth(vec2 offset) {
    if (SAMPLES == 1) return true;
    float w = gl_FragCoord.w;
    float there = w + dFdxFine(w) * offset.x + dFdyFine(w) * offset.y;
    return abs(there - w) <= CENTRE_DEPTH * abs(there);
}

// `value`, interpolated at the pixel's centre, taken `offset` from it. On the triangle, value
// times 1/w (gl_FragCoord.w) and 1/w are linear on the screen, so their derivatives over the
// quad carry them exactly (perspective-correct, also where the view grazes the triangle and
// value itself is far from linear on the screen). Called in uniform control flow: the
// derivatives are the whole quad's.
vec4 at_offset(vec4 value, vec2 offset) {
    if (SAMPLES == 1) return value;
    float w = gl_FragCoord.w;
    vec4 q = value * w;
    q += dFdxFine(q) * offset.x + dFdyFine(q) * offset.y;
    return q / (w + dFdxFine(w) * offset.x + dFdyFine(w) * offset.y);
}

vec3 at_offset(vec3 value, vec2 offset) {
    if (SAMPLES == 1) return value;
    return at_offset(vec4(value, 0.0), offset).xyz;
}

#endif
