// The curve search (solver/curve_search.h) on eye lines through a smooth glass sphere's caustic: φ vanishes at the
// point solver's roots, every seed it returns is a root the solver finds too, and the estimator that credits the
// pieces traced from its seeds with probability 1 and the rest by the anchors' Horvitz–Thompson weight matches a
// fine brute-force integration along the line. Beside it the whole-piece quadrature rule the search's pieces use.
#include "core/rng.h"
#include "scene/gltf_loader.h"
#include "solver/connect.h"
#include "solver/curve_search.h"
#include "solver/root_curve.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <cstdio>
#include <tuple>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

using solver::Connection;
using solver::PieceEnd;
using solver::ReceiverLine;

/// The contribution integrated along the lines: T/D, what the renderer's irradiance is made of (no visibility).
double weight(const Connection& c) { return c.transmittance / c.D; }

/// Eye lines through the back half of a sphere of radius `radius` (z < 0), where the light from (0, 0, 4·radius)
/// converges into a caustic; at least 0.3·radius long.
std::vector<ReceiverLine> caustic_lines(uint32_t seed, int count, double radius = 1.0) {
    Rng rng(seed, 0, 2026);
    std::vector<ReceiverLine> lines;
    while (int(lines.size()) < count) {
        glm::dvec3 a, b;
        for (glm::dvec3* e : {&a, &b}) {
            const double z = -0.3 - 0.5 * rng.next_double(), y = 2 * rng.next_double() - 1,
                         x = 2 * rng.next_double() - 1;
            *e = glm::dvec3(x, y, z);
        }
        a *= 0.8 * radius / std::max(1.0, glm::length(a)), b *= 0.8 * radius / std::max(1.0, glm::length(b));
        ReceiverLine line;
        line.origin = a, line.dir = glm::normalize(b - a), line.t_lo = 0, line.t_hi = glm::length(b - a);
        if (line.t_hi >= 0.3 * radius) lines.push_back(line);
    }
    return lines;
}

/// Both halves of the piece of `root` at t, traced at the curve search's resolution, integrated by the whole-piece
/// rule; the piece itself in `piece`.
double traced_piece(const solver::BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, double t,
                    const Connection& root, solver::TracedPiece& piece, solver::SolverStats& stats) {
    solver::TraceOptions to;
    to.vanish_resolution = solver::k_curve_search_vanish_resolution;
    solver::HalfPiece down, up;
    solver::trace_half_piece(mesh, line, l, t, root, -1, {}, to, down, stats);
    solver::trace_half_piece(mesh, line, l, t, root, 1, {}, to, up, stats);
    piece = {};
    piece.t_min = down.t_end, piece.t_max = up.t_end;
    piece.sign = solver::branch_sign(mesh, root, line.at(t), l);
    piece.nodes.assign(down.nodes.rbegin(), down.nodes.rend());
    piece.nodes.insert(piece.nodes.end(), up.nodes.begin() + 1, up.nodes.end());
    std::vector<double> ts;
    std::vector<glm::dvec3> vs;
    for (const solver::PieceNode& n : piece.nodes) ts.push_back(n.t), vs.emplace_back(weight(n.c));
    return solver::integrate_piece_corrected(ts, vs, down.t_end, down.end, up.t_end, up.end).x;
}

}  // namespace

TEST(CurveSearch, LineResidualVanishesAtTheSolversRoots) {
    // φ(u, v) = (P − O)·(w_V × d) is zero exactly where the light refracted at P meets the line: at every root the
    // point solver finds for a receiver on it, with the meeting point at that receiver (t) and P in front of it
    // (s = |V − P|). 1e-9 on the unit sphere: the solver's roots are converged to ~1e-12 in the residual.
    Scene scene = test::geodesic_sphere_scene(8, 1.5, true);
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(0.0, 0.0, 4.0);
    int roots = 0;
    for (const ReceiverLine& line : caustic_lines(3, 16))
        for (int k = 0; k < 8; ++k) {
            const double t = (k + 0.5) / 8 * line.t_hi;
            for (const Connection& c : test::connect(mesh, line.at(t), l)) {
                const solver::LineResidual r =
                    solver::line_residual(mesh.triangles[c.triangle], mesh.eta, line, l, c.uv);
                ASSERT_TRUE(r.valid);
                EXPECT_NEAR(r.phi, 0.0, 1e-9);
                EXPECT_NEAR(r.t, t, 1e-7);
                EXPECT_NEAR(r.s, c.d_v, 1e-7);
                ++roots;
            }
        }
    EXPECT_GT(roots, 64) << "the lines met too few roots: the test lost its power";
}

