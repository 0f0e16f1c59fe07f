// The 1-D bracketed Newton of flat triangles (method.md §3) against the closed-form quartic on 100 000 random
// configurations over four indices, with W09's "2 to 4 iterations"; and in the grazing domain (L 1e-3 above
// the plane, up to 100 away), where Newton alone reaches its cap short of the root, every returned root
// converged.
#include "core/rng.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <vector>

namespace snell {

namespace {

/// Roots in [0, d] of the squared constraint (η² − 1)x²(d − x)² + η²h_L²x² − h_V²(d − x)² = 0 (§3.5), found by
/// sign changes on a fine grid then bisection: independent of Newton.
std::vector<double> quartic_roots(double eta, double h_v, double h_l, double d) {
    auto q = [&](double x) {
        return (eta * eta - 1) * x * x * (d - x) * (d - x) + eta * eta * h_l * h_l * x * x -
               h_v * h_v * (d - x) * (d - x);
    };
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

/// How far a root returned by solve_flat_plane is from converged, in units of what converged allows (< 1
/// passes): the 1-D constraint f(x) = η sin θ_V − sin θ_L at the returned point against τ_1D plus the change
/// of f over 16 rounding units of max(scale, |P|). Where f' is steep (η < 1 with L grazing: f' ~ 1/h_L at
/// x ~ 100) no double x reaches |f| < τ_1D, so the root can only be asked to lie within rounding of x and P:
/// the solver stops once its step or bracket is 1e-15·scale (4.5 units), P = V's foot + x·dir rounds at |P|,
/// and x is recovered here from P with a few more roundings; 16 units cover the sum. (The measured worst, 0.98,
/// is a root that stopped with |f| just under τ_1D, where the rounding term is negligible.)
double flat_convergence(const solver::SolverTriangle& t, const solver::TriangleQuery& q, const glm::dvec3& p) {
    glm::dvec3 v = solver::effective_receiver(t, q.v, q.eps_len);
    double h_v = -glm::dot(v - t.p0, t.ng), h_l = glm::dot(q.l - t.p0, t.ng);
    glm::dvec3 v_foot = v + h_v * t.ng, l_foot = q.l - h_l * t.ng;
    double d = glm::length(l_foot - v_foot);
    const double ulp = std::numeric_limits<double>::epsilon() * std::max({d, h_v, h_l, glm::length(p)});
    if (d < q.eps_len) return glm::length(p - v_foot) / (16 * ulp);  // normal incidence: P is V's foot
    glm::dvec3 dir = (l_foot - v_foot) / d;
    double x = glm::dot(p - v_foot, dir), w = d - x;
    double a = x * x + h_v * h_v, b = w * w + h_l * h_l;
    double f = q.eta * x / std::sqrt(a) - w / std::sqrt(b);
    double fp = q.eta * h_v * h_v / (a * std::sqrt(a)) + h_l * h_l / (b * std::sqrt(b));
    return std::abs(f) / (solver::tol::newton_1d + fp * 16 * ulp);
}

}  // namespace

TEST(FlatSolver, MatchesTheClosedFormQuarticOnRandomConfigurations) {
    const double etas[] = {1.33, 1.5, 2.42, 1.0 / 1.33};
    Rng rng(2024, 0, 1);
    int total = 0, iterations_max = 0;
    std::vector<int> iteration_counts;
    for (double eta : etas)
        for (int i = 0; i < 25000; ++i) {
            // §3.4's ranges: h_V in [0.01, 3], h_L in [0.01, 10], d in [0, 10].
            double h_v = 0.01 + 2.99 * rng.next_double(), h_l = 0.01 + 9.99 * rng.next_double(),
                   d = 10 * rng.next_double();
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

TEST(FlatSolver, EveryReturnedRootConvergesInTheGrazingDomain) {
    // The domain where the parity test found the f64 solver returning after K_1D unconverged: L 1e-3 above
    // the plane (h_L log-uniform in [5e-4, 2e-3]) and up to 100 away (d log-uniform in [1e-2, 100]), V 0.01–3
    // deep, and η on both sides of 1. Half the solves start from a random warm seed on the segment
    // (root_curve.cpp passes the previous receiver's root, which may lie anywhere).
    const double etas[] = {1.5, 1.33, 2.42, 1.0 / 1.33, 0.9};
    // The plane z = 0 (the flat solve uses P0 and N_g only; roots outside the triangle are still its plane's).
    // A unit triangle at the origin, so that P -> barycentrics -> P for the 3-D residual below is exact to a few
    // ulps of |P| (a 2000-wide triangle lost ~1e-11 there, which the 3-D check then blamed on the solver).
    solver::SolverTriangle t = test::make_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    Rng rng(1212, 0, 1);
    auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, rng.next_double()); };
    int solved = 0, beyond_cap = 0;
    uint32_t max_iterations = 0;
    double worst = 0, worst_3d = 0;
    for (double eta : etas)
        for (int i = 0; i < 4000; ++i) {
            double h_v = log_uniform(0.01, 3.0), h_l = log_uniform(5e-4, 2e-3), d = log_uniform(1e-2, 100.0);
            double phi = 2 * 3.14159265358979 * rng.next_double();
            double fy = rng.next_double() - 0.5, fx = rng.next_double() - 0.5;  // GCC's order (see mesh_query_test)
            glm::dvec3 foot(fx, fy, 0);
            glm::dvec3 dir(std::cos(phi), std::sin(phi), 0);
            glm::dvec3 v = foot - glm::dvec3(0, 0, h_v), l = foot + d * dir + glm::dvec3(0, 0, h_l);
            solver::TriangleQuery q = test::make_query(v, l, eta, 10.0);
            glm::dvec3 seed = foot + rng.next_double() * d * dir;
            glm::dvec3 p;
            uint32_t it = 0;
            // L and V lie on their sides of the plane: the root exists, so the solve must return it.
            ASSERT_TRUE(solver::solve_flat_plane(t, q, p, it, i % 2 ? &seed : nullptr))
                << "eta " << eta << " h_v " << h_v << " h_l " << h_l << " d " << d;
            ++solved;
            beyond_cap += it > uint32_t(solver::tol::newton_1d_iterations);
            max_iterations = std::max(max_iterations, it);
            double c = flat_convergence(t, q, p);
            worst = std::max(worst, c);
            EXPECT_LT(c, 1.0) << "unconverged root: eta " << eta << " h_v " << h_v << " h_l " << h_l << " d " << d
                              << " iterations " << it;
            // The same root through the 3-D residual |H + σN| that every accepted shading-normal root meets
            // (residual_tolerance: τ_F, or its rounding floor where L is this close to the plane).
            solver::Residual r = solver::evaluate_residual(t, q, solver::barycentrics(t, p));
            ASSERT_TRUE(r.valid);
            double c3 = glm::length(r.f) / solver::residual_tolerance(q, r);
            worst_3d = std::max(worst_3d, c3);
            EXPECT_LT(c3, 1.0) << "eta " << eta << " h_v " << h_v << " h_l " << h_l << " d " << d;
        }
    std::printf("  %d grazing solves, %d past K_1D = %d Newton steps, max iterations %u; worst 1-D "
                "residual %.3g and 3-D residual %.3g of their bounds\n",
                solved, beyond_cap, solver::tol::newton_1d_iterations, max_iterations, worst, worst_3d);
    // The domain must exercise what it guards: solves that Newton alone leaves unconverged at K_1D.
    EXPECT_GT(beyond_cap, 0);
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

}  // namespace snell
