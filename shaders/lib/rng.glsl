// Counter-based RNG keyed on (pixel, sample, dimension, seed): GLSL twin of renderer/core/rng.h.
#ifndef SNELL_RNG_GLSL
#define SNELL_RNG_GLSL

uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

float u32_to_unit_float(uint u) { return float(u >> 8u) * (1.0 / 16777216.0); }

struct Rng {
    uint pixel;
    uint sample_index;
    uint seed;
    uint dimension;
};

Rng rng_make(uint pixel, uint sample_index, uint seed) { return Rng(pixel, sample_index, seed, 0u); }

uint rng_next_u32(inout Rng r) {
    uvec4 h = pcg4d(uvec4(r.pixel, r.sample_index, r.dimension >> 2u, r.seed));
    uint out_value = h[r.dimension & 3u];
    r.dimension += 1u;
    return out_value;
}

float rng_next(inout Rng r) { return u32_to_unit_float(rng_next_u32(r)); }

#endif
