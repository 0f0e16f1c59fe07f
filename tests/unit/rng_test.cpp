// The counter-based RNG: deterministic per key, distinct streams per pixel/sample/dimension, uniform output.
#include "core/rng.h"

#include <gtest/gtest.h>
#include <set>
#include <vector>

namespace snell {

TEST(Rng, SameKeyGivesSameStream) {
    Rng a(10, 20, 30), b(10, 20, 30);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u32(), b.next_u32());
}

TEST(Rng, DifferentKeysGiveDifferentStreams) {
    std::set<uint32_t> firsts;
    for (uint32_t p = 0; p < 64; ++p)
        for (uint32_t s = 0; s < 64; ++s) firsts.insert(Rng(p, s, 1).next_u32());
    // 4096 keys: a collision-free 32-bit hash would give 4096 distinct values; allow a birthday collision or two.
    EXPECT_GE(firsts.size(), 4094u);
    EXPECT_NE(Rng(1, 1, 1).next_u32(), Rng(1, 1, 2).next_u32());
}

TEST(Rng, FloatsAreUniformInUnitInterval) {
    const int bins = 32, n = 320000;
    std::vector<int> count(bins, 0);
    Rng rng(5, 6, 7);
    for (int i = 0; i < n; ++i) {
        float u = rng.next_float();
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
        count[int(u * bins)]++;
    }
    double chi2 = 0, e = double(n) / bins;
    for (int c : count) chi2 += (c - e) * (c - e) / e;
    EXPECT_LT(chi2, 52.19);  // χ² with 31 degrees of freedom at significance 0.01
}

TEST(Rng, ConsecutiveDimensionsAreUncorrelated) {
    Rng rng(9, 9, 9);
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        double x = rng.next_double(), y = rng.next_double();
        sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
    }
    double cov = sxy / n - sx / n * sy / n;
    double r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::abs(r), 0.0125);  // 4 standard errors (1/√n = 0.0032) of a zero correlation
}

/// The pair (dimension 2k, 2k + 1) of samples 0..n−1 of one pixel under the Sobol sampler.
std::vector<std::pair<uint32_t, uint32_t>> sobol_pair(uint32_t pixel, uint32_t seed, uint32_t k, uint32_t n) {
    std::vector<std::pair<uint32_t, uint32_t>> out;
    for (uint32_t s = 0; s < n; ++s) {
        Rng rng(pixel, s, seed, Sampler::sobol);
        for (uint32_t d = 0; d < 2 * k; ++d) rng.next_u32();
        uint32_t x = rng.next_u32();
        out.emplace_back(x, rng.next_u32());
    }
    return out;
}

TEST(SobolSampler, EveryPowerOfTwoPrefixIsANetInEachPair) {
    // (0, m, 2)-net: for every split of m bits into a columns and m − a rows, each of the 2^m elementary intervals
    // holds exactly one of the first 2^m points. Checked for prefixes 2..1024, three pairs, two pixels and seeds.
    for (uint32_t pixel : {0u, 12345u})
        for (uint32_t seed : {0u, 7u})
            for (uint32_t k : {0u, 1u, 5u}) {
                auto pts = sobol_pair(pixel, seed, k, 1024);
                for (uint32_t m = 1; m <= 10; ++m)
                    for (uint32_t a = 0; a <= m; ++a) {
                        std::vector<int> cells(size_t(1) << m, 0);
                        for (uint32_t i = 0; i < (1u << m); ++i) {
                            uint32_t cx = a ? pts[i].first >> (32 - a) : 0,
                                     cy = m - a ? pts[i].second >> (32 - (m - a)) : 0;
                            ++cells[(size_t(cx) << (m - a)) | cy];
                        }
                        for (int c : cells)
                            ASSERT_EQ(c, 1)
                                << "pixel " << pixel << " seed " << seed << " pair " << k << " m " << m << " a " << a;
                    }
            }
}

TEST(SobolSampler, UniformAndIndependentAcrossPixelsAndSeeds) {
    // The scrambles are per pixel and seed: the same sample of two pixels (or two seeds) differs, and over many
    // pixels one dimension of one sample is uniform (χ², 31 degrees of freedom at 0.01) — what makes two seeds'
    // images independent estimates and the estimator unbiased.
    const int bins = 32, n = 64000;
    std::vector<int> count(bins, 0);
    for (int p = 0; p < n; ++p) {
        Rng rng(uint32_t(p), 3, 11, Sampler::sobol);
        rng.next_u32();
        count[int(rng.next_double() * bins)]++;
    }
    double chi2 = 0, e = double(n) / bins;
    for (int c : count) chi2 += (c - e) * (c - e) / e;
    EXPECT_LT(chi2, 52.19);
    EXPECT_NE(Rng(1, 0, 1, Sampler::sobol).next_u32(), Rng(2, 0, 1, Sampler::sobol).next_u32());
    EXPECT_NE(Rng(1, 0, 1, Sampler::sobol).next_u32(), Rng(1, 0, 2, Sampler::sobol).next_u32());
    // Deterministic: the same key gives the same numbers (any run, any thread count).
    EXPECT_EQ(Rng(4, 5, 6, Sampler::sobol).next_u32(), Rng(4, 5, 6, Sampler::sobol).next_u32());
}

TEST(SobolSampler, PairsAreDecorrelatedAndDeepDimensionsIndependent) {
    // Dimension 0 of pair 0 against dimension 0 of pair 1 over 4096 samples of one pixel: the index shifts make
    // them uncorrelated (4 standard errors of zero is 0.0625); past k_sobol_dimensions the stream is the
    // independent one.
    auto a = sobol_pair(77, 1, 0, 4096), b = sobol_pair(77, 1, 1, 4096);
    double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
    const double n = 4096;
    for (size_t i = 0; i < a.size(); ++i) {
        double x = u32_to_unit_double(a[i].first), y = u32_to_unit_double(b[i].first);
        sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
    }
    double r = (sxy / n - sx / n * sy / n) / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::abs(r), 0.0625);
    Rng sobol(3, 4, 5, Sampler::sobol), independent(3, 4, 5);
    for (uint32_t d = 0; d < k_sobol_dimensions; ++d) sobol.next_u32(), independent.next_u32();
    EXPECT_EQ(sobol.next_u32(), independent.next_u32());
}

}  // namespace snell
