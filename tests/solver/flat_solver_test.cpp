// The 1-D bracketed Newton of flat triangles (method.md §3) against the closed-form quartic on 100 000 random
// configurations over four indices, with W09's "2 to 4 iterations".
#include "core/rng.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

/// Roots in [0, d] of the squared constraint (η² − 1)x²(d − x)² + η²h_L²x² − h_V²(d − x)² = 0 (§3.5), found by
/// sign changes on a fine grid then bisection: independent of Newton.
std::vector<double> quartic_roots(double eta, double h_v, double h_l, double d) {
    auto q = [&](double x) { return (eta * eta - 1) * x * x * (d - x) * (d - x) + eta * eta * h_l * h_l * x * x - h_v * h_v * (d - x) * (d - x); };
    std::vector<double> out;
    const int n = 1000;  // roots of the quartic in [0, d] are separated far more than d/1000 here
    for (int i = 0; i < n; ++i) {
        double a = d * i / n, b = d * (i + 1) / n;
        if ((q(a) < 0) == (q(b) < 0)) continue;
        for (int k = 0; k < 200; ++k) {
            double m = 0.5 * (a + b);
            if ((q(a) < 0) == (q(m) < 0)) a = m;
            else b = m;
        }
        out.push_back(0.5 * (a + b));
    }
    return out;
}

} // namespace

TEST(FlatSolver, MatchesTheClosedFormQuarticOnRandomConfigurations) {
    const double etas[] = {1.33, 1.5, 2.42, 1.0 / 1.33};
    Rng rng(2024, 0, 1);
    int total = 0, iterations_max = 0;
    std::vector<int> iteration_counts;
    for (double eta : etas)
        for (int i = 0; i < 25000; ++i) {
            // §3.4's ranges: h_V in [0.01, 3], h_L in [0.01, 10], d in [0, 10].
            double h_v = 0.01 + 2.99 * rng.next_double(), h_l = 0.01 + 9.99 * rng.next_double(), d = 10 * rng.next_double();
            glm::dvec3 v(0, 0, -h_v), l(d, 0, h_l);
            // A huge triangle in z = 0 so the root is always inside.
            solver::SolverTriangle t = test::make_triangle({-100, -100, 0}, {100, -100, 0}, {0, 100, 0});
            solver::TriangleQuery q = test::make_query(v, l, eta, 10.0);
            glm::dvec3 p;
            uint32_t it = 0;
            ASSERT_TRUE(solver::solve_flat_plane(t, q, p, it));
            ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
            EXPECT_NEAR(p.z, 0.0, 1e-12);
            EXPECT_NEAR(p.y, 0.0, 1e-12);
            if (d < 1e-8) continue;
            // Of the quartic's roots in [0, d] exactly one satisfies f = 0 (the others come from squaring).
            std::vector<double> roots = quartic_roots(eta, h_v, h_l, d);
            double best = 1e300;
            for (double x : roots) best = std::min(best, std::abs(x - p.x));
            EXPECT_LT(best, 1e-9 * std::max(1.0, d)) << "eta " << eta << " h_v " << h_v << " h_l " << h_l << " d " << d;
            // Snell: η sin θ_V = sin θ_L.
            double sin_v = p.x / std::hypot(p.x, h_v), sin_l = (d - p.x) / std::hypot(d - p.x, h_l);
            EXPECT_NEAR(eta * sin_v, sin_l, 1e-11);
            iteration_counts.push_back(int(it));
            iterations_max = std::max(iterations_max, int(it));
            ++total;
        }
    std::sort(iteration_counts.begin(), iteration_counts.end());
    // §3.4 measured a median of 4 and a maximum of 12 at |f| < 1e-12; the cap K_1D = 16 must never be hit.
    EXPECT_LE(iteration_counts[iteration_counts.size() / 2], 5);
    EXPECT_LT(iterations_max, solver::tol::newton_1d_iterations);
    EXPECT_GT(total, 99000);
}

TEST(FlatSolver, RootIsUniqueOnThePlaneAndOutsideRootsAreRejected) {
    solver::SolverTriangle small = test::make_triangle({5, 5, 0}, {6, 5, 0}, {5, 6, 0});
    solver::SolverTriangle big = test::make_triangle({-100, -100, 0}, {100, -100, 0}, {0, 100, 0});
    solver::TriangleQuery q = test::make_query({0, 0, -1}, {1, 0, 3}, 1.5, 10.0);
    std::vector<solver::Root> roots;
    solver::SolverStats stats;
    solver::SolverOptions o;
    solver::solve_triangle(small, q, o, roots, stats);
    EXPECT_TRUE(roots.empty());
    solver::solve_triangle(big, q, o, roots, stats);
    ASSERT_EQ(roots.size(), 1u);
}

TEST(FlatSolver, NormalIncidenceGivesTheFoot) {
    solver::SolverTriangle t = test::make_triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0});
    solver::TriangleQuery q = test::make_query({0.1, 0.2, -0.5}, {0.1, 0.2, 2.0}, 1.5);
    glm::dvec3 p;
    uint32_t it;
    ASSERT_TRUE(solver::solve_flat_plane(t, q, p, it));
    EXPECT_NEAR(glm::length(p - glm::dvec3(0.1, 0.2, 0)), 0.0, 1e-12);
}

} // namespace snell
