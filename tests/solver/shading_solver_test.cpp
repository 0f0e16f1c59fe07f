// The 2-D solver on shading-normal triangles against independent truth: exhaustive seeding refined with a
// Snell residual that does not use the half-vector form, on random configurations (method.md §4.5's set-up
// widened to four indices). Recall must be 100%, with no spurious roots and no NaN; the guaranteed oracle must
// find the same root sets as the heuristic.
#include "core/rng.h"
#include "solver/krawczyk.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>

namespace snell {

namespace {

struct Config {
    solver::SolverTriangle t;
    solver::TriangleQuery q;
};

/// A unit-size triangle in z = 0 with vertex normals tilted by tangential parts uniform in [−s, s], V at depth
/// 0.05–3, L at height 1–10, both offset sideways so the paths bend.
Config random_config(Rng& rng, double eta, double s_lo, double s_hi, double depth_lo, double depth_hi) {
    auto u = [&](double a, double b) { return a + (b - a) * rng.next_double(); };
    glm::dvec3 p0(u(-0.6, -0.3), u(-0.6, -0.3), 0), p1(u(0.3, 0.6), u(-0.5, -0.2), 0), p2(u(-0.2, 0.2), u(0.3, 0.6), 0);
    double s = u(s_lo, s_hi);
    glm::dvec3 n[3];
    for (auto& ni : n) ni = glm::normalize(glm::dvec3(u(-s, s), u(-s, s), 1.0));
    Config c;
    c.t = test::make_triangle(p0, p1, p2, &n[0], &n[1], &n[2]);
    // Aim the straight segment V–L near the triangle so most configurations hold a root: a target point with
    // barycentrics in [−0.2, 1.2], V below it within 35° of −z, L above it within 75° of +z.
    double a = u(-0.2, 1.0), b = u(-0.2, 1.2 - a);
    glm::dvec3 target = p0 + a * (p1 - p0) + b * (p2 - p0);
    auto dir = [&](double cos_min, double zsign) {
        double z = u(cos_min, 1.0), phi = u(0.0, 6.283185307179586), r = std::sqrt(1 - z * z);
        return glm::dvec3(r * std::cos(phi), r * std::sin(phi), zsign * z);
    };
    glm::dvec3 v = target + u(depth_lo, depth_hi) * dir(0.82, -1.0);
    glm::dvec3 l = target + u(1, 10) * dir(0.26, 1.0);
    c.q = test::make_query(v, l, eta, 2.0);
    return c;
}

struct Tally {
    int configs = 0, truth_roots = 0, found = 0, missed = 0, spurious = 0, nan = 0, multi = 0;
};

/// Runs the solver and compares with the exhaustive truth.
void compare(const Config& c, solver::Oracle oracle, Tally& tally, bool verbose = false) {
    std::vector<glm::dvec3> truth = test::exhaustive_roots(c.t, c.q, 12, 1e-7);
    solver::SolverOptions o;
    o.oracle = oracle;
    std::vector<solver::Root> roots;
    solver::SolverStats stats;
    solver::solve_triangle(c.t, c.q, o, roots, stats);
    ++tally.configs;
    tally.truth_roots += int(truth.size());
    if (truth.size() > 1) ++tally.multi;
    for (const auto& r : roots) {
        if (!std::isfinite(r.p.x + r.p.y + r.p.z)) ++tally.nan;
        // A returned root must satisfy the independent Snell check (it may be one the grid missed).
        bool matched = false;
        for (const auto& t : truth) matched |= glm::length(t - r.p) < 1e-6;
        if (!matched) {
            std::vector<glm::dvec3> local = test::exhaustive_roots(c.t, c.q, 64, 1e-7);
            bool verified = false;
            for (const auto& t : local) verified |= glm::length(t - r.p) < 1e-6;
            if (!verified) ++tally.spurious;
            else ++tally.found, ++tally.truth_roots;
        }
    }
    for (const auto& t : truth) {
        bool hit = false;
        for (const auto& r : roots) hit |= glm::length(t - r.p) < 1e-6;
        // Roots within 1e-9 of an edge may be owned by the neighbour: a lone triangle owns all its edges here.
        if (hit) ++tally.found;
        else {
            ++tally.missed;
            if (verbose || std::getenv("SNELL_SOLVER_VERBOSE")) {
                glm::dvec2 uv = solver::barycentrics(c.t, t);
                std::printf("missed root uv (%.9g %.9g) eta %g V (%g %g %g) L (%g %g %g) found %zu of %zu\n", uv.x, uv.y, c.q.eta,
                            c.q.v.x, c.q.v.y, c.q.v.z, c.q.l.x, c.q.l.y, c.q.l.z, roots.size(), truth.size());
                std::printf("  normals (%g %g %g) (%g %g %g) (%g %g %g) p0 (%g %g) p1 (%g %g) p2 (%g %g)\n", c.t.n0.x, c.t.n0.y,
                            c.t.n0.z, c.t.n1.x, c.t.n1.y, c.t.n1.z, c.t.n2.x, c.t.n2.y, c.t.n2.z, c.t.p0.x, c.t.p0.y,
                            c.t.p1.x, c.t.p1.y, c.t.p2.x, c.t.p2.y);
            }
        }
    }
}

} // namespace

TEST(ShadingSolver, JacobianMatchesCentralDifferences) {
    Rng rng(11, 0, 0);
    for (int i = 0; i < 2000; ++i) {
        Config c = random_config(rng, 1.5, 0.1, 1.0, 0.05, 3.0);
        glm::dvec2 uv(0.2 + 0.5 * rng.next_double(), 0.1 + 0.3 * rng.next_double());
        solver::Residual r = solver::evaluate_residual(c.t, c.q, uv);
        ASSERT_TRUE(r.valid);
        glm::dvec3 ju, jv;
        solver::residual_jacobian(c.t, c.q, r, ju, jv);
        const double h = 1e-6;
        glm::dvec3 fu = (solver::evaluate_residual(c.t, c.q, uv + glm::dvec2(h, 0)).f - solver::evaluate_residual(c.t, c.q, uv - glm::dvec2(h, 0)).f) / (2 * h);
        glm::dvec3 fv = (solver::evaluate_residual(c.t, c.q, uv + glm::dvec2(0, h)).f - solver::evaluate_residual(c.t, c.q, uv - glm::dvec2(0, h)).f) / (2 * h);
        // Central differences have O(h²) ≈ 1e-12 truncation and ~1e-10 rounding error relative to |J|.
        EXPECT_LT(glm::length(fu - ju), 1e-7 * (1 + glm::length(ju)));
        EXPECT_LT(glm::length(fv - jv), 1e-7 * (1 + glm::length(jv)));
    }
}

TEST(ShadingSolver, HeuristicOracleRecallOnRandomConfigurations) {
    // 4 indices × 6 000 configurations with strongly curved normals (tilts up to ~55°), plus mild normals and
    // receivers very close to the surface, the subsets of §4.5.
    Tally all;
    const double etas[] = {1.33, 1.5, 2.42, 1.0 / 1.33};
    for (double eta : etas) {
        Rng rng(uint32_t(eta * 1000), 1, 2);
        for (int i = 0; i < 4000; ++i) compare(random_config(rng, eta, 0.1, 1.0, 0.05, 3.0), solver::Oracle::heuristic, all);
        for (int i = 0; i < 1000; ++i) compare(random_config(rng, eta, 0.01, 0.15, 0.05, 3.0), solver::Oracle::heuristic, all);
        for (int i = 0; i < 1000; ++i) compare(random_config(rng, eta, 0.1, 1.0, 0.002, 0.05), solver::Oracle::heuristic, all);
    }
    std::printf("heuristic: %d configs, %d true roots (%d configs with several), found %d, missed %d, spurious %d, nan %d\n",
                all.configs, all.truth_roots, all.multi, all.found, all.missed, all.spurious, all.nan);
    EXPECT_GT(all.truth_roots, 3500);  // the generator's yield: ~17% of configurations hold a root
    EXPECT_EQ(all.missed, 0);
    EXPECT_EQ(all.spurious, 0);
    EXPECT_EQ(all.nan, 0);
}

TEST(ShadingSolver, GuaranteedOracleAgreesWithHeuristic) {
    Tally heuristic, guaranteed;
    for (double eta : {1.5, 1.0 / 1.33}) {
        Rng rng(uint32_t(eta * 777), 3, 4);
        for (int i = 0; i < 1500; ++i) {
            Config c = random_config(rng, eta, 0.1, 1.0, 0.05, 3.0);
            compare(c, solver::Oracle::heuristic, heuristic);
            compare(c, solver::Oracle::guaranteed, guaranteed);
        }
    }
    std::printf("guaranteed: found %d of %d, missed %d, spurious %d\n", guaranteed.found, guaranteed.truth_roots,
                guaranteed.missed, guaranteed.spurious);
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

} // namespace snell
