// Following roots along a receiver line and integrating their pieces (solver/root_curve.h): the quadrature rules
// on functions with known integrals (smooth, an edge jump, a fold's 1/√ end), a flat triangle whose piece ends at
// an edge found by a fine scan, and the integrating estimator along eye lines through a smooth sphere with folds
// against a fine brute-force integration of every root's contribution.
#include "core/rng.h"
#include "solver/connect.h"
#include "solver/root_curve.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

using solver::Connection;
using solver::HalfPiece;
using solver::PieceEnd;
using solver::ReceiverLine;

glm::dvec3 integrate(const std::vector<double>& t, const std::vector<double>& f, double t_end, PieceEnd end,
                     int stride = 1) {
    std::vector<glm::dvec3> v;
    for (double x : f) v.emplace_back(x);
    return solver::integrate_half_piece(t, v, t_end, end, stride);
}

/// The contribution the tests integrate: what the renderer's irradiance is made of (T/D), no visibility.
double weight(const Connection& c) { return c.transmittance / c.D; }

/// ∫ weight dt over the whole piece of `start` at t0 (both halves), and the piece's ends.
double piece_integral(const solver::BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t0,
                      const Connection& start, double& t_min, double& t_max, solver::SolverStats& stats,
                      int* vanished = nullptr) {
    double sum = 0;
    for (int direction : {-1, 1}) {
        HalfPiece half;
        solver::trace_half_piece(mesh, line, l, t0, start, direction, {}, {}, half, stats);
        std::vector<double> t, f;
        for (const solver::PieceNode& n : half.nodes) t.push_back(n.t), f.push_back(weight(n.c));
        std::vector<glm::dvec3> v;
        for (double x : f) v.emplace_back(x);
        sum += solver::integrate_half_piece_corrected(t, v, half.t_end, half.end).x;  // the renderer's rule
        (direction < 0 ? t_min : t_max) = half.t_end;
        if (vanished && half.end == PieceEnd::vanished) ++*vanished;
    }
    return sum;
}

}  // namespace

TEST(PieceQuadrature, SmoothToASegmentEnd) {
    // e^{−t} on [0, 1] with 33 nodes: the trapezoid error is h²/12·(f(1) − f(0))' ≈ 5e-5 relative.
    std::vector<double> t, f;
    for (int i = 0; i <= 32; ++i) t.push_back(i / 32.0), f.push_back(std::exp(-i / 32.0));
    EXPECT_NEAR(integrate(t, f, 1.0, PieceEnd::segment).x, 1.0 - std::exp(-1.0), 1e-4);
    // Every other node: four times the error, which is what the renderer's error estimate measures.
    double coarse = integrate(t, f, 1.0, PieceEnd::segment, 2).x;
    EXPECT_NEAR(coarse, 1.0 - std::exp(-1.0), 4e-4);
    EXPECT_GT(std::abs(coarse - (1.0 - std::exp(-1.0))), 1e-5);
    // Backwards (a half piece in −t) integrates |dt|.
    std::vector<double> tr(t.rbegin(), t.rend()), fr(f.rbegin(), f.rend());
    EXPECT_NEAR(integrate(tr, fr, 0.0, PieceEnd::segment).x, 1.0 - std::exp(-1.0), 1e-4);
}

TEST(PieceQuadrature, FittedPanelsAreExactForTransmittanceTimesLinear) {
    // (1 + t)·e^{−σt} on [0, 2] with two nodes, σ = (0.1, 1.5, 6) per channel: the fitted panel is exact (up to
    // rounding), where the plain trapezoid, the rule before, is off by 3% or more in every channel.
    const glm::dvec3 sigma(0.1, 1.5, 6.0);
    auto f = [&](double t) { return (1.0 + t) * glm::exp(-sigma * t); };
    // ∫₀² (1 + t) e^{−σt} dt = (1 − 3e^{−2σ})/σ + (1 − e^{−2σ})/σ².
    const glm::dvec3 e2 = glm::exp(-2.0 * sigma), exact = (1.0 - 3.0 * e2) / sigma + (1.0 - e2) / (sigma * sigma);
    const std::vector<double> t = {0.0, 2.0};
    const std::vector<glm::dvec3> v = {f(0.0), f(2.0)};
    const glm::dvec3 fitted = solver::integrate_half_piece(t, v, 2.0, PieceEnd::segment, 1, sigma);
    const glm::dvec3 plain = solver::integrate_half_piece(t, v, 2.0, PieceEnd::segment, 1);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(fitted[k] / exact[k], 1.0, 1e-12) << k;
        EXPECT_GT(std::abs(plain[k] / exact[k] - 1.0), 0.03) << k;
    }
    // Backwards, the same integral.
    const glm::dvec3 back =
        solver::integrate_half_piece({2.0, 0.0}, {f(2.0), f(0.0)}, 0.0, PieceEnd::segment, 1, sigma);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k] / exact[k], 1.0, 1e-12) << k;
    // An edge end holds the last value and lets it decay: 1·∫₀^0.5 e^{−σs} ds from a node at 0 to an edge at 0.5.
    const glm::dvec3 held = solver::integrate_half_piece({0.0}, {glm::dvec3(1.0)}, 0.5, PieceEnd::edge, 1, sigma);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(held[k], -std::expm1(-0.5 * sigma[k]) / sigma[k], 1e-12) << k;
}

