// Counter-based random numbers keyed on (pixel, sample, dimension, seed): the same image for a given seed on any
// thread count, run or device. GLSL twin: shaders/lib/rng.glsl (bound by parity tests).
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

/// A 32-bit integer hash with good avalanche (Wellons' "lowbias32"): the seeds of the scrambles below.
inline uint32_t hash_u32(uint32_t x) {
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return x;
}

inline uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1u) & 0x55555555u) | ((x & 0x55555555u) << 1u);
    x = ((x >> 2u) & 0x33333333u) | ((x & 0x33333333u) << 2u);
    x = ((x >> 4u) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4u);
    x = ((x >> 8u) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8u);
    return (x >> 16u) | (x << 16u);
}

/// The first two dimensions of the Sobol sequence as 32-bit fractions: van der Corput (the bit-reversed index)
/// and the dimension of the primitive polynomial x + 1 (direction numbers v_k = v_{k−1} ⊕ (v_{k−1} >> 1)). Every
/// aligned block of 2^m indices is a (0, m, 2)-net in base 2.
inline uint32_t sobol_dimension(uint32_t index, int dimension) {
    if (dimension == 0) return reverse_bits(index);
    uint32_t x = 0, v = 1u << 31u;
    for (; index; index >>= 1u, v ^= v >> 1u)
        if (index & 1u) x ^= v;
    return x;
}

/// A nested scramble of a 32-bit fraction in the manner of Owen, hash-based after Laine & Karras (2011) and
/// Burley (2020): in bit-reversed order, multiplications by even constants and by odd ones and an added seed each
/// change a bit only through the bits below it, i.e. the fraction's bit b only through the bits above b. So every
/// elementary interval is permuted as a block, a net stays a net, and the output is uniform over seeds. Loop-free,
/// with the GLSL twin in shaders/lib/rng.glsl (bit-exact: integer arithmetic only).
inline uint32_t owen_scramble(uint32_t x, uint32_t seed) {
    x = reverse_bits(x);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16u) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return reverse_bits(x);
}

/// How a stream draws its numbers.
enum class Sampler : uint32_t {
    independent = 0,  ///< every dimension an independent hash (round 1)
    sobol = 1,        ///< padded, Owen-scrambled Sobol pairs (below), independent past k_sobol_dimensions
};

/// Dimensions drawn from the Sobol pairs; later ones (deep eye paths) are independent.
inline constexpr uint32_t k_sobol_dimensions = 64;

/// One random stream per (pixel, sample): dimension d returns component d%4 of pcg4d(pixel, sample, d/4, seed).
/// With Sampler::sobol, dimensions 2k and 2k + 1 are the two Sobol dimensions above at a per-(pixel, k, seed)
/// nested scramble of the sample index (an aligned block of 2^m samples maps to an aligned block, so every
/// power-of-two prefix of a pixel's samples is a (0, m, 2)-net in each pair, and the pairs are decorrelated), each
/// coordinate Owen-scrambled with its own hash of (pixel, dimension, seed): uniform, progressive, and independent
/// across pixels and seeds.
struct Rng {
    uint32_t pixel = 0;
    uint32_t sample = 0;
    uint32_t seed = 0;
    uint32_t dimension = 0;
    Sampler sampler = Sampler::independent;

    Rng(uint32_t pixel_index, uint32_t sample_index, uint32_t seed_value, Sampler s = Sampler::independent)
        : pixel(pixel_index), sample(sample_index), seed(seed_value), sampler(s) {}

    /// The next 32 random bits of this stream.
    uint32_t next_u32() {
        const uint32_t d = dimension++;
        if (sampler == Sampler::sobol && d < k_sobol_dimensions) {
            const uint32_t key = hash_u32(pixel ^ hash_u32(seed ^ 0x5bd1e995u));
            // The pair's own order of the samples: a nested scramble of the index (bit b flipped by the bits
            // above it) maps every aligned block of 2^m indices onto an aligned block, so each power-of-two prefix
            // stays a net, while it does not commute with the coordinates' scrambles (a plain XOR shift of the
            // index did, and left the pairs 95% correlated: tests/unit/rng_test.cpp).
            const uint32_t index = owen_scramble(sample, hash_u32(key ^ hash_u32((d >> 1u) + 0x68e31da4u)));
            const uint32_t x = sobol_dimension(index, int(d & 1u));
            return owen_scramble(x, hash_u32(key ^ hash_u32(d + 0xb5297a4du)));
        }
        glm::uvec4 h = pcg4d(glm::uvec4(pixel, sample, d >> 2u, seed));
        return h[int(d & 3u)];
    }
    float next_float() { return u32_to_unit_float(next_u32()); }
    double next_double() { return u32_to_unit_double(next_u32()); }
};

}  // namespace snell
