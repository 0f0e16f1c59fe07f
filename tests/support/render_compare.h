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

/// Writes a, b and |a − b| as EXR into the test output folder (SNELL_TEST_OUTPUT or the system temp dir), named
/// after `tag`; returns the folder.
std::string write_failure_images(const std::string& tag, const Image& a, const Image& b);

} // namespace snell::test