TEST(PieceQuadrature, FittedWeightSeriesMeetsTheClosedForm) {
    // The series (|x| < 0.5) and (eˣ − 1 − x)/x² agree at the switch to 1e-10, and the weight is ½ at 0.
    for (double x : {-0.5, 0.5}) {
        EXPECT_NEAR(solver::fitted_panel_weight(std::nextafter(x, 0.0)), (std::expm1(x) - x) / (x * x), 1e-10) << x;
    }
    EXPECT_DOUBLE_EQ(solver::fitted_panel_weight(0.0), 0.5);
    EXPECT_TRUE(std::isfinite(solver::fitted_panel_weight(1e6)));  // clamped at 40
}

TEST(PieceQuadrature, EdgeEndHoldsTheLastValue) {
    // A constant 2 on nodes up to 0.5 and an edge at 0.6: exactly 1.2 (the contribution jumps to 0 at the edge).
    std::vector<double> t = {0.0, 0.25, 0.5}, f = {2.0, 2.0, 2.0};
    EXPECT_DOUBLE_EQ(integrate(t, f, 0.6, PieceEnd::edge).x, 1.2);
}

TEST(PieceQuadrature, FoldEndIsIntegratedInSqrtDistance) {
    // 1/√(1 − t) on [0, 1): ∫ = 2. Nodes approach the fold geometrically, as the halving does, down to 1e-5.
    std::vector<double> t, f;
    for (double d = 1.0; d > 1e-5; d *= 0.5) t.push_back(1.0 - d), f.push_back(1.0 / std::sqrt(d));
    const double t_end = 1.0;
    EXPECT_NEAR(integrate(t, f, t_end, PieceEnd::vanished).x, 2.0, 2e-3);
    // The plain trapezoid in t on the same nodes, held to the end, is what the substitution replaces: it is off by
    // several percent (this is the check that the rule above is the one doing the work).
    EXPECT_GT(std::abs(integrate(t, f, t_end, PieceEnd::edge).x - 2.0), 2e-2);
    // A smooth end treated as a fold still integrates: 1 on [0, 1] → 1 (g = 2u extrapolates to 0 at u = 0).
    std::vector<double> ones(t.size(), 1.0);
    EXPECT_NEAR(integrate(t, ones, t_end, PieceEnd::vanished).x, 1.0, 1e-3);
}

