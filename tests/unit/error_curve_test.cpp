// The benchmark's reading of error-against-time curves: interpolation, t^(-1/2) extrapolation, and the refusal to
// extrapolate a biased curve whose error has stopped falling.
#include "app/bench/error_curve.h"

#include <cmath>
#include <gtest/gtest.h>

using snell::app::CurveReach;
using snell::app::time_to_error;

namespace {

// An unbiased Monte Carlo curve: error = c / sqrt(t) at t = 1, 2, 4, ... 2^(n-1).
void mc_curve(double c, int n, std::vector<double>& t, std::vector<double>& e) {
    for (int i = 0; i < n; ++i) t.push_back(std::ldexp(1.0, i)), e.push_back(c / std::sqrt(t.back()));
}

}  // namespace

TEST(ErrorCurve, InterpolatesBetweenMeasuredPoints) {
    std::vector<double> t, e;
    mc_curve(1.0, 8, t, e);  // error 1 at t = 1, 0.0884 at t = 128
    CurveReach reach;
    // error = t^(-1/2) reaches 0.25 at t = 16 exactly; log-log interpolation is exact on a power law.
    EXPECT_NEAR(time_to_error(t, e, 0.25, reach), 16.0, 1e-9);
    EXPECT_EQ(reach, CurveReach::measured);
    EXPECT_NEAR(time_to_error(t, e, 0.2, reach), 25.0, 1e-9);
    EXPECT_EQ(reach, CurveReach::measured);
}

TEST(ErrorCurve, ExtrapolatesAnUnbiasedCurveAtTheMonteCarloRate) {
    std::vector<double> t, e;
    mc_curve(1.0, 8, t, e);
    CurveReach reach;
    EXPECT_NEAR(time_to_error(t, e, 0.01, reach), 1e4, 1e-6);
    EXPECT_EQ(reach, CurveReach::extrapolated);
    // A noisy but unbiased tail (the last point 10% high: slope ≈ -0.43 over the last 4x of time) is still
    // extrapolated.
    e.back() *= 1.1;
    time_to_error(t, e, 0.01, reach);
    EXPECT_EQ(reach, CurveReach::extrapolated);
}

TEST(ErrorCurve, ABiasedCurveStallsInsteadOfBeingExtrapolated) {
    // `naive` on a refractive scene: the error falls at first, then sits on its bias (2.0).
    std::vector<double> t, e;
    for (int i = 0; i < 8; ++i) {
        t.push_back(std::ldexp(1.0, i));
        e.push_back(std::sqrt(4.0 + 1.0 / t.back()));
    }
    CurveReach reach;
    double r = time_to_error(t, e, 0.05, reach);
    EXPECT_EQ(reach, CurveReach::stalls);
    EXPECT_EQ(r, t.back());  // a lower bound: the last measured time
}

TEST(ErrorCurve, EmptyOrMismatchedCurvesSayEmpty) {
    CurveReach reach;
    EXPECT_EQ(time_to_error({}, {}, 0.05, reach), 0.0);
    EXPECT_EQ(reach, CurveReach::empty);
    EXPECT_EQ(time_to_error({1.0, 2.0}, {0.5}, 0.05, reach), 0.0);
    EXPECT_EQ(reach, CurveReach::empty);
}

TEST(ErrorCurve, AFirstPointAlreadyBelowTheLevelIsAnUpperBound) {
    CurveReach reach;
    EXPECT_EQ(time_to_error({0.5, 1.0}, {0.01, 0.007}, 0.05, reach), 0.5);
    EXPECT_EQ(reach, CurveReach::measured);
}

TEST(ErrorCurve, AShortFinalStepWithLittleProgressDoesNotMakeAnUnbiasedCurveStall) {
    // A time-limited curve ends with a point only 1.33x after the last power of two, barely lower (amber, 64²):
    // measured over the last 4x of time the curve still falls like noise.
    std::vector<double> t, e;
    mc_curve(1.0, 10, t, e);
    t.push_back(1.33 * t.back());
    e.push_back(0.97 * e.back());
    CurveReach reach;
    time_to_error(t, e, 0.01, reach);
    EXPECT_EQ(reach, CurveReach::extrapolated);
}
