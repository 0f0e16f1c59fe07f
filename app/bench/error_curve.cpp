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
    // Extrapolate only a tail that behaves like noise. An unbiased estimator's error falls as t^(−1/2); with the
    // scatter of one sweep the measured slope of the last doubling lands within ±0.15 of −0.5, so a tail flatter
    // than −1/4 (over the last half of the curve's time, at least two points) is a bias floor, which no amount of
    // time removes.
    size_t k = t.size() - 1, j = k;
    while (j > 0 && t[j - 1] > 0.5 * t[k]) --j;
    if (j == k && j > 0) --j;
    if (j < k && t[j] > 0 && t[k] > t[j] && e[j] > 0 && e[k] > 0) {
        double slope = std::log(e[k] / e[j]) / std::log(t[k] / t[j]);
        if (slope > -0.25) {
            reach = CurveReach::stalls;
            return t[k];
        }
    }
    reach = CurveReach::extrapolated;
    double r = e.back() / level;
    return t.back() * r * r;
}

} // namespace snell::app