TEST(RootCurve, FlatTrianglePieceEndsAtTheEdgeFoundByAFineScan) {
    // One flat triangle of the plane z = 0 (corners ±2), V on a line 0.5 below it, the light above: the root
    // moves with V and leaves the triangle across an edge; a 20 000-point scan of point queries finds the same
    // interval, and the piece's integral matches the scan's midpoint sum.
    solver::SolverTriangle tri = test::make_triangle({-2, -2, 0}, {2, -2, 0}, {-2, 2, 0});
    solver::BoundaryMesh mesh = test::triangle_mesh({tri}, 1.5);
    const glm::dvec3 l(0.3, 0.2, 3.0);
    ReceiverLine line;
    line.origin = {-4.0, -1.5, -0.5}, line.dir = glm::normalize(glm::dvec3(1.0, 0.2, 0.0));
    line.t_lo = 0, line.t_hi = 8;
    auto roots_at = [&](double t) { return test::connect(mesh, line.at(t), l); };
    std::vector<Connection> anchor = roots_at(3.0);
    ASSERT_EQ(anchor.size(), 1u);
    solver::SolverStats stats;
    double t_min = 0, t_max = 0;
    double piece = piece_integral(mesh, line, l, 3.0, anchor[0], t_min, t_max, stats);
    const int n = 20000;
    const double h = (line.t_hi - line.t_lo) / n;
    double scan = 0, first = -1, last = -1;
    for (int i = 0; i < n; ++i) {
        double t = line.t_lo + (i + 0.5) * h;
        std::vector<Connection> c = roots_at(t);
        if (c.empty()) continue;
        if (first < 0) first = t;
        last = t;
        scan += h * weight(c[0]);
    }
    ASSERT_GT(first, line.t_lo + 0.1);  // the interval ends inside the line at both ends: two edges
    ASSERT_LT(last, line.t_hi - 0.1);
    EXPECT_EQ(stats.piece_ends[uint32_t(PieceEnd::edge)], 2u);
    // The ends to the scan's resolution (h = 4e-4) plus the linear interpolation's O(step²).
    EXPECT_NEAR(t_min, first, 2 * h);
    EXPECT_NEAR(t_max, last, 2 * h);
    // The integral: the scan's own error is about h·(the value at the ends) ≈ 1e-4 relative; 1e-3 allows both.
    EXPECT_NEAR(piece / scan, 1.0, 1e-3) << "piece " << piece << " scan " << scan;
}

TEST(RootCurve, IntegratingEstimatorMatchesBruteForceThroughFolds) {
    // A smooth glass sphere (η = 1.5, 1 280 triangles, radius 1) lit from 4 radii away focuses light into a caustic
    // inside it: eye lines across its back half meet folds, where two roots are born together and the irradiance
    // diverges like |t − t_f|^(−1/2). The estimator averaged over 400 stratified anchors (each root's piece
    // integral over the anchor's probability of landing on the piece) must match a 40 000-point midpoint sum of
    // every root's T/D along the line; the folds make the sum's own error about √(h/L) of the singular part.
    Scene scene = test::geodesic_sphere_scene(8, 1.5, true);
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(0.0, 0.0, 4.0);
    Rng rng(7, 0, 2026);
    int lines_with_folds = 0;
    for (int attempt = 0; attempt < 40 && lines_with_folds < 2; ++attempt) {
        ReceiverLine line;
        // Lines through the back half of the sphere (z < 0), where the refracted light converges.
        // Coordinates drawn z, y, x: GCC's order of the constructor's arguments when these lines were chosen (C++
        // leaves it unspecified, and clang's x, y, z drew other lines from the same seed).
        glm::dvec3 a, b;
        for (glm::dvec3* e : {&a, &b}) {
            e->z = -0.3 - 0.5 * rng.next_double();
            e->y = 2 * rng.next_double() - 1;
            e->x = 2 * rng.next_double() - 1;
        }
        a *= 0.8 / std::max(1.0, glm::length(a)), b *= 0.8 / std::max(1.0, glm::length(b));
        line.origin = a, line.dir = glm::normalize(b - a), line.t_lo = 0, line.t_hi = glm::length(b - a);
        if (line.t_hi < 0.3) continue;
        const double len = line.t_hi;
        const int anchors = 400;
        double estimate = 0;
        int vanished = 0;
        solver::SolverStats stats;
        for (int k = 0; k < anchors; ++k) {
            double t0 = (k + rng.next_double()) / anchors * len;
            for (const Connection& c : test::connect(mesh, line.at(t0), l)) {
                double t_min = t0, t_max = t0;
                double piece = piece_integral(mesh, line, l, t0, c, t_min, t_max, stats, &vanished);
                double mass = (t_max - t_min) / len;  // uniform anchors: P(landing on the piece)
                estimate += mass > 0 ? piece / mass / anchors : weight(c) * len / anchors;
            }
        }
        if (vanished < 20) continue;  // no fold on this line worth the test
        const int n = 40000;
        const double h = len / n;
        double brute = 0;
        for (int i = 0; i < n; ++i)
            for (const Connection& c : test::connect(mesh, line.at((i + 0.5) * h), l)) brute += h * weight(c);
        std::printf(
            "line %d: %d vanished ends of %llu half pieces, %llu crossings; estimate %.6g brute force %.6g (ratio %.4f)\n",
            attempt, vanished, (unsigned long long)stats.pieces_traced, (unsigned long long)stats.piece_crossings,
            estimate, brute, estimate / brute);
        EXPECT_EQ(stats.piece_ends[uint32_t(PieceEnd::budget)], 0u);
        EXPECT_GT(stats.piece_crossings, 0u);  // the pieces go on across the sphere's edges
        // 2%: the brute force's fold error (~0.5%), the estimator's remaining noise over 400 anchors (which pieces
        // they land on, ~0.5%) and the trapezoids' convexity error at the default step (~1%, see --stats).
        EXPECT_NEAR(estimate / brute, 1.0, 0.02);
        ++lines_with_folds;
    }
    EXPECT_EQ(lines_with_folds, 2) << "no eye line met enough folds: the test lost its power";
}

