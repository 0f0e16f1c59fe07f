// Image-level statistics the GPU render tests share: the z of two images' mean difference from their variance
// images, the image mean and the relative two-seed noise RMS(a − b)/√2 over the mean (convergence.md).
#pragma once

#include "core/image.h"
#include "solver/render_settings.h"

#include <cmath>

namespace snell::test {

/// z of the difference of two images' means (all channels), from their variance images; b scaled by scale_b.
inline double mean_z(const RenderResult& a, const RenderResult& b, double scale_b = 1.0) {
    double ma = 0, mb = 0, v = 0;
    for (size_t i = 0; i < a.mean.rgb.size(); ++i) {
        ma += a.mean.rgb[i], mb += scale_b * b.mean.rgb[i];
        v += a.variance.rgb[i] + scale_b * scale_b * b.variance.rgb[i];
    }
    return (ma - mb) / std::sqrt(v);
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

} // namespace snell::test
