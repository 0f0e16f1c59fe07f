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

} // namespace snell