TEST(RootCurve, FoldPartnerIsTheOtherRootBornAtTheFold) {
    // The smooth sphere's eye lines through its caustic (as above). At every vanished half piece of a root found at
    // an anchor, find_fold_partner must return a root of the receiver at its t (a connection the full solver finds
    // there too), of the opposite branch, whose own half piece towards the fold vanishes at the same fold: the
    // piece the integrate estimator chains to.
    Scene scene = test::geodesic_sphere_scene(8, 1.5, true);
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(0.0, 0.0, 4.0);
    Rng rng(11, 0, 2026);
    int folds = 0, partners = 0;
    for (int attempt = 0; attempt < 40 && folds < 60; ++attempt) {
        ReceiverLine line;
        glm::dvec3 a, b;
        for (glm::dvec3* e : {&a, &b}) {
            const double z = -0.3 - 0.5 * rng.next_double(), y = 2 * rng.next_double() - 1,
                         x = 2 * rng.next_double() - 1;
            *e = glm::dvec3(x, y, z);
        }
        a *= 0.8 / std::max(1.0, glm::length(a)), b *= 0.8 / std::max(1.0, glm::length(b));
        line.origin = a, line.dir = glm::normalize(b - a), line.t_lo = 0, line.t_hi = glm::length(b - a);
        if (line.t_hi < 0.3) continue;
        solver::SolverStats stats;
        for (int k = 0; k < 16; ++k) {
            const double t0 = (k + rng.next_double()) / 16 * line.t_hi;
            for (const Connection& c : test::connect(mesh, line.at(t0), l)) {
                const int sign = solver::branch_sign(mesh, c, line.at(t0), l);
                if (sign == 0) continue;
                for (int direction : {-1, 1}) {
                    HalfPiece half;
                    solver::trace_half_piece(mesh, line, l, t0, c, direction, {}, {}, half, stats);
                    if (half.end != PieceEnd::vanished || half.nodes.size() < 3) continue;
                    ++folds;
                    double t_p = 0;
                    Connection partner;
                    if (!solver::find_fold_partner(mesh, line, l, half, sign, {}, t_p, partner, stats)) continue;
                    ++partners;
                    EXPECT_EQ(solver::branch_sign(mesh, partner, line.at(t_p), l), -sign);
                    // A root the solver finds there: 1e-6 of the sphere's radius is ~10⁴ f64 ulps, far below the
                    // distance between the two roots at the partner's σ (they meet only at the fold).
                    double nearest = 1e300;
                    for (const Connection& d : test::connect(mesh, line.at(t_p), l))
                        nearest = std::min(nearest, glm::length(d.p - partner.p));
                    EXPECT_LT(nearest, 1e-6);
                    EXPECT_GT(glm::length(partner.p - half.nodes.front().c.p), 0.0);
                    // Its half towards the fold ends there: the fold's t is found to the trace's vanish resolution
                    // (a step that halves below it), 1e-3 of the line's length being far looser than that.
                    HalfPiece back;
                    solver::trace_half_piece(mesh, line, l, t_p, partner, direction, {}, {}, back, stats);
                    EXPECT_EQ(back.end, PieceEnd::vanished);
                    EXPECT_NEAR(back.t_end, half.t_end, 1e-3 * line.t_hi);
                }
            }
        }
    }
    std::printf("%d fold ends, %d partners found\n", folds, partners);
    EXPECT_GE(folds, 20) << "the lines met too few folds: the test lost its power";
    // Measured 12 partners at 66 vanished ends. At most of the others Gauss–Newton diverged from the quadratic's
    // seed (the end is not a fold of the σ-quadratic kind: the root leaves through an acceptance test) or fell back
    // into the node's own root; 10 keeps the checks above from passing on nothing.
    EXPECT_GE(partners, 10);
}

