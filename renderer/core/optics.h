// Optics of a smooth dielectric boundary, and the conventions every snell file uses (written once, here).
//
// Conventions (docs: ../shared/docs/method.md §1):
//  * N is always the OUTWARD unit normal of a medium boundary (from the medium to the outside).
//  * Indices are named by side: int_ior = n inside the boundary, ext_ior = n outside (air, 1). The relative
//    index is eta = int_ior / ext_ior. Never a bare "eta" without saying this.
//  * On a refraction connection, w_v = (V − P)/|V − P| points from the boundary point P into the medium towards
//    the receiver V (it is also the direction light travels on the inner leg) and w_l = (L − P)/|L − P| points
//    from P to the light (light travels along −w_l). Both point AWAY from P.
//  * Eye-ray directions `d` are propagation directions (away from the camera).
//  * sigma_s, sigma_a, sigma_t are per scene unit (1/m), linear RGB; radiant intensity I in W/sr.
// GLSL twin: shaders/lib/optics.glsl.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace snell {

/// Unpolarised Fresnel reflectance of a smooth dielectric for light crossing from index n_i to index n_t.
/// cos_i = |cos| of the angle to the normal on the n_i side. Returns 1 under total internal reflection.
/// `cos_t_out` receives the cosine on the n_t side (0 under TIR).
template <typename T> inline T fresnel_dielectric(T cos_i, T n_i, T n_t, T& cos_t_out) {
    cos_i = std::clamp(cos_i, T(0), T(1));
    T sin_t2 = (n_i / n_t) * (n_i / n_t) * std::max(T(0), T(1) - cos_i * cos_i);
    if (sin_t2 >= T(1)) {
        cos_t_out = T(0);
        return T(1);
    }
    T cos_t = std::sqrt(T(1) - sin_t2);
    cos_t_out = cos_t;
    T rs = (n_i * cos_i - n_t * cos_t) / (n_i * cos_i + n_t * cos_t);
    T rp = (n_t * cos_i - n_i * cos_t) / (n_t * cos_i + n_i * cos_t);
    return T(0.5) * (rs * rs + rp * rp);
}

/// Fresnel transmittance at a refraction connection (method.md §9.2): cos_l = cos θ_L on the outside
/// (index ext_ior), cos_v = cos θ_V on the inside (index int_ior), both unsigned and consistent with Snell.
template <typename T> inline T fresnel_transmittance_connection(T cos_l, T cos_v, T eta) {
    T rs = (cos_l - eta * cos_v) / (cos_l + eta * cos_v);
    T rp = (eta * cos_l - cos_v) / (eta * cos_l + cos_v);
    return T(1) - T(0.5) * (rs * rs + rp * rp);
}

/// How a thin pane (thin-walled KHR_materials_transmission: docs/scene_format.md) divides light arriving at an angle
/// whose cosine to the pane's normal is ±cos_i (either side): F, the unpolarised Fresnel reflectance from air into
/// glass of index `ior`, is mirrored; t·(1 − F) passes straight through (no offset, no medium), t the
/// transmissionFactor; (1 − t)(1 − F) is left to the pane's diffuse base (a Lambertian surface of its albedo).
template <typename T> struct PaneSplit { T reflect, pass, diffuse; };

template <typename T> inline PaneSplit<T> pane_split(T cos_i, T ior, T transmission) {
    T unused;
    const T F = fresnel_dielectric(std::abs(cos_i), T(1), ior, unused);
    return {F, transmission * (T(1) - F), (T(1) - transmission) * (T(1) - F)};
}

/// Mirror reflection of the propagation direction d about the unit normal n (either orientation).
template <typename V> inline V reflect_direction(const V& d, const V& n) { return d - (2 * glm::dot(d, n)) * n; }

/// Refraction of the propagation direction d through a surface with unit normal n facing the incoming side
/// (dot(d, n) < 0), going from index n_i to n_t, given the transmitted cosine from fresnel_dielectric.
template <typename V, typename T> inline V refract_direction(const V& d, const V& n, T n_i, T n_t, T cos_t) {
    T ratio = n_i / n_t;
    T cos_i = -glm::dot(d, n);
    return glm::normalize(ratio * d + (ratio * cos_i - cos_t) * n);
}

}  // namespace snell
