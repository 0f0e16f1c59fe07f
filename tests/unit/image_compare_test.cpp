// Image comparison: the z-test accepts images that differ by noise and rejects a real bias; tolerance mode.
#include "core/image_compare.h"
#include "core/rng.h"

#include <cmath>
#include <gtest/gtest.h>

namespace snell {

namespace {

/// An image of `mean` plus Gaussian noise of standard deviation `sigma` (Box–Muller), with its variance image.
void noisy(int w, int h, float mean, float sigma, uint32_t seed, Image& img, Image& var) {
    img = Image(w, h);
    var = Image(w, h, sigma * sigma);
    Rng rng(seed, 0, 1);
    for (float& v : img.rgb) {
        double u1 = std::max(1e-12, rng.next_double()), u2 = rng.next_double();
        v = mean + sigma * float(std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979 * u2));
    }
}

} // namespace

TEST(ImageCompare, SidakThresholdGrowsWithTestCount) {
    EXPECT_NEAR(sidak_z_threshold(0.05, 1), 1.95996, 1e-4);
    EXPECT_GT(sidak_z_threshold(0.01, 100000), sidak_z_threshold(0.01, 100));
    // 128×128×3 pixel-channels: per-test p = 0.01/49152 = 2.03e-7, two-sided |z| = 5.195.
    EXPECT_NEAR(sidak_z_threshold(0.01, 49152), 5.195, 0.005);
}

TEST(ImageCompare, NoiseOnlyDifferencesMatch) {
    Image a, va, b, vb;
    noisy(64, 64, 1.0f, 0.05f, 1, a, va);
    noisy(64, 64, 1.0f, 0.05f, 2, b, vb);
    CompareOptions o;
    o.var_a = &va, o.var_b = &vb;
    CompareResult r = compare_images(a, b, o);
    EXPECT_TRUE(r.used_z_test);
    EXPECT_TRUE(r.match) << r.report();
}

TEST(ImageCompare, BiasOfSixSigmaIsDetected) {
    Image a, va, b, vb;
    noisy(64, 64, 1.0f, 0.05f, 1, a, va);
    noisy(64, 64, 1.0f + 6 * 0.05f * std::sqrt(2.0f), 0.05f, 2, b, vb);
    CompareOptions o;
    o.var_a = &va, o.var_b = &vb;
    EXPECT_FALSE(compare_images(a, b, o).match);
}

TEST(ImageCompare, ToleranceModeAndMetrics) {
    Image a(10, 10, 1.0f), b(10, 10, 1.0f);
    a.set(3, 4, {2.0f, 1.0f, 1.0f});
    CompareResult r = compare_images(a, b);
    EXPECT_FALSE(r.used_z_test);
    EXPECT_EQ(r.failing, 1u);
    EXPECT_TRUE(r.match);  // 1 of 300 pixel-channels fails: below the default 1% allowance
    EXPECT_EQ(r.worst_x, 3);
    EXPECT_EQ(r.worst_y, 4);
    EXPECT_EQ(r.worst_channel, 0);
    EXPECT_NEAR(r.max_abs_error, 1.0, 1e-12);
    EXPECT_NEAR(r.rel_rmse, std::sqrt(1.0 / 300.0), 1e-9);
    CompareOptions strict;
    strict.max_fail_fraction = 0;
    EXPECT_FALSE(compare_images(a, b, strict).match);
}

TEST(ImageCompare, NonFiniteValuesNeverMatch) {
    Image a(4, 4, 1.0f), b(4, 4, 1.0f);
    a.rgb[5] = NAN;
    CompareResult r = compare_images(a, b);
    EXPECT_FALSE(r.match);
    EXPECT_EQ(r.nonfinite_a, 1u);
    Image c(5, 4, 1.0f);
    EXPECT_FALSE(compare_images(a, c).same_size);
}

TEST(ImageCompare, BlockMeansAndTheirVariances) {
    Image img(16, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) img.set(x, y, glm::vec3(float(x < 8 ? 1 : 3)));
    Image m = block_means(img, 8);
    ASSERT_EQ(m.width, 2);
    ASSERT_EQ(m.height, 1);
    EXPECT_FLOAT_EQ(m.at(0, 0).x, 1.0f);
    EXPECT_FLOAT_EQ(m.at(1, 0).x, 3.0f);
    Image v = block_mean_variances(Image(16, 8, 64.0f), 8);
    EXPECT_FLOAT_EQ(v.at(0, 0).x, 1.0f);  // 64 pixels of variance 64: the mean has variance 64/64
}

} // namespace snell
