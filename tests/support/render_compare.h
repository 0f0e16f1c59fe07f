// Test support for radiance tests: statistical comparison of two renders (per pixel or on block means), with the
// images that explain a failure written next to the test log.
#pragma once

#include "core/image.h"

#include <string>

namespace snell::test {

struct StatCompare {
    double pass_fraction = 0;
    size_t tests = 0, failing = 0;
    double z_limit = 0;
    double max_z = 0;
    glm::dvec3 mean_a{0.0}, mean_b{0.0};
    glm::dvec3 mean_sigma{0.0};  ///< standard error of mean_a − mean_b per channel (from the variances)
    size_t nonfinite = 0;
    std::string report() const;
};

/// z-test of A against B using both variance images (variance of each pixel's mean), on `block`×`block` block
/// means (block = 1: per pixel), Šidák-corrected at family-wise level `alpha` over all block-channels.
StatCompare compare_statistically(const Image& a, const Image& var_a, const Image& b, const Image& var_b, int block,
                                  double alpha = 0.01);

/// The spread of the z-scores (a − b)/√(var_a + var_b) over the pixel-channels whose variance sum is positive
/// (pixels that saw nothing on both sides are left out): for two independent renders of the same scene with
/// calibrated variance images, mean ≈ 0 and sd ≈ 1.
struct ZSpread {
    size_t count = 0;  ///< pixel-channels used
    double mean = 0, sd = 0;
};
ZSpread z_spread(const Image& a, const Image& var_a, const Image& b, const Image& var_b);

/// Image means of two renders of the *same samples* (twins that draw the same random numbers for a pixel, sample
/// and seed, rendered with one seed): a paired test, far stronger than one of independent renders where the twins
/// agree sample by sample. Per channel, D = mean(a − b) over the pixels and σ = √(Σ_p d_p²) / N, the standard
/// error of D under the hypothesis that every pixel's difference has mean 0 (its variance is then E[d_p²]); pixels
/// are independent (each is its own scrambled sequence). A bias only makes σ larger, so σ is conservative.
struct PairedMean {
    glm::dvec3 mean_a{0.0}, mean_b{0.0};
    glm::dvec3 sigma{0.0};  ///< standard error of mean_a − mean_b per channel, paired
    /// Whether |mean_a − mean_b| ≤ max(floor · |mean_b|, z · σ) in every channel.
    bool within(double floor, double z) const;
    /// The largest σ / |mean_b| over the channels: the relative bias the test can see is a few times this.
    double max_relative_sigma() const;
    std::string report() const;
};
PairedMean compare_paired_means(const Image& a, const Image& b);

/// `img` with every value multiplied by `factor`: a render with a known bias of (factor − 1), for the negative
/// controls that show a comparison fails when the render is wrong. Scale a variance image by factor².
Image scaled(const Image& img, double factor);

/// Writes a, b and |a − b| as EXR into the test output folder (SNELL_TEST_OUTPUT or the system temp dir), named
/// after `tag`; returns the folder.
std::string write_failure_images(const std::string& tag, const Image& a, const Image& b);

}  // namespace snell::test
