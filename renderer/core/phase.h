// Henyey–Greenstein phase function with the propagation-direction convention of method.md §9.3.
//
// cos_theta = dot(w_in, w_out) where BOTH are propagation directions (light arrives moving along w_in and leaves
// along w_out); g > 0 is forward scattering, peaked at cos_theta = 1. GLSL twin: shaders/lib/phase.glsl.
#pragma once

#include "core/math.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace snell {

/// HG phase function value (1/sr), normalised over the sphere.
template <typename T> inline T hg_phase(T cos_theta, T g) {
    T denom = T(1) + g * g - T(2) * g * cos_theta;
    return (T(1) - g * g) / (T(4 * k_pi) * denom * std::sqrt(denom));
}

/// Samples cos_theta of HG from a uniform xi in [0,1) (inverse CDF; isotropic when |g| < 1e-3).
template <typename T> inline T hg_sample_cos(T xi, T g) {
    if (std::abs(g) < T(1e-3)) return T(1) - T(2) * xi;
    T s = (T(1) - g * g) / (T(1) - g + T(2) * g * xi);
    T c = (T(1) + g * g - s * s) / (T(2) * g);
    return std::clamp(c, T(-1), T(1));
}

/// Samples a propagation direction w_out scattered from the propagation direction w_in; pdf = hg_phase(dot).
template <typename T> inline glm::vec<3, T> hg_sample(const glm::vec<3, T>& w_in, T g, T xi0, T xi1) {
    T cos_t = hg_sample_cos(xi0, g);
    T sin_t = std::sqrt(std::max(T(0), T(1) - cos_t * cos_t));
    T phi = T(2 * k_pi) * xi1;
    glm::vec<3, T> t, b;
    orthonormal_basis(w_in, t, b);
    return glm::normalize(sin_t * std::cos(phi) * t + sin_t * std::sin(phi) * b + cos_t * w_in);
}

}  // namespace snell
