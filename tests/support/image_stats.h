// Image-level statistics the GPU render tests share: the z of two images' mean difference from their variance
// images, the image mean and the relative two-seed noise RMS(a − b)/√2 over the mean (convergence.md).
#pragma once

#include "core/image.h"
#include "settings/render_settings.h"

#include <cmath>

namespace snell::test {

/// z of the difference of two images' means (all channels), from their variance images; b scaled by scale_b. The
/// channels of a pixel are not independent (in a grey medium they are equal), so the standard error of the channel
/// sum is bounded by the sum of the channels' standard errors (exact when they are equal) rather than the root of
/// their summed variances, which is √3 too small for a grey scene.
inline double mean_z(const Image& a, const Image& va, const Image& b, const Image& vb, double scale_b = 1.0) {
    double ma = 0, mb = 0, v[3] = {0, 0, 0};
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        ma += a.rgb[i], mb += scale_b * b.rgb[i];
        v[i % 3] += va.rgb[i] + scale_b * scale_b * vb.rgb[i];
    }
    return (ma - mb) / (std::sqrt(v[0]) + std::sqrt(v[1]) + std::sqrt(v[2]));
}

inline double mean_z(const RenderResult& a, const RenderResult& b, double scale_b = 1.0) {
    return mean_z(a.mean, a.variance, b.mean, b.variance, scale_b);
}

inline double image_mean(const Image& a) {
    double m = 0;
    for (float x : a.rgb) m += x;
    return m / double(a.rgb.size());
}

/// Relative two-seed noise RMS(a − b)/√2 over the mean.
inline double two_seed_noise(const Image& a, const Image& b) {
    double d2 = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) {
        double d = double(a.rgb[i]) - double(b.rgb[i]);
        d2 += d * d;
    }
    return std::sqrt(d2 / double(a.rgb.size()) / 2) / (0.5 * (image_mean(a) + image_mean(b)));
}

}  // namespace snell::test
