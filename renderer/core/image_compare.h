// Image comparison shared by `snell diff` and the render tests: with variance images three z-tests (per
// pixel, of the image mean, of 8×8 block means; each Šidák-corrected), or without them a per-pixel tolerance
// with an allowed failing fraction; plus summary error metrics.
//
// Why three: a bias spread over the whole image (a renderer 0.6% low everywhere) is far below any one pixel's
// Šidák limit yet many standard errors off in the image mean; a bias on one region (a missed caustic) shows
// in its blocks' means. The per-pixel test alone said MATCH for both.
#pragma once

#include "core/image.h"

#include <cstddef>
#include <string>

namespace snell {

struct CompareOptions {
    const Image* var_a = nullptr;  ///< variance of each pixel's estimate of A (sample variance / samples)
    const Image* var_b = nullptr;  ///< same for B; with both absent the tolerance test is used
    /// z-tests: family-wise false-failure rate of each of the three tests, Šidák-corrected over its own tests
    /// (pixel-channels, the 3 channels of the mean, block-channels); a correct pair fails one with at most
    /// ~3α.
    double alpha = 0.01;
    /// z-test: the images match when at least this fraction of pixel-channels pass (Mitsuba's render tests use
    /// 99.75%: a few heavy-tailed pixels, e.g. on caustics, whose sample variance underestimates the true one,
    /// must not fail a correct renderer).
    /// The block test uses the same fraction of its block-channels (block means are closer to Gaussian, but a
    /// caustic's underestimated variance survives the averaging); below 400 block-channels that allows none.
    double min_pass_fraction = 0.9975;
    /// Side of the square blocks of the block z-test, in pixels (partial edge blocks are dropped); 0: no
    /// block test. 8×8 = 64 pixels per mean: a bias of 1/8 of a pixel's σ over a block is one block σ.
    int block = 8;
    /// Tolerance test: a pixel-channel passes when |a − b| <= abs_tol + rel_tol·|b|.
    double abs_tol = 1e-3;
    double rel_tol = 0.05;
    /// Tolerance test: allowed fraction of failing pixel-channels.
    double max_fail_fraction = 0.01;
};

struct CompareResult {
    bool same_size = false;
    bool used_z_test = false;
    bool match = false;
    glm::dvec3 mean_a{0.0}, mean_b{0.0};
    double mean_abs_error = 0;
    double max_abs_error = 0;
    int worst_x = 0, worst_y = 0, worst_channel = 0;
    double rel_rmse = 0;  ///< RMSE over pixel-channels divided by the mean of |B|
    size_t tested = 0;    ///< pixel-channels compared
    size_t failing = 0;
    double fail_fraction = 0;
    double z_threshold = 0;  ///< the Šidák-corrected two-sided |z| limit (z-test only)
    size_t nonfinite_a = 0, nonfinite_b = 0;
    bool pixel_pass = true;  ///< the per-pixel test (z or tolerance) passed

    // The image-mean test (z-test only): z of each channel's mean difference, its variance Σ(var_a +
    // var_b)/n² from the variance images (independent pixels), against the Šidák limit over the 3 channels.
    glm::dvec3 mean_z{0.0};
    double mean_z_threshold = 0;
    bool mean_pass = true;

    // The block z-test (z-test only, options.block > 0): z of each block-channel's mean difference.
    int block = 0;             ///< block side used (0: not run)
    size_t blocks_tested = 0;  ///< block-channels compared
    size_t blocks_failing = 0;
    double block_fail_fraction = 0;
    double block_z_threshold = 0;  ///< the Šidák-corrected limit over all block-channels
    double worst_block_z = 0;      ///< largest |z| of a block-channel (Inf where a block is not finite)
    int worst_block_x = 0, worst_block_y = 0, worst_block_channel = 0;  ///< that block, in block units
    bool block_pass = true;

    /// A multi-line human report ending with the verdict.
    std::string report() const;
};

/// Two-sided |z| threshold for a per-test significance giving family-wise `alpha` over `tests` (Šidák).
double sidak_z_threshold(double alpha, size_t tests);

/// Compares A against B (B is the reference for relative measures). The verdict is MATCH only when every
/// test that ran passed and neither image holds NaN/Inf.
CompareResult compare_images(const Image& a, const Image& b, const CompareOptions& options = {});

/// |A − B| per pixel-channel (same size required).
Image difference_image(const Image& a, const Image& b);

/// Means over square blocks: a (W/block)×(H/block) image; partial edge blocks are dropped.
Image block_means(const Image& image, int block);

/// Variance of block means from per-pixel variances of the mean (independent pixels): Σvar / n².
Image block_mean_variances(const Image& variance, int block);

/// Mean structural similarity (Wang et al. 2004) of the displayed images: luminance of the PBR-Neutral tone-mapped,
/// sRGB-encoded pixels, 8×8 windows with stride 4, the standard constants C1 = (0.01)², C2 = (0.03)². 1 = identical.
/// The benchmark reports 1 − SSIM as its perceptual error next to the relative RMSE.
double mean_ssim(const Image& a, const Image& b);

/// Counts NaN/Inf values.
size_t count_nonfinite(const Image& image);

}  // namespace snell