TEST(CurveSearch, SeedsAreRootsTheSolverFinds) {
    // Every seed is a root: completed (polished and accepted at its receiver), the point solver at that receiver
    // finds it too. Nearly every seed completes (measured: all of them); a seed that does not is only lost work.
    Scene scene = test::geodesic_sphere_scene(8, 1.5, true);
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(0.0, 0.0, 4.0);
    size_t seeds = 0, completed = 0;
    for (const ReceiverLine& line : caustic_lines(5, 8)) {
        solver::SolverStats stats;
        std::vector<solver::CurveSeed> found;
        solver::find_curve_seeds(mesh, line, l, found, stats);
        EXPECT_EQ(stats.curve_seeds, found.size());
        for (const solver::CurveSeed& seed : found) {
            ++seeds;
            EXPECT_GT(seed.t, line.t_lo);
            EXPECT_LT(seed.t, line.t_hi);
            Connection root;
            if (!solver::complete_curve_seed(mesh, line, l, {}, seed, root, stats)) continue;
            ++completed;
            EXPECT_EQ(solver::branch_sign(mesh, root, line.at(seed.t), l), seed.sign);
            double nearest = 1e300;
            for (const Connection& c : test::connect(mesh, line.at(seed.t), l))
                nearest = std::min(nearest, glm::length(c.p - root.p));
            EXPECT_LT(nearest, 1e-6);
        }
    }
    std::printf("%zu seeds, %zu completed\n", seeds, completed);
    EXPECT_GT(seeds, 100u) << "the search found too few seeds: the test lost its power";
    EXPECT_GE(double(completed), 0.95 * double(seeds));
}

namespace {

/// Along one eye line, the renderer's estimator with the search: the pieces traced from the search's seeds (and
/// their fold partners) credited once (`searched`, solver::trace_curve_pieces as the renderer calls it), then `anchors`
/// stratified anchors whose roots lie on none of them, each credited by its piece's integral over the expected number
/// of anchors landing on it (uniform anchors, unbiased without sharing pieces between anchors: `rest`); and an n-point
/// midpoint sum of every root's T/D
/// (`brute`), refined where the roots change.
struct LineEstimate {
    double searched = 0, rest = 0, brute = 0;
    size_t seeds = 0, searched_pieces = 0, anchor_roots = 0, refined = 0;
    solver::SolverStats stats;
};

LineEstimate estimate_line(const solver::BoundaryMesh& mesh, const ReceiverLine& line, const glm::dvec3& l, int anchors,
                           int n, Rng& rng, double target_change = solver::TraceOptions{}.target_change) {
    LineEstimate e;
    const double len = line.t_hi - line.t_lo, slack = 10 * solver::k_curve_search_vanish_resolution * len;
    std::vector<solver::CurveSeed> seeds;
    solver::find_curve_seeds(mesh, line, l, seeds, e.stats);
    e.seeds = seeds.size();
    std::vector<solver::TracedPiece> found;
    solver::TraceOptions to;
    to.vanish_resolution = solver::k_curve_search_vanish_resolution;
    to.target_change = target_change;
    e.searched =
        solver::trace_curve_pieces(
            mesh, line, l, {}, to, seeds, slack,
            [](const solver::PieceNode& node) { return glm::dvec3(weight(node.c)); }, glm::dvec3(0.0), found, e.stats)
            .value.x;
    e.searched_pieces = found.size();
    for (int k = 0; k < anchors; ++k) {
        const double t0 = line.t_lo + (k + rng.next_double()) / anchors * len;
        for (const Connection& c : test::connect(mesh, line.at(t0), l)) {
            const int sign = solver::branch_sign(mesh, c, line.at(t0), l);
            bool known = false;
            for (const solver::TracedPiece& x : found) known = known || solver::on_piece(mesh, x, t0, c, sign, slack);
            if (known) continue;
            solver::TracedPiece piece;
            const double value = traced_piece(mesh, line, l, t0, c, piece, e.stats);
            const double mass = (piece.t_max - piece.t_min) / len;
            e.rest += mass > 0 ? value / mass / anchors : weight(c) * len / anchors;
            ++e.anchor_roots;
        }
    }
    const double h = len / n;
    // Midpoints, but a cell where the number of roots changes next to it (a fold or an edge inside it) is summed
    // over 256 sub-cells: a midpoint next to a fold's |t − t_f|^(−1/2) weighs the whole cell with it (one cell of the
    // cusp line, 4·10⁻⁵ from a fold, put +4% on the line's sum).
    std::vector<double> cell(n);
    std::vector<size_t> roots(n);
    auto sum_at = [&](double t) {
        double v = 0;
        const std::vector<Connection> cs = test::connect(mesh, line.at(t), l);
        for (const Connection& c : cs) v += weight(c);
        return std::make_pair(v, cs.size());
    };
    for (int i = 0; i < n; ++i) std::tie(cell[i], roots[i]) = sum_at(line.t_lo + (i + 0.5) * h);
    for (int i = 0; i < n; ++i) {
        const bool change = (i > 0 && roots[i - 1] != roots[i]) || (i + 1 < n && roots[i + 1] != roots[i]);
        if (!change) {
            e.brute += h * cell[i];
            continue;
        }
        for (int j = 0; j < 256; ++j) e.brute += h / 256 * sum_at(line.t_lo + (i + (j + 0.5) / 256) * h).first;
        ++e.refined;
    }
    return e;
}

}  // namespace