TEST(RootCurve, DISABLED_FoldChainIsTheSameFromEachOfItsPieces) {
    // KNOWN TO FAIL (disabled; docs/volume_estimator.md "Fold chains"): the integrating estimator credits a chain with
    // P(an anchor lands on its t-hull), unbiased only if the chain traced from any of its pieces is the same chain.
    // Eye lines through the bumpy sphere (its bumps make cusps, where chains of several pieces form) under the
    // committed scene's light: every chain of two or more pieces found from an anchor is traced again from the middle
    // node of each of its other pieces, with nothing found before, and should have the same pieces. Measured
    // 2026-12-24: 29 of 52 re-entries find a different chain (mostly one piece: the partner search needs three nodes
    // of a half and a cusp's middle branch is often shorter than the trace's resolution), and the chains bias the
    // bumpy sphere's image mean by +0.12% against the estimator without them. Enable it to work on that.
    const solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::bumpy_sphere_scene(1.5), 0);
    const glm::dvec3 l(157.0, -2.585, 90.35);
    Rng rng(23, 0, 2026);
    int chains = 0, entries = 0, mismatches = 0;
    struct Ends {
        double t_min, t_max;
        int sign;
    };
    auto trace = [&](const ReceiverLine& line, double t, const Connection& c, int sign, std::vector<Ends>& pieces,
                     std::vector<solver::TracedPiece>& found, solver::SolverStats& stats) {
        found.clear(), pieces.clear();
        HalfPiece half;
        const solver::FoldChain chain = solver::trace_fold_chain(
            mesh, line, l, t, c, sign, {}, {}, true, found, half,
            [](const HalfPiece&) { return solver::HalfIntegral{}; }, stats);
        for (const solver::TracedPiece& x : found) pieces.push_back({x.t_min, x.t_max, x.sign});
        return chain;
    };
    for (int attempt = 0; attempt < 400 && chains < 40; ++attempt) {
        // A chord of the ball inside the bumps (radius 9.33 at their lowest).
        glm::dvec3 e[2];
        for (glm::dvec3& x : e) {
            glm::dvec3 u(2 * rng.next_double() - 1, 2 * rng.next_double() - 1, 2 * rng.next_double() - 1);
            x = 9.0 * u / std::max(1.0, glm::length(u));
        }
        ReceiverLine line;
        line.origin = e[0], line.dir = glm::normalize(e[1] - e[0]), line.t_lo = 0, line.t_hi = glm::length(e[1] - e[0]);
        if (line.t_hi < 4.0) continue;
        solver::SolverStats stats;
        std::vector<solver::TracedPiece> found, found2;
        std::vector<Ends> pieces, again;
        for (int k = 0; k < 8; ++k) {
            const double t0 = (k + rng.next_double()) / 8 * line.t_hi;
            for (const Connection& c : test::connect(mesh, line.at(t0), l)) {
                const int sign = solver::branch_sign(mesh, c, line.at(t0), l);
                if (sign == 0) continue;
                const solver::FoldChain first = trace(line, t0, c, sign, pieces, found, stats);
                if (first.pieces < 2) continue;
                ++chains;
                const std::vector<solver::TracedPiece> entry_pieces = found;
                for (size_t j = 1; j < entry_pieces.size(); ++j) {
                    const solver::PieceNode& mid = entry_pieces[j].nodes[entry_pieces[j].nodes.size() / 2];
                    const solver::FoldChain other =
                        trace(line, mid.t, mid.c, entry_pieces[j].sign, again, found2, stats);
                    ++entries;
                    // The ends are found to the trace's resolution (vanished ends bracketed to 1e-5 of the line, from
                    // nodes that differ with the entry point): 1e-3 of the line is far looser.
                    const double tol = 1e-3 * line.t_hi;
                    bool same = other.pieces == first.pieces && std::abs(other.t_min - first.t_min) < tol &&
                                std::abs(other.t_max - first.t_max) < tol;
                    for (const Ends& a : pieces) {
                        bool matched = false;
                        for (const Ends& b : again)
                            matched = matched || (a.sign == b.sign && std::abs(a.t_min - b.t_min) < tol &&
                                                  std::abs(a.t_max - b.t_max) < tol);
                        same = same && matched;
                    }
                    mismatches += !same;
                }
            }
        }
    }
    std::printf("%d chains of two or more pieces, traced again from %d other entries: %d differ\n", chains, entries,
                mismatches);
    EXPECT_GE(chains, 20) << "the lines met too few chains: the test lost its power";
    EXPECT_EQ(mismatches, 0);
}

}  // namespace snell
