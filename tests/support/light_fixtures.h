// Test support for the light-kind tests: a committed scene's light replaced by a directional light, by the far point
// light with the same irradiance, or by a spot light, and the statistical image comparison they share.
#pragma once

#include "core/image.h"
#include "scene/scene.h"
#include "solver/render_settings.h"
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

/// Two renders of the same quantity agree: per pixel (Šidák-corrected z-test, ≥ 99.75% of pixel-channels), and the
/// image means within 4 standard errors. The mean test must have the power to see a 5% error: its relative standard
/// error must be ≤ 1.25% (4σ = 5%), and the same comparison with `a` scaled by 1.05 must fail (the negative control).
inline void expect_same_light(const RenderResult& a, const RenderResult& b, const std::string& what) {
    StatCompare z = compare_statistically(a.mean, a.variance, b.mean, b.variance, 1);
    std::printf("%s: %s\n", what.c_str(), z.report().c_str());
    EXPECT_EQ(z.nonfinite, 0u) << what;
    EXPECT_GE(z.pass_fraction, 0.9975) << what << ": " << z.report();
    const double mean = image_mean(b.mean);
    const double sigma = glm::length(z.mean_sigma) / 3.0;  // of the channel average
    ASSERT_GT(mean, 0.0) << what << ": black image";
    EXPECT_LE(sigma, 0.0125 * mean) << what << ": the mean test lost its power (more samples needed)";
    const double za = (image_mean(a.mean) - mean) / sigma;
    EXPECT_LT(std::abs(za), 4.0) << what << ": image means differ by " << za << " sigma";
    const double zc = (1.05 * image_mean(a.mean) - mean) / sigma;
    EXPECT_GE(std::abs(zc), 4.0) << what << ": a 5% error would pass";
    if (z.pass_fraction < 0.9975 || std::abs(za) >= 4.0) write_failure_images(what, a.mean, b.mean);
}

} // namespace snell::test