TEST(CurveSearch, EstimatorWithTheSearchMatchesBruteForceThroughFolds) {
    // The estimator of estimate_line on eye lines through a smooth sphere's caustic, against 40 000-point brute force
    // refined at folds (as RootCurve.IntegratingEstimatorMatchesBruteForceThroughFolds checks the estimator without
    // the search), at the default step. The
    // search must carry most of it: that is what removes the anchors' noise.
    Scene scene = test::geodesic_sphere_scene(8, 1.5, true);
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(0.0, 0.0, 4.0);
    Rng rng(17, 0, 2026);
    int checked = 0;
    for (const ReceiverLine& line : caustic_lines(7, 12)) {
        if (checked == 3) break;
        const LineEstimate e = estimate_line(mesh, line, l, 400, 40000, rng);
        if (e.brute <= 0) continue;
        std::printf(
            "line: %zu seeds, %zu searched pieces carrying %.1f%%, %zu anchor roots off them; estimate/brute %.4f\n",
            e.seeds, e.searched_pieces, 100 * e.searched / e.brute, e.anchor_roots, (e.searched + e.rest) / e.brute);
        EXPECT_EQ(e.stats.piece_ends[uint32_t(PieceEnd::budget)], 0u);
        // 2%: the brute force's fold error (~0.5%), the anchors' share of noise and the trapezoids' convexity error.
        EXPECT_NEAR((e.searched + e.rest) / e.brute, 1.0, 0.02);
        EXPECT_GT(e.searched, 0.8 * e.brute) << "the search found too little of the line's light";
        ++checked;
    }
    EXPECT_EQ(checked, 3) << "too few lines carried light: the test lost its power";
}

