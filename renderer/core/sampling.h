// Warps from the unit square to directions and points, each with its pdf. GLSL twin: shaders/lib/sampling.glsl.
#pragma once

#include "core/math.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace snell {

/// Uniform direction on the unit sphere; pdf 1/(4π) per steradian.
template <typename T> inline glm::vec<3, T> sample_uniform_sphere(T u0, T u1) {
    T z = T(1) - T(2) * u0;
    T r = std::sqrt(std::max(T(0), T(1) - z * z));
    T phi = T(2 * k_pi) * u1;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Uniform direction in the spherical cap {w : dot(w, axis) >= cos_max} around the unit `axis`;
/// pdf 1/(2π(1 − cos_max)).
template <typename T> inline glm::vec<3, T> sample_uniform_cap(const glm::vec<3, T>& axis, T cos_max, T u0, T u1) {
    T z = T(1) - u0 * (T(1) - cos_max);
    T r = std::sqrt(std::max(T(0), T(1) - z * z));
    T phi = T(2 * k_pi) * u1;
    glm::vec<3, T> t, b;
    orthonormal_basis(axis, t, b);
    return glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * b + z * axis);
}

/// Cosine-weighted direction around the unit normal n; pdf cos/π.
template <typename T> inline glm::vec<3, T> sample_cosine_hemisphere(const glm::vec<3, T>& n, T u0, T u1) {
    T r = std::sqrt(u0);
    T phi = T(2 * k_pi) * u1;
    T z = std::sqrt(std::max(T(0), T(1) - u0));
    glm::vec<3, T> t, b;
    orthonormal_basis(n, t, b);
    return glm::normalize(r * std::cos(phi) * t + r * std::sin(phi) * b + z * n);
}

}  // namespace snell
