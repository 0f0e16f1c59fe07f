// Reading an error-against-time curve (app/bench/error_curve.h).
#include "app/bench/error_curve.h"

#include <cmath>

namespace snell::app {

double time_to_error(const std::vector<double>& t, const std::vector<double>& e, double level, CurveReach& reach) {
    if (t.empty() || t.size() != e.size()) {
        reach = CurveReach::empty;
        return 0;
    }
    reach = CurveReach::measured;
    for (size_t i = 0; i < t.size(); ++i) {
        if (e[i] > level) continue;
        if (i == 0) return t[0];  // already below at the first point (an upper bound)
        double a = std::log(e[i - 1]), b = std::log(e[i]), f = (std::log(level) - a) / (b - a);
        return std::exp(std::log(t[i - 1]) + f * (std::log(t[i]) - std::log(t[i - 1])));
    }
    // Extrapolate only a tail that behaves like noise. An unbiased estimator's error falls as t^(−1/2); a biased one
    // (`naive`) flattens onto its bias, which no amount of time removes. The slope is measured over the last 4x of
    // the curve's time (or all of it) so that one noisy point does not decide: in the eleven-scene 64² run of
    // docs/benchmarks.md it was −1.26 … −0.28 for `walter`, −0.53 … −0.44 for `pathtrace` and −0.01 … 0.00 for
    // `naive`; −0.15 separates them with margin on both sides.
    const size_t k = t.size() - 1;
    size_t j = 0;
    for (size_t i = 0; i < k; ++i)
        if (t[i] <= 0.25 * t[k]) j = i;
    if (j < k && t[j] > 0 && t[k] > t[j] && e[j] > 0 && e[k] > 0) {
        double slope = std::log(e[k] / e[j]) / std::log(t[k] / t[j]);
        if (slope > -0.15) {
            reach = CurveReach::stalls;
            return t[k];
        }
    }
    reach = CurveReach::extrapolated;
    double r = e.back() / level;
    return t.back() * r * r;
}

}  // namespace snell::app