TEST(CurveSearch, EstimatorWithTheSearchMatchesBruteForceOnTheBumpySphere) {
    // The committed bumpy sphere (9 680 shading-normal triangles), its light, and eye lines across it, among them
    // the one whose cusp (four pieces within 6·10⁻⁴ of t, two of them in one triangle) made a 1 000× spike without the
    // search: the same estimator against 20 000-point brute force (refined at folds).
    const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/bumpy_sphere.glb");
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(157, -2.585, 90.35);
    ASSERT_NEAR(glm::length(glm::dvec3(scene.lights[0].position) - l), 0.0, 1e-3) << "the scene's light moved";
    std::vector<ReceiverLine> lines;
    ReceiverLine cusp;
    cusp.origin = glm::dvec3(-4.94365813, -8.93689473, -0.293913503);
    cusp.dir = glm::normalize(glm::dvec3(0.119782617, 0.978676503, -0.166866496));
    cusp.t_lo = 0.000351, cusp.t_hi = 18.7298;
    lines.push_back(cusp);
    for (const ReceiverLine& line : caustic_lines(13, 3, 9.0)) lines.push_back(line);
    Rng rng(19, 0, 2026);
    for (const ReceiverLine& line : lines) {
        // At a fifth of the default step: on one of these lines the default's trapezoids leave the piece 3% low
        // (0.9705; 1.0027 at 0.02, 0.9999 at 0.005), the step error docs/volume_estimator.md measures per half
        // piece (−7% … +4%) and on the image (+0.1%). This test is of the search, not of the step.
        const LineEstimate e = estimate_line(mesh, line, l, 200, 20000, rng, 0.02);
        std::printf(
            "line: %zu seeds, %zu searched pieces carrying %.1f%%, %zu anchor roots off them; estimate/brute %.4f "
            "(searched %.6g, anchors %.6g, brute %.6g)\n",
            e.seeds, e.searched_pieces, 100 * e.searched / std::max(1e-300, e.brute), e.anchor_roots,
            (e.searched + e.rest) / std::max(1e-300, e.brute), e.searched, e.rest, e.brute);
        ASSERT_GT(e.brute, 0.0);
        EXPECT_EQ(e.stats.piece_ends[uint32_t(PieceEnd::budget)], 0u);
        EXPECT_NEAR((e.searched + e.rest) / e.brute, 1.0, 0.02);
        EXPECT_GT(e.searched, 0.8 * e.brute) << "the search found too little of the line's light";
    }
}

TEST(CurveSearch, FindsThePiecesBornAtKinksAndNextToOtherPieces) {
    // Three eye segments of the committed bumpy sphere that carried its largest spikes with the search (48², 64 spp,
    // seeds 3 and 4: one sample 4–5 against a pixel of 0.2–0.3), each through a short piece the search missed, so that
    // an anchor landing on it credited it with 1/P of 300–8 000. The fixes each line checks (root_curve.cpp):
    // (1) a seed on an edge traced its piece one node long (the first step located in the neighbour, where the other
    // branch lies); (2) a bubble was merged with the piece of its branch beyond the short piece that joins them
    // (same_piece took overlapping t-ranges for one piece); (3) a piece born at a kink of the normals at an edge, with
    // the other root's piece in the neighbour, had no partner (find_fold_partner's quadratic in σ is for smooth folds).
    // Every root the point solver finds at the spike's anchor must lie on a searched piece.
    const Scene scene = load_scene(std::string(SNELL_SOURCE_DIR) + "/assets/bumpy_sphere.glb");
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(157, -2.585, 90.35);
    struct Case {
        glm::dvec3 origin, dir;
        double t_hi, t;
    };
    const Case cases[] = {
        {{-2.1705650785731381, -9.8648980550447618, -1.4629734102441989},
         {0.060866410806281385, 0.99312213031322294, -0.10001856986423566},
         19.658228263388043,
         2.7353163},  // (1), (2)
        {{-4.8098332708958065, -9.0075322773308759, -0.74186868881642487},
         {0.11750353843406543, 0.98279995615219862, -0.14246811798683459},
         18.752088889608746,
         4.0250233},  // (3)
        {{-7.193763421734185, -3.3445425025255151, -6.1175448829054249},
         {0.38371332348533738, 0.91284034230738609, 0.1395943939990841},
         13.877876624594098,
         9.17169114},  // (3)
    };
    for (const Case& k : cases) {
        ReceiverLine line;
        line.origin = k.origin, line.dir = glm::normalize(k.dir), line.t_lo = 0.00035060929262017618,
        line.t_hi = k.t_hi;
        solver::SolverStats stats;
        std::vector<solver::CurveSeed> seeds;
        solver::find_curve_seeds(mesh, line, l, seeds, stats);
        solver::TraceOptions to;
        to.vanish_resolution = solver::k_curve_search_vanish_resolution;
        const double slack = 10 * to.vanish_resolution * (line.t_hi - line.t_lo);
        std::vector<solver::TracedPiece> found;
        solver::trace_curve_pieces(
            mesh, line, l, {}, to, seeds, slack,
            [](const solver::PieceNode& node) { return glm::dvec3(weight(node.c)); }, glm::dvec3(0.0), found, stats);
        const std::vector<Connection> roots = test::connect(mesh, line.at(k.t), l);
        ASSERT_GE(roots.size(), 2u) << "the line no longer passes through the pieces it was chosen for";
        for (const Connection& c : roots) {
            const int sign = solver::branch_sign(mesh, c, line.at(k.t), l);
            bool known = false;
            for (const solver::TracedPiece& x : found) known = known || solver::on_piece(mesh, x, k.t, c, sign, slack);
            EXPECT_TRUE(known) << "the root on triangle " << c.triangle << " (branch " << sign << ") at t = " << k.t
                               << " is on no searched piece: an anchor there would credit it by 1/P";
        }
    }
}

