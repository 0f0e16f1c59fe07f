// Counter-based random numbers keyed on (pixel, sample, dimension, seed): the same image for a given seed on any
// thread count, run or device. GLSL twin: shaders/lib/rng.glsl (bound by a parity test).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

namespace snell {

/// PCG4D hash of Jarzynski & Olano, "Hash Functions for GPU Rendering" (JCGT 2020): a bijection on 4×32 bits with
/// good avalanche, cheap on GPUs.
inline glm::uvec4 pcg4d(glm::uvec4 v) {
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

/// Uniform float in [0, 1) from the top 24 bits (exactly representable, never 1).
inline float u32_to_unit_float(uint32_t u) { return float(u >> 8) * (1.0f / 16777216.0f); }

/// Uniform double in [0, 1) from 32 bits; the CPU reference uses doubles but the same stream of integers.
inline double u32_to_unit_double(uint32_t u) { return double(u) * (1.0 / 4294967296.0); }

/// One random stream per (pixel, sample): dimension d returns component d%4 of pcg4d(pixel, sample, d/4, seed).
struct Rng {
    uint32_t pixel = 0;
    uint32_t sample = 0;
    uint32_t seed = 0;
    uint32_t dimension = 0;

    Rng(uint32_t pixel_index, uint32_t sample_index, uint32_t seed_value)
        : pixel(pixel_index), sample(sample_index), seed(seed_value) {}

    /// The next 32 random bits of this stream.
    uint32_t next_u32() {
        glm::uvec4 h = pcg4d(glm::uvec4(pixel, sample, dimension >> 2u, seed));
        uint32_t out = h[int(dimension & 3u)];
        ++dimension;
        return out;
    }
    float next_float() { return u32_to_unit_float(next_u32()); }
    double next_double() { return u32_to_unit_double(next_u32()); }
};

} // namespace snell
