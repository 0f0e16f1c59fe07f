// Reading an error-against-time curve: the time at which it reaches an error level, measured or extrapolated.
#pragma once

#include <vector>

namespace snell::app {

enum class CurveReach {
    measured,      ///< a measured point is at or below the level (log–log interpolation between two points)
    extrapolated,  ///< beyond the last point, with the Monte Carlo rate error ∝ time^(−1/2)
    stalls,  ///< not reached, and the curve's tail falls slower than time^(−0.15): bias, not noise (e.g. `naive`)
    empty,   ///< no points
};

/// Time at which the error curve (seconds increasing) first reaches `level`. For `stalls` and `empty` the return
/// value is the last measured time (a lower bound of the time to the level) or 0.
double time_to_error(const std::vector<double>& seconds, const std::vector<double>& errors, double level,
                     CurveReach& reach);

}  // namespace snell::app
