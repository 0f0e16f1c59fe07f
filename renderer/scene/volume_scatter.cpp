// KHR_materials_volume_scatter's conversion to σ_s, σ_a and g.
#include "scene/volume_scatter.h"

#include <algorithm>
#include <cmath>

namespace snell {

double single_scatter_albedo(double rho_ms) {
    if (!(rho_ms > 0)) return 0.0;
    const double root = std::sqrt(9.59217 + 41.6808 * rho_ms + 17.7126 * rho_ms * rho_ms);
    const double t = 4.09712 + 4.20863 * rho_ms - root;
    return std::clamp(1.0 - t * t, 0.0, 1.0);
}

void apply_volume_scatter(Medium& medium, const glm::dvec3& sigma_t, const glm::dvec3& rho_ms, double g) {
    for (int k = 0; k < 3; ++k) {
        const double rho_ss = single_scatter_albedo(rho_ms[k]);
        medium.sigma_s[k] = rho_ss * sigma_t[k];
        medium.sigma_a[k] = (1.0 - rho_ss) * sigma_t[k];
    }
    medium.g = g;
}

}  // namespace snell
