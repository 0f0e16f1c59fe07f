// Counter-based RNG keyed on (pixel, sample, dimension, seed), independent or Sobol: GLSL twin of renderer/core/rng.h.
// The including shader defines g_loop (the loop budget counter) and k_sampler.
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

uint hash_u32(uint x) {
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return x;
}

/// The first two Sobol dimensions as 32-bit fractions (twin of sobol_dimension in core/rng.h).
uint sobol_dimension(uint index, uint dimension) {
    if (dimension == 0u) return bitfieldReverse(index);
    uint x = 0u, v = 1u << 31u;
    // At most 32 iterations, fewer for small indices (the loop ends with the index's highest bit).
    for (; index != 0u; index >>= 1u, v ^= v >> 1u) {
        loop_count(1u);
        if ((index & 1u) != 0u) x ^= v;
    }
    return x;
}

/// Nested, hash-based scramble of a fraction (twin of owen_scramble in core/rng.h; bit-exact).
uint owen_scramble(uint x, uint seed) {
    x = bitfieldReverse(x);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16u) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return bitfieldReverse(x);
}

const uint k_sobol_dimensions = 64u;

struct Rng {
    uint pixel;
    uint sample_index;
    uint seed;
    uint dimension;
    uint sampler_kind;  ///< 0 independent, 1 sobol
};

/// A stream with the pipeline's sampler (k_sampler: a specialization constant of the including shader).
Rng rng_make(uint pixel, uint sample_index, uint seed) { return Rng(pixel, sample_index, seed, 0u, k_sampler); }

uint rng_next_u32(inout Rng r) {
    uint d = r.dimension;
    r.dimension += 1u;
    if (r.sampler_kind == 1u && d < k_sobol_dimensions) {
        uint key = hash_u32(r.pixel ^ hash_u32(r.seed ^ 0x5bd1e995u));
        uint index = owen_scramble(r.sample_index, hash_u32(key ^ hash_u32((d >> 1u) + 0x68e31da4u)));
        uint x = sobol_dimension(index, d & 1u);
        return owen_scramble(x, hash_u32(key ^ hash_u32(d + 0xb5297a4du)));
    }
    uvec4 h = pcg4d(uvec4(r.pixel, r.sample_index, d >> 2u, r.seed));
    return h[d & 3u];
}

float rng_next(inout Rng r) { return u32_to_unit_float(rng_next_u32(r)); }

#endif