TEST(CurveSearch, APieceTracedFromTwoOfItsRootsIsTheSamePiece) {
    // same_piece must join the two traces of one piece (entered at different roots), and keep apart a piece of the
    // other branch or one elsewhere on the mesh over the same t-range (the copy moved by more than its tolerance),
    // as the renderer relies on it to credit each piece once.
    Scene scene = test::geodesic_sphere_scene(8, 1.5, true);
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(scene, 0);
    const glm::dvec3 l(0.0, 0.0, 4.0);
    int same = 0;
    for (const ReceiverLine& line : caustic_lines(9, 16)) {
        const double slack = 10 * solver::k_curve_search_vanish_resolution * line.t_hi;
        solver::SolverStats stats;
        for (int k = 0; k < 8; ++k) {
            const double t0 = (k + 0.5) / 8 * line.t_hi;
            for (const Connection& c : test::connect(mesh, line.at(t0), l)) {
                solver::TracedPiece x, y;
                traced_piece(mesh, line, l, t0, c, x, stats);
                if (x.nodes.size() < 5 || x.sign == 0) continue;
                const solver::PieceNode& mid = x.nodes[x.nodes.size() / 2];
                if (mid.t == t0) continue;
                traced_piece(mesh, line, l, mid.t, mid.c, y, stats);
                EXPECT_TRUE(solver::same_piece(mesh, x, y, slack));
                ++same;
                solver::TracedPiece other = y, elsewhere = y;
                other.sign = -y.sign;
                double spacing = 0;
                for (size_t i = 1; i < y.nodes.size(); ++i)
                    spacing = std::max(spacing, glm::length(y.nodes[i].c.p - y.nodes[i - 1].c.p));
                const double move = 2 * (spacing + mesh.triangles[c.triangle].radius);
                for (solver::PieceNode& n : elsewhere.nodes) n.c.p += glm::dvec3(move, 0, 0);
                EXPECT_FALSE(solver::same_piece(mesh, x, other, slack));
                EXPECT_FALSE(solver::same_piece(mesh, x, elsewhere, slack));
            }
        }
    }
    std::printf("%d pieces traced twice\n", same);
    EXPECT_GT(same, 20);
}

TEST(PieceQuadrature, WholePieceRuleDoesNotDependOnTheEntry) {
    // 1/√(t(1 − t)) on a piece between two folds at 0 and 1: ∫ = π. Nodes as a trace entered 10⁻⁶ from the lower
    // fold lays them (its downward half one node long, the upward one stepping evenly). The whole-piece rule splits at
    // the middle node and meets each fold with the √ substitution: within 0.5%. The two halves from the entry, as the
    // anchors' pieces are integrated, start a trapezoid on the fold's peak (1 000 at t = 10⁻⁶) and are far off: why the
    // search's pieces, entered anywhere, use the whole-piece rule.
    std::vector<double> t = {1e-6};
    for (int i = 1; i < 64; ++i) t.push_back(i / 64.0);
    std::vector<glm::dvec3> v;
    for (double x : t) v.emplace_back(1.0 / std::sqrt(x * (1 - x)));
    const double whole = solver::integrate_piece_corrected(t, v, 0.0, PieceEnd::vanished, 1.0, PieceEnd::vanished).x;
    EXPECT_NEAR(whole / M_PI, 1.0, 0.005);
    const std::vector<double> down_t = {t[0]}, up_t = t;
    const std::vector<glm::dvec3> down_v = {v[0]};
    const double halves = solver::integrate_half_piece_corrected(down_t, down_v, 0.0, PieceEnd::vanished).x +
                          solver::integrate_half_piece_corrected(up_t, v, 1.0, PieceEnd::vanished).x;
    std::printf("whole-piece rule %.5f, halves from the entry %.5f (pi = %.5f)\n", whole, halves, M_PI);
    EXPECT_GT(std::abs(halves / M_PI - 1.0), 0.05);
}

}  // namespace snell
