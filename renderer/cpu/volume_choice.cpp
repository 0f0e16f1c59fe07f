// The `auto` volume estimator's rule, and its resolution for renderers other than the CPU's.
#include "cpu/volume_choice.h"

#include "cpu/cpu_renderer.h"

namespace snell::cpu {

VolumeEstimator volume_estimator_for(const VolumeEstimatorChoice& pilot) {
    if (pilot.piece_ends == 0) return VolumeEstimator::sample;
    double folds = double(pilot.fold_ends) / double(pilot.piece_ends);
    return folds >= k_fold_fraction_for_integrate ? VolumeEstimator::integrate : VolumeEstimator::sample;
}

RenderSettings resolve_volume_estimator(const Scene& scene, const RenderSettings& settings) {
    if (settings.volume_estimator != VolumeEstimator::automatic) return settings;
    return CpuRenderer(scene, settings).settings();
}

}  // namespace snell::cpu
