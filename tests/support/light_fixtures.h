// Test support for the light-kind tests: a committed scene's light replaced by a directional light, by the far point
// light with the same irradiance, or by a spot light, and the statistical image comparison they share.
#pragma once

#include "core/image.h"
#include "scene/scene.h"
#include "settings/render_settings.h"
#include "tests/support/image_stats.h"
#include "tests/support/render_compare.h"

#include <cmath>
#include <gtest/gtest.h>
#include <string>

namespace snell::test {

/// Centre and radius of the scene's boundaries (the medium the light reaches through).
inline void boundary_sphere(const Scene& s, glm::dvec3& center, double& radius) {
    Bounds3 b = triangle_bounds(s, 0, uint32_t(s.triangles.size()));
    if (!s.boundaries.empty()) {
        b = Bounds3{};
        for (const Boundary& bd : s.boundaries) {
            Bounds3 x = triangle_bounds(s, bd.first_triangle, bd.triangle_count);
            b.grow(x.lo), b.grow(x.hi);
        }
    }
    center = b.center(), radius = 0.5 * b.diagonal();
}

/// The scene with its light replaced by a directional light shining from where the file's first light is, seen from
/// the boundary's centre, with the irradiance that light gives there (I/d²).
inline Scene with_sun(Scene s) {
    glm::dvec3 c;
    double r;
    boundary_sphere(s, c, r);
    const Light old = s.lights.at(0);
    const glm::dvec3 to_light = old.position - c;
    Light sun;
    sun.name = "sun";
    sun.type = LightType::directional;
    sun.direction = -glm::normalize(to_light);
    sun.intensity = old.intensity / glm::dot(to_light, to_light);
    s.lights = {sun};
    return s;
}

/// How far the far point light stands on the CPU, in boundary radii R: its irradiance varies by ±2/1e6 over the
/// boundary and its directions by 1e-6 rad, far below any pixel's noise (f64 keeps L − P to 1e-10 of R there).
inline constexpr double k_far_radii = 1e6;
/// On Vulkan, 1000 radii: at 1e6 the f32 far light raised the flat slab's image mean by 6% (measured; the likely
/// cause is the flat solver's 1-D Newton along |L' − V'| ≈ far·R, whose f32 rounding, 6e-8 of it, is 0.06·R there and
/// 6e-5·R at 1000 radii). The ±0.2% irradiance difference this leaves is covered by far_model_error below.
inline constexpr double k_far_radii_f32 = 1e3;

/// The far point light's largest relative irradiance difference from the sun's over what the images show, for a far
/// light `far` boundary radii away: ±2/far at the boundary, with room for floors up to five boundary radii from its
/// centre. The comparison adds it to each pixel's error (expect_same_light): floor pixels under direct light are
/// nearly noise-free (measured 7e-9 relative on the glass tile's floor), so without it the far light's 2/far failed
/// them while testing nothing about the sun (the tile's floor at 1000 radii: 200 standard errors).
inline double far_model_error(double far) { return 10.0 / far; }

/// The point light standing in for the scene's directional light: `far` boundary radii away along −direction from
/// the boundary's centre, with intensity E·d² (the same irradiance at the centre). Over the boundary its irradiance
/// varies by ±2/far and its directions by 1/far rad from the sun's.
inline Scene with_far_point(Scene s, double far) {
    glm::dvec3 c;
    double r;
    boundary_sphere(s, c, r);
    const Light sun = s.lights.at(0);
    Light p;
    p.name = "far point";
    p.position = c - far * r * sun.direction;
    p.intensity = sun.intensity * (far * r) * (far * r);
    s.lights = {p};
    return s;
}

/// The scene's point light made a spot aimed at the boundary's centre with cone half-angles (inner, outer) in units
/// of the angle the boundary's bounding sphere subtends from the light; `away` aims it the opposite way.
inline Scene with_spot(Scene s, double inner, double outer, bool away = false) {
    glm::dvec3 c;
    double r;
    boundary_sphere(s, c, r);
    Light& l = s.lights.at(0);
    const double subtended = std::asin(std::min(1.0, r / glm::length(c - l.position)));
    l.type = LightType::spot;
    l.direction = glm::normalize(c - l.position) * (away ? -1.0 : 1.0);
    l.inner_cone = inner * subtended, l.outer_cone = std::min(outer * subtended, 0.5 * 3.141592653589793);
    return s;
}

/// Two renders of the same quantity agree: per pixel (Šidák-corrected z-test, ≥ 99.75% of pixel-channels, each
/// pixel's error widened by `model_error` × its value, the known difference of what the two renders model), and the
/// image means per channel within 4 standard errors (two-sided p = 6e-5 per channel). Per channel, because the
/// channels of one render are correlated (the same paths carry all three), so a z-score of their average with the
/// channel errors added in quadrature would understate its error. The mean test must have the power to see an error
/// of `resolve` (relative): each channel's standard error must be ≤ resolve/4 of its mean, so that such a bias sits
/// ≥ 4 standard errors out — the negative control, failing when too few samples were taken. `paired`: a and b are
/// renders of the same samples (one seed and sample count, the same random numbers drawn: twins, or two lights that
/// draw none), so the mean test uses the paired standard error (render_compare.h compare_paired_means), far smaller
/// where the two agree sample by sample, and allows the model's known difference, model_error of the mean, besides.
inline void expect_same_light(const RenderResult& a, const RenderResult& b, const std::string& what,
                              double resolve = 0.05, double model_error = 0.0, bool paired = false) {
    Image var_b = b.variance;
    for (size_t i = 0; i < var_b.rgb.size(); ++i)
        var_b.rgb[i] = float(double(var_b.rgb[i]) + std::pow(model_error * double(b.mean.rgb[i]), 2));
    StatCompare z = compare_statistically(a.mean, a.variance, b.mean, var_b, 1);
    std::printf("%s: %s\n", what.c_str(), z.report().c_str());
    EXPECT_EQ(z.nonfinite, 0u) << what;
    EXPECT_GE(z.pass_fraction, 0.9975) << what << ": " << z.report();
    const PairedMean pm = compare_paired_means(a.mean, b.mean);
    if (paired) std::printf("%s: %s\n", what.c_str(), pm.report().c_str());
    bool means_differ = false;
    for (int c = 0; c < 3; ++c) {
        const double mean = z.mean_b[c], sigma = paired ? pm.sigma[c] : z.mean_sigma[c];
        ASSERT_GT(mean, 0.0) << what << ": black channel " << c;
        EXPECT_LE(sigma, 0.25 * resolve * mean) << what << ": channel " << c << ": the mean test cannot see a "
                                                << 100 * resolve << "% error (more samples needed)";
        const double allowed = 4.0 * sigma + (paired ? model_error * mean : 0.0);
        const double diff = z.mean_a[c] - mean;
        EXPECT_LT(std::abs(diff), allowed) << what << ": channel " << c << " means differ by " << diff / sigma
                                           << " sigma (allowed " << allowed / sigma << ")";
        means_differ = means_differ || !(std::abs(diff) < allowed);
    }
    // The negative control (issue 12 item 5): `a` made too bright by `resolve` must fail the same mean test (its σ
    // recomputed where paired, where the bias enlarges it; scaled by 1 + resolve, an upper bound, where not).
    const PairedMean pb = compare_paired_means(scaled(a.mean, 1 + resolve), b.mean);
    bool control_fails = false;
    for (int c = 0; c < 3; ++c) {
        const double mean = z.mean_b[c], sigma = paired ? pb.sigma[c] : (1 + resolve) * z.mean_sigma[c];
        const double allowed = 4.0 * sigma + (paired ? model_error * mean : 0.0);
        control_fails = control_fails || !(std::abs((1 + resolve) * z.mean_a[c] - mean) < allowed);
    }
    EXPECT_TRUE(control_fails) << what << ": a " << 100 * resolve << "% bias passes the mean test";
    if (z.pass_fraction < 0.9975 || means_differ) write_failure_images(what, a.mean, b.mean);
}

}  // namespace snell::test
