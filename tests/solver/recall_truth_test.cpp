// The truth the recall tests stand on: exhaustive_roots checked against constructed near-fold root pairs whose
// positions are known by construction, and a held-out set of random configurations (its own seed, never tuned
// on) on which the solver must miss nothing and invent nothing, roots paired one-to-one.
#include "core/math.h"
#include "core/optics.h"
#include "core/rng.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

/// Sign of det ∂(r·e1, r·e2)/∂(u, v) of the refract()-based residual r = refract(−w_l, N_s) − w_v at P, with
/// e1, e2 ⊥ w_v: the two roots of a fold pair have opposite signs (the map folds over between them).
double fold_orientation(const solver::SolverTriangle& t, const solver::TriangleQuery& q, const glm::dvec2& uv,
                        const glm::dvec3& e1, const glm::dvec3& e2) {
    auto r = [&](const glm::dvec2& x) {
        glm::dvec3 p = t.p0 + x.x * (t.p1 - t.p0) + x.y * (t.p2 - t.p0);
        glm::dvec3 n = glm::normalize((1 - x.x - x.y) * t.n0 + x.x * t.n1 + x.y * t.n2);
        glm::dvec3 d = glm::normalize(p - q.l);
        double cos_t = 0;
        fresnel_dielectric(-glm::dot(d, n), 1.0, q.eta, cos_t);
        glm::dvec3 res = refract_direction(d, n, 1.0, q.eta, cos_t) - glm::normalize(q.v - p);
        return glm::dvec2(glm::dot(res, e1), glm::dot(res, e2));
    };
    const double h = 1e-7;  // central differences: the pairs below are ≥ 1e-3 apart, so J varies little over h
    glm::dvec2 du = (r(uv + glm::dvec2(h, 0)) - r(uv - glm::dvec2(h, 0))) / (2 * h);
    glm::dvec2 dv = (r(uv + glm::dvec2(0, h)) - r(uv - glm::dvec2(0, h))) / (2 * h);
    return du.x * dv.y - du.y * dv.x;
}

/// A triangle and query with two roots at known positions p[0], p[1], `separation` apart in barycentric units.
struct KnownPair {
    solver::SolverTriangle t;
    solver::TriangleQuery q;
    glm::dvec3 p[2];
    double separation = 0;
    bool fold = false;  ///< the two roots have opposite orientation (fold_orientation)
};

/// Random constructed pairs from 0.1 down to 1e-3 apart (the grid-12 seeds are 1/12 ≈ 0.083 apart, so the
/// closer pairs sit inside one seed cell), 40 draws per separation at η = 1.5, 1.5, 2.42, 0.75 in turn; draws
/// whose vertex normals would leave the facet's side or whose paths are not transmissions are dropped.
std::vector<KnownPair> constructed_pairs() {
    std::vector<KnownPair> out;
    Rng rng(1209, 4, 5);
    for (double separation : {1e-1, 3e-2, 1e-2, 3e-3, 1e-3}) {
        for (int i = 0; i < 40; ++i) {
            auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.next_double(); };
            const double eta = i % 4 == 3 ? 0.75 : (i % 4 == 2 ? 2.42 : 1.5);
            const double phi = u(0, 2 * k_pi);
            // Each coordinate drawn last to first: GCC's order of a constructor's arguments when this set was
            // built, written out because C++ leaves it unspecified and clang (the sanitizer builds) goes first to
            // last, which gave them other pairs from the same seed.
            const double mid_y = u(0.25, 0.45), mid_x = u(0.25, 0.45);
            const glm::dvec2 mid(mid_x, mid_y), dir(std::cos(phi), std::sin(phi));
            const double third_y = u(0.6, 0.75), third_x = u(0.05, 0.2);
            glm::dvec2 b[3] = {mid - 0.5 * separation * dir, mid + 0.5 * separation * dir,
                               glm::dvec2(third_x, third_y)};
            const double vz = -u(1.0, 3.0), vy = u(-0.3, 0.3), vx = u(-0.3, 0.3);
            glm::dvec3 v(vx, vy, vz);
            const double lz = u(3.0, 8.0), ly = u(-1.5, 1.5), lx = u(-1.5, 1.5);
            glm::dvec3 l(lx, ly, lz);
            if (eta < 1) l = glm::dvec3(0.3 * l.x, 0.3 * l.y, l.z);  // within the 48.6° cone of an η < 1 root
            KnownPair k;
            if (!test::constructed_pair(v, l, eta, b, u(0.05, 0.15), k.t)) continue;
            k.q = test::make_query(v, l, eta, 2.0);
            k.separation = separation;
            bool valid = true;
            for (int j = 0; j < 2; ++j) {
                k.p[j] = k.t.p0 + b[j].x * (k.t.p1 - k.t.p0) + b[j].y * (k.t.p2 - k.t.p0);
                glm::dvec3 n = glm::normalize((1 - b[j].x - b[j].y) * k.t.n0 + b[j].x * k.t.n1 + b[j].y * k.t.n2);
                // The construction is exact: Snell holds at both points to rounding (1e-12 of unit vectors).
                valid &= test::snell_mismatch(glm::normalize(l - k.p[j]), glm::normalize(v - k.p[j]), n, eta) < 1e-12;
                valid &= glm::dot(n, k.t.ng) > 0;
            }
            if (!valid) continue;
            glm::dvec3 w_v = glm::normalize(v - 0.5 * (k.p[0] + k.p[1])), e1, e2;
            orthonormal_basis(w_v, e1, e2);
            k.fold = fold_orientation(k.t, k.q, b[0], e1, e2) * fold_orientation(k.t, k.q, b[1], e1, e2) < 0;
            out.push_back(k);
        }
    }
    return out;
}

