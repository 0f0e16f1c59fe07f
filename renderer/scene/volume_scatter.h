// The Khronos draft KHR_materials_volume_scatter (glTF PR #2453) as a snell medium: σ_t from KHR_materials_volume's
// attenuation, the single-scatter albedo from the draft's multi-scatter albedo, g from its scatterAnisotropy.
//
// The draft (README "Multi-Scatter Albedo", after Kulla and Conty 2017, "Revisiting Physically Based Shading at
// Imageworks") gives, per channel,
//     ρ_ss = 1 − (4.09712 + 4.20863·ρ_ms − √(9.59217 + 41.6808·ρ_ms + 17.7126·ρ_ms²))²
// and σ_s = ρ_ss·σ_t, σ_a = (1 − ρ_ss)·σ_t with σ_t = −ln(attenuationColor)/attenuationDistance ("Attenuation":
// with this extension the attenuation counts scattering too). docs/scene_format.md has the whole mapping.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

namespace snell {

/// The draft's single-scatter albedo for a multi-scatter albedo `rho_ms` in [0, 1], clamped to [0, 1]. ρ_ms = 0
/// (the draft's default, "no scattering") gives exactly 0: the formula's rounded constants give 5.7e-6 there.
double single_scatter_albedo(double rho_ms);

/// The medium coefficients for extinction `sigma_t` (1/scene unit, ≥ 0), multi-scatter albedo `rho_ms` (each channel
/// in [0, 1]) and Henyey–Greenstein `g` in (−1, 1). Fills sigma_s, sigma_a and g of `medium`; the rest is kept.
void apply_volume_scatter(Medium& medium, const glm::dvec3& sigma_t, const glm::dvec3& rho_ms, double g);

}  // namespace snell
