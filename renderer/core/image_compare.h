// Image comparison shared by `snell diff` and the render tests: per-pixel z-test against variance images
// (Šidák-corrected), or a per-pixel tolerance with an allowed failing fraction; plus summary error metrics.
#pragma once

#include "core/image.h"

#include <cstddef>
#include <string>

namespace snell {

struct CompareOptions {
    const Image* var_a = nullptr;     ///< variance of each pixel's estimate of A (sample variance / samples)
    const Image* var_b = nullptr;     ///< same for B; with both absent the tolerance test is used
    /// z-test: family-wise false-failure rate over all pixel-channels, Šidák-corrected per test.
    double alpha = 0.01;
    /// z-test: the images match when at least this fraction of pixel-channels pass (Mitsuba's render tests use
    /// 99.75%: a few heavy-tailed pixels, e.g. on caustics, whose sample variance underestimates the true one,
    /// must not fail a correct renderer).
    double min_pass_fraction = 0.9975;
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
    double rel_rmse = 0;           ///< RMSE over pixel-channels divided by the mean of |B|
    size_t tested = 0;             ///< pixel-channels compared
    size_t failing = 0;
    double fail_fraction = 0;
    double z_threshold = 0;        ///< the Šidák-corrected two-sided |z| limit (z-test only)
    size_t nonfinite_a = 0, nonfinite_b = 0;

    /// A multi-line human report ending with the verdict.
    std::string report() const;
};

/// Two-sided |z| threshold for a per-test significance giving family-wise `alpha` over `tests` (Šidák).
double sidak_z_threshold(double alpha, size_t tests);

/// Compares A against B (B is the reference for relative measures).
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

} // namespace snell
