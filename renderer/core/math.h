// Small GLM-based helpers shared by every renderer library: constants, safe normalisation, orthonormal bases.
#pragma once

#include <cmath>
#include <glm/glm.hpp>

namespace snell {

inline constexpr double k_pi = 3.14159265358979323846;
inline constexpr double k_inv_pi = 1.0 / k_pi;
inline constexpr double k_inv_4pi = 1.0 / (4.0 * k_pi);

/// Unit vector of v, or `fallback` when |v| is zero or not finite.
template <typename V> inline V safe_normalize(const V& v, const V& fallback) {
    auto len = glm::length(v);
    if (!(len > 0) || !std::isfinite(len)) return fallback;
    return v / len;
}

/// Right-handed orthonormal basis (t, b) around the unit vector n (Duff et al. 2017, "Building an
/// Orthonormal Basis, Revisited"); continuous except on a measure-zero set and valid at n = ±z.
template <typename T> inline void orthonormal_basis(const glm::vec<3, T>& n, glm::vec<3, T>& t, glm::vec<3, T>& b) {
    // n.z = −0 counts as positive, as in the GLSL twin (sampling.glsl): std::copysign gave −1 there, so the two
    // backends built different frames (and different samples) for such a normal (tests/parity: SamplingParity).
    T sign = n.z >= T(0) ? T(1) : T(-1);
    T a = T(-1) / (sign + n.z);
    T bb = n.x * n.y * a;
    t = glm::vec<3, T>(T(1) + sign * n.x * n.x * a, sign * bb, -sign * n.x);
    b = glm::vec<3, T>(bb, sign + n.y * n.y * a, -n.y);
}

/// Largest component.
template <typename V> inline auto max_component(const V& v) {
    auto m = v[0];
    for (int i = 1; i < V::length(); ++i) m = v[i] > m ? v[i] : m;
    return m;
}

/// True when every component is finite.
template <typename V> inline bool all_finite(const V& v) {
    for (int i = 0; i < V::length(); ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

}  // namespace snell
