// The 2-D solver on shading-normal triangles against independent truth: exhaustive seeding refined with a
// Snell residual that does not use the half-vector form, on random configurations (method.md §4.5's set-up
// widened to four indices). Recall must be 100%, roots paired one-to-one (a duplicate never cancels a miss), with
// no spurious roots and no NaN; the guaranteed oracle must find the same root sets as the heuristic.
#include "core/rng.h"
#include "solver/krawczyk.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

namespace snell {

namespace {

using Config = test::ShadingConfig;

/// The generator of test::random_shading_config: a unit-size triangle in z = 0 with vertex normals tilted by
/// tangential parts uniform in [−s, s], V at depth depth_lo–depth_hi, L at height 1–10, both offset sideways.
Config random_config(Rng& rng, double eta, double s_lo, double s_hi, double depth_lo, double depth_hi) {
    return test::random_shading_config(rng, eta, s_lo, s_hi, depth_lo, depth_hi);
}

/// Runs the solver with `oracle` and pairs its roots one-to-one with the exhaustive truth (test::tally_recall).
void compare(const Config& c, solver::Oracle oracle, test::RecallTally& tally) {
    test::tally_recall(c.t, c.q, {oracle}, &tally);
}

}  // namespace

TEST(ShadingSolver, JacobianMatchesCentralDifferences) {
    Rng rng(11, 0, 0);
    for (int i = 0; i < 2000; ++i) {
        Config c = random_config(rng, 1.5, 0.1, 1.0, 0.05, 3.0);
        double v = 0.1 + 0.3 * rng.next_double(),
               u = 0.2 + 0.5 * rng.next_double();  // GCC's order (see mesh_query_test)
        glm::dvec2 uv(u, v);
        solver::Residual r = solver::evaluate_residual(c.t, c.q, uv);
        ASSERT_TRUE(r.valid);
        glm::dvec3 ju, jv;
        solver::residual_jacobian(c.t, c.q, r, ju, jv);
        const double h = 1e-6;
        glm::dvec3 fu = (solver::evaluate_residual(c.t, c.q, uv + glm::dvec2(h, 0)).f -
                         solver::evaluate_residual(c.t, c.q, uv - glm::dvec2(h, 0)).f) /
                        (2 * h);
        glm::dvec3 fv = (solver::evaluate_residual(c.t, c.q, uv + glm::dvec2(0, h)).f -
                         solver::evaluate_residual(c.t, c.q, uv - glm::dvec2(0, h)).f) /
                        (2 * h);
        // Central differences have O(h²) ≈ 1e-12 truncation and ~1e-10 rounding error relative to |J|.
        EXPECT_LT(glm::length(fu - ju), 1e-7 * (1 + glm::length(ju)));
        EXPECT_LT(glm::length(fv - jv), 1e-7 * (1 + glm::length(jv)));
    }
}

TEST(ShadingSolver, HeuristicOracleRecallOnRandomConfigurations) {
    // 4 indices × 6 000 configurations with strongly curved normals (tilts up to ~55°), plus mild normals and
    // receivers very close to the surface, the subsets of §4.5.
    test::RecallTally all;
    const double etas[] = {1.33, 1.5, 2.42, 1.0 / 1.33};
    for (double eta : etas) {
        Rng rng(uint32_t(eta * 1000), 1, 2);
        for (int i = 0; i < 4000; ++i)
            compare(random_config(rng, eta, 0.1, 1.0, 0.05, 3.0), solver::Oracle::heuristic, all);
        for (int i = 0; i < 1000; ++i)
            compare(random_config(rng, eta, 0.01, 0.15, 0.05, 3.0), solver::Oracle::heuristic, all);
        for (int i = 0; i < 1000; ++i)
            compare(random_config(rng, eta, 0.1, 1.0, 0.002, 0.05), solver::Oracle::heuristic, all);
    }
    std::printf("heuristic: %d configs, %d true roots (%d configs with several), found %d, missed %d, spurious %d "
                "(%d duplicates), nan %d\n",
                all.configs, all.truth_roots, all.multi, all.found, all.missed, all.spurious, all.duplicates, all.nan);
    EXPECT_GT(all.truth_roots, 3500);  // the generator's yield: ~17% of configurations hold a root
    // Configurations with two roots or more (folds) are rare in this generator (10 of 24 000 with this seed), but
    // they must be there: a recall measured on single roots only says nothing about folds. The constructed fold
    // pairs of recall_truth_test.cpp are the dense set.
    EXPECT_GE(all.multi, 8);
    EXPECT_EQ(all.missed, 0);
    EXPECT_EQ(all.spurious, 0);
    EXPECT_EQ(all.nan, 0);
}

TEST(ShadingSolver, GuaranteedOracleAgreesWithHeuristic) {
    test::RecallTally tallies[2];
    test::RecallTally &heuristic = tallies[0], &guaranteed = tallies[1];
    for (double eta : {1.5, 1.0 / 1.33}) {
        Rng rng(uint32_t(eta * 777), 3, 4);
        for (int i = 0; i < 1500; ++i) {
            Config c = random_config(rng, eta, 0.1, 1.0, 0.05, 3.0);
            test::tally_recall(c.t, c.q, {solver::Oracle::heuristic, solver::Oracle::guaranteed}, tallies);
        }
    }
    std::printf("guaranteed: found %d of %d (%d configurations with several), missed %d, spurious %d\n",
                guaranteed.found, guaranteed.truth_roots, guaranteed.multi, guaranteed.missed, guaranteed.spurious);
    EXPECT_EQ(guaranteed.missed, 0);
    EXPECT_EQ(guaranteed.spurious, 0);
    EXPECT_EQ(heuristic.missed, 0);
    EXPECT_EQ(heuristic.found, guaranteed.found);
}

TEST(ShadingSolver, KrawczykCertifiesAnIsolatedRootAndExcludesEmptyBoxes) {
    glm::dvec3 n0 = glm::normalize(glm::dvec3(0.2, 0, 1)), n1 = glm::normalize(glm::dvec3(-0.1, 0.1, 1)),
               n2 = glm::normalize(glm::dvec3(0, -0.2, 1));
    solver::SolverTriangle t = test::make_triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, &n0, &n1, &n2);
    solver::TriangleQuery q = test::make_query({0.1, 0.0, -1.0}, {0.5, 0.3, 4.0}, 1.5);
    std::vector<glm::dvec3> truth = test::exhaustive_roots(t, q, 16, 1e-9);
    ASSERT_EQ(truth.size(), 1u);
    glm::dvec2 uv = solver::barycentrics(t, truth[0]);
    using solver::Interval;
    EXPECT_EQ(solver::krawczyk_test(t, q, Interval(uv.x - 0.01, uv.x + 0.01), Interval(uv.y - 0.01, uv.y + 0.01)),
              solver::KrawczykVerdict::unique_root);
    double far_u = uv.x > 0.5 ? 0.05 : 0.9;
    EXPECT_EQ(solver::krawczyk_test(t, q, Interval(far_u - 0.02, far_u + 0.02), Interval(0.02, 0.06)),
              solver::KrawczykVerdict::no_root);
}

TEST(ShadingSolver, CoplanarityInvariantHoldsAtRoots) {
    // §4.8: every root satisfies Ñ·((P − V) × (L − V)) = 0.
    Rng rng(5, 6, 7);
    int checked = 0;
    for (int i = 0; i < 3000; ++i) {
        Config c = random_config(rng, 1.5, 0.1, 1.0, 0.05, 3.0);
        std::vector<solver::Root> roots;
        solver::SolverStats stats;
        solver::solve_triangle(c.t, c.q, {}, roots, stats);
        for (const auto& r : roots) {
            glm::dvec3 nt = (1 - r.uv.x - r.uv.y) * c.t.n0 + r.uv.x * c.t.n1 + r.uv.y * c.t.n2;
            double cval = glm::dot(nt, glm::cross(r.p - c.q.v, c.q.l - c.q.v));
            EXPECT_LE(std::abs(cval), 1e-9 * glm::length(nt) * glm::length(r.p - c.q.v) * glm::length(c.q.l - c.q.v));
            ++checked;
        }
    }
    EXPECT_GT(checked, 300);
}

}  // namespace snell
