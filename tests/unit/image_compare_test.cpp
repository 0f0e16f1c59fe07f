// Image comparison: the z-tests (per pixel, image mean, 8×8 blocks) accept images that differ by noise and
// reject a real bias, a global one below every pixel's limit and a local one included; tolerance mode.
#include "core/image_compare.h"
#include "core/rng.h"

#include <cmath>
#include <cstdio>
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

}  // namespace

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

TEST(ImageCompare, HalfAPercentMeanShiftAtFiveSigmaIsDifferent) {
    // Two renders of the same scene whose means differ by 0.5%: per-pixel σ 0.04 on a mean of 1, so over
    // 64×64 pixels the image-mean difference has σ = 0.04·√2/64 = 8.8e-4 and 0.005 is 5.7σ, while each pixel
    // differs by 0.09 of its own σ and each 8×8 block by 0.7 of its σ: no pixel and no block test can see it.
    Image a, va, b, vb;
    noisy(64, 64, 1.0f, 0.04f, 11, a, va);
    noisy(64, 64, 1.005f, 0.04f, 12, b, vb);
    CompareOptions o;
    o.var_a = &va, o.var_b = &vb;
    CompareResult r = compare_images(a, b, o);
    // The realised z is the nominal 5.7 plus unit noise; 4 checks the construction, not the test.
    for (int k = 0; k < 3; ++k) EXPECT_GE(std::abs(r.mean_z[k]), 4.0) << r.report();
    std::printf("%s", r.report().c_str());
    EXPECT_TRUE(r.pixel_pass) << r.report();  // what the per-pixel test alone said: MATCH
    EXPECT_TRUE(r.block_pass) << r.report();
    EXPECT_FALSE(r.mean_pass) << r.report();
    EXPECT_FALSE(r.match) << r.report();
    EXPECT_NE(r.report().find("image-mean test"), std::string::npos);
    EXPECT_NE(r.report().find("verdict: DIFFERENT"), std::string::npos);
}

TEST(ImageCompare, LocalBiasIsCaughtByTheBlockTest) {
    // Four of the 64 blocks are off by 8 block σ (= 1 pixel σ·√2), two up and two down so that the image mean
    // does not move: only the block test can see it (the per-pixel limit at 12 288 tests is 4.9σ).
    Image a, va, b, vb;
    noisy(64, 64, 1.0f, 0.04f, 21, a, va);
    noisy(64, 64, 1.0f, 0.04f, 22, b, vb);
    const float shift = 0.04f * std::sqrt(2.0f);
    const int blocks[4][3] = {{1, 1, +1}, {6, 2, +1}, {3, 5, -1}, {5, 6, -1}};
    for (const auto& k : blocks)
        for (int y = 8 * k[1]; y < 8 * k[1] + 8; ++y)
            for (int x = 8 * k[0]; x < 8 * k[0] + 8; ++x) b.set(x, y, b.at(x, y) + glm::vec3(float(k[2]) * shift));
    CompareOptions o;
    o.var_a = &va, o.var_b = &vb;
    CompareResult r = compare_images(a, b, o);
    EXPECT_TRUE(r.pixel_pass) << r.report();
    EXPECT_TRUE(r.mean_pass) << r.report();
    EXPECT_FALSE(r.block_pass) << r.report();
    // 4 blocks × 3 channels, each ~8σ against the 4.0σ limit (Šidák over 192 block-channels).
    EXPECT_GE(r.blocks_failing, 6u) << r.report();
    EXPECT_FALSE(r.match);
    EXPECT_NE(r.report().find("block z-test (8x8)"), std::string::npos);
    // With the block test off, the same pair matches: the test is what catches it.
    o.block = 0;
    EXPECT_TRUE(compare_images(a, b, o).match);
}

TEST(ImageCompare, IdenticalStatisticsMatch) {
    // 200 pairs of images drawn from the same distribution: each of the three tests falsely fails with
    // probability at most α = 0.01 (the per-pixel one, with its 0.25% allowance, almost never), so about 2%
    // of the pairs may be called DIFFERENT; 10 of 200 (5%) bounds that (binomial(200, 0.02) exceeds 10 with
    // probability 0.5%). The seeds are fixed: the count is reproducible.
    int different = 0, mean_failures = 0, block_failures = 0, pixel_failures = 0;
    for (uint32_t pair = 0; pair < 200; ++pair) {
        Image a, va, b, vb;
        noisy(32, 32, 0.5f, 0.1f, 1000 + 2 * pair, a, va);
        noisy(32, 32, 0.5f, 0.1f, 1001 + 2 * pair, b, vb);
        CompareOptions o;
        o.var_a = &va, o.var_b = &vb;
        CompareResult r = compare_images(a, b, o);
        different += !r.match, mean_failures += !r.mean_pass, block_failures += !r.block_pass;
        pixel_failures += !r.pixel_pass;
        ASSERT_EQ(r.blocks_tested, 4u * 4u * 3u);
    }
    std::printf("  200 pairs: %d DIFFERENT (pixel %d, mean %d, block %d)\n", different, pixel_failures, mean_failures,
                block_failures);
    EXPECT_LE(different, 10);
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

}  // namespace snell