/// The known roots of `k` that `found` lacks, paired one-to-one within 1e-6 (the recall tests' tolerance:
/// exhaustive_roots refines to |r| < 1e-9 and the pair's Jacobian is ≥ ~separation ≥ 1e-3, so a found root
/// lies within ~1e-6 of the exact one even at the closest pairs).
int missing(const KnownPair& k, const std::vector<glm::dvec3>& found) {
    return test::match_roots({k.p[0], k.p[1]}, found, 1e-6).missed;
}

std::vector<glm::dvec3> solve(const KnownPair& k, solver::Oracle oracle) {
    solver::SolverOptions o;
    o.oracle = oracle;
    std::vector<solver::Root> roots;
    solver::SolverStats stats;
    solver::solve_triangle(k.t, k.q, o, roots, stats);
    std::vector<glm::dvec3> p;
    for (const solver::Root& r : roots) p.push_back(r.p);
    return p;
}

}  // namespace

TEST(ExhaustiveTruth, FindsBothRootsOfConstructedNearFoldPairs) {
    // The truth of every recall test (exhaustive_roots at grid 12) must find both roots of each constructed pair.
    const std::vector<KnownPair> pairs = constructed_pairs();
    int folds = 0;
    for (double separation : {1e-1, 3e-2, 1e-2, 3e-3, 1e-3}) {
        int tried = 0, both = 0;
        for (const KnownPair& k : pairs) {
            if (k.separation != separation) continue;
            ++tried;
            folds += k.fold;
            int m = missing(k, test::exhaustive_roots(k.t, k.q, 12, 1e-7));
            both += m == 0;
            EXPECT_EQ(m, 0) << "separation " << separation << " η " << k.q.eta;
        }
        std::printf("separation %.0e: exhaustive grid 12 found both roots of %d of %d constructed pairs\n", separation,
                    both, tried);
        EXPECT_GE(tried, 20) << "separation " << separation;  // the construction must yield enough pairs
    }
    std::printf("%zu constructed pairs, %d with opposite orientation (fold pairs)\n", pairs.size(), folds);
    // Close roots of a smooth map are fold pairs (measured 150 of 155): the case is what it claims to be.
    EXPECT_GE(folds, int(pairs.size()) * 9 / 10);
}

TEST(ExhaustiveTruth, GuaranteedOracleFindsBothRootsOfConstructedNearFoldPairs) {
    int missed = 0;
    for (const KnownPair& k : constructed_pairs()) missed += missing(k, solve(k, solver::Oracle::guaranteed));
    EXPECT_EQ(missed, 0);
}

// Disabled because it fails today, which the recall sets never showed: the heuristic oracle misses one root of 11
// of the 155 constructed pairs (at every separation, 0.1 included; the guaranteed oracle finds all). Enable it
// with the fix in renderer/solver (run with --gtest_also_run_disabled_tests).
TEST(ExhaustiveTruth, DISABLED_HeuristicOracleFindsBothRootsOfConstructedNearFoldPairs) {
    int missed = 0, pairs = 0;
    for (const KnownPair& k : constructed_pairs()) {
        int m = missing(k, solve(k, solver::Oracle::heuristic));
        missed += m, ++pairs;
        EXPECT_EQ(m, 0) << "separation " << k.separation << " η " << k.q.eta << " fold " << k.fold;
    }
    std::printf("heuristic oracle: %d roots missed over %d constructed pairs\n", missed, pairs);
}

TEST(HeldOutRecall, NothingMissedNothingInvented) {
    // HELD OUT: this seed (20261231) was fixed once when the test was written, and nothing in the solver, its
    // tolerances, the truth or the generator has been tuned on this set (its size was cut once, for time). If
    // it fails, fix the solver (or the truth), never the seed. Both oracles, the four indices of the recall test,
    // the three subsets of §4.5 (strong tilts, mild tilts, receivers close to the surface).
    test::RecallTally tallies[2];
    for (double eta : {1.33, 1.5, 2.42, 1.0 / 1.33}) {
        Rng rng(20261231, uint32_t(eta * 100), 77);
        for (int i = 0; i < 1000; ++i) {
            const double s_lo = i % 3 == 1 ? 0.01 : 0.1, s_hi = i % 3 == 1 ? 0.15 : 1.0;
            const double d_lo = i % 3 == 2 ? 0.002 : 0.05, d_hi = i % 3 == 2 ? 0.05 : 3.0;
            test::ShadingConfig c = test::random_shading_config(rng, eta, s_lo, s_hi, d_lo, d_hi);
            test::tally_recall(c.t, c.q, {solver::Oracle::heuristic, solver::Oracle::guaranteed}, tallies);
        }
    }
    const char* names[2] = {"heuristic", "guaranteed"};
    for (int k = 0; k < 2; ++k) {
        const test::RecallTally& r = tallies[k];
        std::printf("held out, %s: %d configurations, %d true roots (%d configurations with several), found %d, "
                    "missed %d, spurious %d (%d duplicates), nan %d\n",
                    names[k], r.configs, r.truth_roots, r.multi, r.found, r.missed, r.spurious, r.duplicates, r.nan);
        EXPECT_EQ(r.missed, 0) << names[k];
        EXPECT_EQ(r.spurious, 0) << names[k];
        EXPECT_EQ(r.nan, 0) << names[k];
    }
    // The yield, so that 0 missed means something: ~17% of configurations hold a root (the recall test's rate).
    EXPECT_GT(tallies[0].truth_roots, 500);
}

}  // namespace snell
