// Henyey–Greenstein: normalisation, direction convention, and a χ² test of the sampler against the pdf.
#include "core/phase.h"
#include "core/rng.h"

#include <gtest/gtest.h>
#include <vector>

namespace snell {

TEST(Phase, IsNormalisedOverTheSphere) {
    for (double g : {-0.7, -0.2, 0.0, 0.3, 0.9}) {
        // ∫ p dω = 2π ∫_{-1}^{1} p(μ) dμ, midpoint rule with 200k intervals (error ≪ 1e-6 for |g| ≤ 0.9).
        const int n = 200000;
        double sum = 0;
        for (int i = 0; i < n; ++i) sum += hg_phase(-1.0 + (i + 0.5) * 2.0 / n, g);
        EXPECT_NEAR(2 * k_pi * sum * 2.0 / n, 1.0, 1e-6) << "g = " << g;
    }
}

TEST(Phase, PositiveGIsForwardScattering) {
    // Propagation-direction convention: cos θ = 1 means light keeps going, which g > 0 favours.
    EXPECT_GT(hg_phase(1.0, 0.5), hg_phase(-1.0, 0.5));
    EXPECT_LT(hg_phase(1.0, -0.5), hg_phase(-1.0, -0.5));
    EXPECT_NEAR(hg_phase(0.3, 0.0), k_inv_4pi, 1e-15);
}

TEST(Phase, SamplerMatchesPdfChiSquare) {
    // χ² over 20 equal bins in μ = cos θ; expected counts from the closed-form HG CDF
    // P(μ ≤ x) = (1 − g²)/(2g)·[(1 + g² − 2gx)^(−1/2) − (1 + g)^(−1)].
    for (double g : {-0.6, 0.0, 0.3, 0.8}) {
        const int bins = 20, samples = 200000;
        std::vector<int> count(bins, 0);
        Rng rng(7, 0, 99);
        for (int i = 0; i < samples; ++i) {
            double mu = hg_sample_cos(rng.next_double(), g);
            count[std::min(bins - 1, int((mu + 1.0) * 0.5 * bins))]++;
        }
        auto cdf = [&](double x) {
            if (std::abs(g) < 1e-3) return 0.5 * (x + 1.0);
            return (1 - g * g) / (2 * g) * (1.0 / std::sqrt(1 + g * g - 2 * g * x) - 1.0 / (1 + g));
        };
        double chi2 = 0;
        for (int b = 0; b < bins; ++b) {
            double e = samples * (cdf(-1.0 + 2.0 * (b + 1) / bins) - cdf(-1.0 + 2.0 * b / bins));
            chi2 += (count[b] - e) * (count[b] - e) / e;
        }
        // Critical value of χ² with 19 degrees of freedom at significance 0.01.
        EXPECT_LT(chi2, 36.191) << "g = " << g;
    }
}

TEST(Phase, SampledDirectionsFollowTheIncomingDirection) {
    Rng rng(3, 4, 5);
    glm::dvec3 w_in = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    double mean_cos = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        double u2 = rng.next_double(), u1 = rng.next_double();  // GCC's argument order, made explicit for clang
        mean_cos += glm::dot(hg_sample(w_in, 0.6, u1, u2), w_in);
    }
    // The mean cosine of HG is g; the standard error of the mean is below 0.003 here.
    EXPECT_NEAR(mean_cos / n, 0.6, 0.01);
}

}  // namespace snell
