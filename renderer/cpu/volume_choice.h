// The `auto` volume estimator: which of `integrate` and `sample` a scene gets, decided by a small CPU pilot render.
#pragma once

#include "scene/scene.h"
#include "settings/render_settings.h"

namespace snell::cpu {

/// The pilot: this many pixels across (rows by the render's aspect), one Sobol sample each, fixed seed, with the
/// integrating estimator, so the choice never depends on --seed, --spp or the thread count.
constexpr int k_volume_pilot_width = 24;
constexpr uint32_t k_volume_pilot_seed = 0x5eed;

/// `integrate` when at least this fraction of the pilot's piece ends are vanishing ends (folds), else `sample`.
/// Measured on the committed scenes (docs/volume_estimator.md, "Choosing the estimator"): flat-faceted scenes have
/// none, the nearly flat shading-normal glass tile, mosaic and Pool 0–7%, where `sample` with Sobol and the split
/// is 2–5× more efficient; the smooth and bumpy spheres 62–67%, where `sample`'s fold spikes make it 2–19× worse.
/// 0.25 lies in that gap (near its geometric middle, √(0.07·0.65) ≈ 0.21).
constexpr double k_fold_fraction_for_integrate = 0.25;

/// The rule above applied to a pilot's counts (no piece at all: `sample`, there is nothing to integrate).
VolumeEstimator volume_estimator_for(const VolumeEstimatorChoice& pilot);

/// `settings` with an `automatic` volume estimator resolved by a pilot render on the CPU (the Vulkan backend's
/// path; the CPU renderer resolves its own without building the scene twice). Other settings are returned as is.
RenderSettings resolve_volume_estimator(const Scene& scene, const RenderSettings& settings);

}  // namespace snell::cpu
