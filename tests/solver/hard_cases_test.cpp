// The hard cases of method.md §10 that concern the index and the sides of the interface (grazing exit, η → 1,
// η < 1, reflection-like roots, N_s/N_g disagreement, diamond), one test per row, each against independent truth:
// constructed paths, closed forms, or exhaustive search with a refract()-based residual.
// The mesh-geometry rows (slivers, shared edges, folds, caustics, V or L on the boundary) are in
// hard_cases_geometry_test.cpp.
#include "core/math.h"
#include "core/optics.h"
#include "core/rng.h"
#include "solver/connect.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

using solver::Connection;
using solver::SolverOptions;
using solver::SolverStats;
using test::connect;
using test::finite;
using test::no_culling;
using test::plane_triangle;

/// A path through P in z = 0 (normal +z) built backwards: θ_L in the xz-plane, θ_V from Snell, d_V and d_L given.
void constructed_path(double eta, double theta_l, double d_v, double d_l, glm::dvec3 p, glm::dvec3& v, glm::dvec3& l) {
    double sin_v = std::sin(theta_l) / eta;
    v = p + d_v * glm::dvec3(-sin_v, 0, -std::sqrt(1 - sin_v * sin_v));
    l = p + d_l * glm::dvec3(std::sin(theta_l), 0, std::cos(theta_l));
}

/// Recall of the heuristic oracle (the default, tallies[0]) and the guaranteed one (the CPU validation mode,
/// tallies[1]) against the exhaustive truth, roots paired one-to-one (test::tally_recall).
struct Recall {
    test::RecallTally oracle[2];
};
void tally(const solver::SolverTriangle& t, const solver::TriangleQuery& q, Recall& r) {
    test::tally_recall(t, q, {solver::Oracle::heuristic, solver::Oracle::guaranteed}, r.oracle);
}

/// Recall assertions shared by the η rows: both oracles must find every root, each exactly once. (3000 draws at
/// η = 0.75 once held a two-root triangle that the solid-angle test alone accepted whole; the heuristic's
/// det(BᵀJ) sign check now splits it, see triangle_solve.cpp.) `min_multi`: configurations with two roots or
/// more that the set must hold, so that the fold cases are exercised and not only single roots.
void expect_recall(const Recall& r, const char* name, int min_truth, int min_multi) {
    const test::RecallTally &h = r.oracle[0], &g = r.oracle[1];
    std::printf("%s: %d true roots (%d configurations with several), heuristic found %d (spurious %d, duplicates "
                "%d), guaranteed found %d (spurious %d, duplicates %d), nan %d\n",
                name, h.truth_roots, h.multi, h.found, h.spurious, h.duplicates, g.found, g.spurious, g.duplicates,
                h.nan + g.nan);
    EXPECT_GT(h.truth_roots, min_truth);  // the generator's yield, so that the recall means something
    EXPECT_GE(h.multi, min_multi);
    for (const test::RecallTally* t : {&h, &g}) {
        EXPECT_EQ(t->found, t->truth_roots);
        EXPECT_EQ(t->missed, 0);
        EXPECT_EQ(t->spurious, 0);
        EXPECT_EQ(t->nan, 0);
    }
}

}  // namespace

TEST(HardCases, GrazingExitNearCritical) {
    const double eta = 1.5, theta_c = std::asin(1 / eta);
    const double limit = 2 * (eta + 1 / eta) / std::sqrt(1 - 1 / (eta * eta));  // lim T/cos θ_L at grazing
    for (bool shading : {false, true}) {
        solver::BoundaryMesh mesh = test::triangle_mesh({plane_triangle(shading)}, eta);
        double last_t = 1, last_e = 1e300;
        for (double cos_l : {0.5, 0.1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
            glm::dvec3 v, l, p(0.3, 0.2, 0);
            constructed_path(eta, std::acos(cos_l), 2.0, 5.0, p, v, l);
            std::vector<Connection> cs = connect(mesh, v, l);
            ASSERT_EQ(cs.size(), 1u) << "cos θ_L " << cos_l << " shading " << shading;
            const Connection& c = cs[0];
            ASSERT_TRUE(finite(c));
            // The constructed root: 1e-9 allows the 1-D Newton's |f| < 1e-12 near grazing, where f' is tiny.
            EXPECT_LT(glm::length(c.p - p), 1e-9);
            EXPECT_NEAR(c.cos_l, cos_l, 1e-9);
            double e = c.transmittance * eta * eta / c.D;
            EXPECT_LT(c.transmittance, last_t);  // T → 0 and E → 0 monotonically: no spike before grazing
            EXPECT_LT(e, last_e);
            last_t = c.transmittance, last_e = e;
            if (cos_l <= 1e-4) {
                // θ_V → θ_c like cos²θ_L; T/cos θ_L → 2(η + 1/η)/cos θ_c with relative error O(cos θ_L).
                EXPECT_LT(theta_c - std::acos(c.cos_v), 1e-7);
                EXPECT_NEAR(c.transmittance / cos_l / limit, 1.0, 10 * cos_l);
                // D·cos θ_L → (d_V + η d_L)·η d_L·cos θ_c (§8.2): D → ∞ like 1/cos θ_L.
                EXPECT_NEAR(c.D * cos_l / ((2 + eta * 5) * eta * 5 * std::cos(theta_c)), 1.0, 10 * cos_l);
            }
        }
        // Beyond the c_L floor of §8.5 the connection carries nothing and may be dropped, but never as NaN.
        glm::dvec3 v, l;
        constructed_path(eta, 0.5 * k_pi - 1e-11, 2.0, 5.0, {0.3, 0.2, 0}, v, l);
        for (const Connection& c : connect(mesh, v, l)) EXPECT_TRUE(finite(c) && c.transmittance < 1e-8);
    }
}

TEST(HardCases, EtaNearOne) {
    // Index-matched: the straight segment, D = (d_V + d_L)², T = 1 up to ((η−1)/(η+1))² ≈ 1e-15.
    glm::dvec3 nt0(0.2, 0.1, 1), nt1(-0.3, 0, 1), nt2(0, 0.3, 1);  // curved normals must not matter
    solver::SolverTriangle curved = test::make_triangle({-2, -2, 0}, {2, -2, 0}, {0, 2, 0}, &nt0, &nt1, &nt2);
    const glm::dvec3 v(0.1, -0.2, -1.5), l(0.9, 0.7, 3.0);
    const glm::dvec3 x = v + (1.5 / 4.5) * (l - v);  // the segment meets z = 0 here
    for (const solver::SolverTriangle& t : {plane_triangle(false), curved}) {
        std::vector<Connection> cs = connect(test::triangle_mesh({t}, 1 + 1e-7), v, l);
        ASSERT_EQ(cs.size(), 1u);
        EXPECT_LT(glm::length(cs[0].p - x), 1e-12);
        EXPECT_NEAR(cs[0].D / ((cs[0].d_v + cs[0].d_l) * (cs[0].d_v + cs[0].d_l)), 1.0, 1e-14);
        EXPECT_NEAR(cs[0].transmittance, 1.0, 1e-12);
    }
    // Just above ε_η the full solvers run; E must approach the straight-line value T·I/|L − V|² to first order in
    // η − 1 (the bending moves P by O(η − 1) and changes both widths of §8.2 by O(η − 1)).
    const double e_straight = 1.0 / glm::dot(l - v, l - v);
    for (const solver::SolverTriangle& t : {plane_triangle(false), curved}) {
        double prev_dev = 1e300;
        for (double d_eta : {1e-2, 1e-3, 1e-4, 1e-5}) {
            double eta = 1 + d_eta;
            std::vector<Connection> cs = connect(test::triangle_mesh({t}, eta), v, l);
            ASSERT_EQ(cs.size(), 1u) << "η − 1 = " << d_eta << (t.flat ? " flat" : " shading");
            ASSERT_TRUE(finite(cs[0]));
            EXPECT_LT(test::snell_mismatch(cs[0].w_l, cs[0].w_v, cs[0].n_s, eta), 1e-8);
            double e = cs[0].transmittance * eta * eta / cs[0].D;
            double dev = std::abs(e / e_straight - 1);
            // 20(η − 1): the first-order coefficient here is ≈ 3–8 (measured); decades must shrink it ~10×.
            EXPECT_LT(dev, 20 * d_eta);
            EXPECT_LT(dev, 0.3 * prev_dev);
            prev_dev = dev;
        }
    }
}

TEST(HardCases, EtaBelowOneBubble) {
    const double eta = 0.75;  // a receiver in an air bubble under water: θ_L ≤ asin(0.75) = 48.6°
    // Flat: the plane root of §3 exists for every η > 0; the solver returns it exactly when it is inside.
    Rng rng(75, 1, 0);
    int inside = 0;
    for (int i = 0; i < 3000; ++i) {
        test::ShadingConfig c = test::random_shading_config(rng, eta, 0.1, 1.0, 0.05, 3.0);
        solver::SolverTriangle flat = test::make_triangle(c.t.p0, c.t.p1, c.t.p2);
        glm::dvec3 p;
        uint32_t iterations;
        ASSERT_TRUE(solver::solve_flat_plane(flat, c.q, p, iterations));
        glm::dvec2 uv = solver::barycentrics(flat, p);
        double margin = std::min({uv.x, uv.y, 1 - uv.x - uv.y});
        if (std::abs(margin) < 1e-9) continue;  // the band of §4.7: ownership decides, tested elsewhere
        std::vector<solver::Root> roots;
        SolverStats stats;
        solver::solve_triangle(flat, c.q, SolverOptions{}, roots, stats);
        ASSERT_EQ(roots.size(), margin > 0 ? 1u : 0u);
        if (roots.empty()) continue;
        ++inside;
        glm::dvec3 w_l = glm::normalize(c.q.l - p), w_v = glm::normalize(c.q.v - p);
        EXPECT_LT(test::snell_mismatch(w_l, w_v, flat.ng, eta), 1e-9);
        EXPECT_LE(std::acos(glm::dot(w_l, flat.ng)), std::asin(eta) + 1e-9);  // the limit is on the light side
    }
    // Shading: recall against exhaustive search, and the root is H = +N_s (σ = −1).
    Recall r;
    for (int i = 0; i < 3000; ++i) {
        test::ShadingConfig c = test::random_shading_config(rng, eta, 0.1, 1.0, 0.05, 3.0);
        tally(c.t, c.q, r);
    }
    // The generator's yield at η < 1 (L must lie within 48.6° of N_s): measured 175 flat roots of 3000 and
    // about 7% shading roots.
    EXPECT_GT(inside, 120);
    expect_recall(r, "bubble η = 0.75, shading", 100, 1);  // measured: 1 configuration with two roots
    // A bubble mesh: the η < 1 culls (σ, κ, swapped critical angles) keep every connection brute force finds.
    solver::BoundaryMesh bubble = solver::build_boundary_mesh(test::geodesic_sphere_scene(6, eta, true), 0);
    int total = 0;
    SolverOptions guaranteed;
    guaranteed.oracle = solver::Oracle::guaranteed;
    for (int i = 0; i < 15; ++i) {
        // Each coordinate drawn z, y, x: the order GCC gave the constructor's arguments when this set was chosen
        // (C++ leaves it unspecified; clang went x, y, z and drew other receivers from the same seed).
        double vz = rng.next_double() - 0.5, vy = rng.next_double() - 0.5, vx = rng.next_double() - 0.5;
        glm::dvec3 v = 0.8 * glm::dvec3(vx, vy, vz);
        double lz = 2.0 + rng.next_double(), ly = 3 * rng.next_double() - 1.5, lx = 3 * rng.next_double() - 1.5;
        glm::dvec3 l(lx, ly, lz);
        std::vector<Connection> tree = connect(bubble, v, l, guaranteed);
        std::vector<Connection> brute = connect(bubble, v, l, no_culling(solver::Oracle::guaranteed));
        ASSERT_EQ(tree.size(), brute.size());
        for (const Connection& c : tree) {
            EXPECT_LT(test::snell_mismatch(c.w_l, c.w_v, c.n_s, eta), 1e-8);
            EXPECT_GT(glm::dot(eta * c.w_v + c.w_l, c.n_s), 0.0);
        }
        total += int(tree.size());
    }
    EXPECT_GT(total, 8);
}

TEST(HardCases, ReflectionLikeSpuriousRoots) {
    glm::dvec3 nt0(0.15, 0, 1), nt1(-0.1, 0.1, 1), nt2(0, -0.15, 1);
    solver::SolverTriangle shading = test::make_triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, &nt0, &nt1, &nt2);
    for (double eta : {1.5, 0.75}) {
        // A mirror-like path at the centroid P: η w_v + w_l ∥ −σN_s with V and L on the same side (both inside
        // for η > 1, where h̃ must point in; both outside for η < 1). F(P) = 0 exactly, so only S1–S4 reject it.
        const double sigma = eta > 1 ? 1 : -1;
        const glm::dvec2 uv(1.0 / 3.0);
        const glm::dvec3 p = shading.p0 + uv.x * (shading.p1 - shading.p0) + uv.y * (shading.p2 - shading.p0);
        const glm::dvec3 n = glm::normalize(shading.n0 + shading.n1 + shading.n2);
        glm::dvec3 tx, ty;
        orthonormal_basis(n, tx, ty);
        glm::dvec3 w_v = glm::normalize(0.3 * tx + 0.1 * ty - sigma * n);
        glm::dvec3 t_l = -eta * (w_v - glm::dot(w_v, n) * n);  // tangential Snell: η w_v,t + w_l,t = 0
        glm::dvec3 w_l = t_l - sigma * std::sqrt(1 - glm::dot(t_l, t_l)) * n;
        glm::dvec3 v = p + 1.2 * w_v, l = p + 3.0 * w_l;
        solver::TriangleQuery q = test::make_query(v, l, eta, 2.0);
        ASSERT_LT(glm::length(solver::evaluate_residual(shading, q, uv).f), 1e-12);  // a genuine zero of F
        std::vector<solver::Root> roots;
        SolverStats stats;
        solver::solve_triangle(shading, q, SolverOptions{}, roots, stats);
        EXPECT_TRUE(roots.empty());
        EXPECT_GE(stats.rejected_sidedness, 1u);  // found by Gauss–Newton, then rejected (and counted)
        solver::BoundaryMesh mesh = test::triangle_mesh({shading}, eta);
        EXPECT_TRUE(connect(mesh, v, l).empty());
        EXPECT_TRUE(connect(mesh, v, l, no_culling()).empty());
        // Flat triangles, V and L both below or both above: the 1-D solve must not invent a crossing.
        solver::SolverTriangle flat = test::make_triangle(shading.p0, shading.p1, shading.p2);
        for (double side : {-1.0, 1.0}) {
            glm::dvec3 fv(0.1, 0.0, side * 0.8), fl(0.4, 0.2, side * 2.0);
            std::vector<solver::Root> flat_roots;
            solver::solve_triangle(flat, test::make_query(fv, fl, eta, 2.0), SolverOptions{}, flat_roots, stats);
            EXPECT_TRUE(flat_roots.empty()) << "η " << eta << " side " << side;
            EXPECT_TRUE(connect(test::triangle_mesh({flat}, eta), fv, fl, no_culling()).empty());
        }
    }
}

TEST(HardCases, ShadingVsGeometricDisagreement) {
    const double eta = 1.5;
    struct Case {
        const char* name;
        glm::dvec3 n_s;  // constant shading normal
        glm::dvec3 w;    // w_l (light_side) or w_v
        bool light_side;
    };
    const Case cases[] = {
        // L above the N_s plane, below the N_g plane (S1 holds, S3 fails).
        {"L", glm::normalize(glm::dvec3(1, 0, 1)), glm::normalize(glm::dvec3(1, 0, -0.3)), true},
        // V below the N_s plane, above the N_g plane (S2 holds, S4 fails); a 60° tilt avoids TIR.
        {"V", glm::dvec3(std::sin(k_pi / 3), 0, 0.5), glm::dvec3(-std::cos(0.087), 0, std::sin(0.087)), false},
        // N_s flipped below the facet (S5 and the mirror test fail), L above and V below both planes.
        {"S5", glm::dvec3(std::sin(1.75), 0, std::cos(1.75)), glm::normalize(glm::dvec3(0.7, 0, 0.7)), true},
    };
    for (const Case& k : cases) {
        solver::SolverTriangle t = test::make_triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, &k.n_s, &k.n_s, &k.n_s);
        const glm::dvec3 p = (t.p0 + t.p1 + t.p2) / 3.0, ng(0, 0, 1);
        glm::dvec3 w_l, w_v;
        double cos_t = 0;
        if (k.light_side) {
            // Forward: refract the light's direction −w_l through N_s into the medium.
            w_l = k.w;
            ASSERT_LT(fresnel_dielectric(glm::dot(w_l, k.n_s), 1.0, eta, cos_t), 1.0);
            w_v = refract_direction(-w_l, k.n_s, 1.0, eta, cos_t);
        } else {
            // Backward: the reversed inner ray −w_v leaves through −N_s (its incoming side).
            w_v = k.w;
            ASSERT_LT(fresnel_dielectric(-glm::dot(w_v, k.n_s), eta, 1.0, cos_t), 1.0);
            w_l = refract_direction(-w_v, -k.n_s, eta, 1.0, cos_t);
        }
        ASSERT_GT(glm::dot(w_l, k.n_s), 0) << k.name;
        ASSERT_LT(glm::dot(w_v, k.n_s), 0) << k.name;
        ASSERT_NE(glm::dot(w_l, ng) > 0 && glm::dot(w_v, ng) < 0 && glm::dot(k.n_s, ng) > 0, true) << k.name;
        glm::dvec3 v = p + 1.0 * w_v, l = p + 2.5 * w_l;
        ASSERT_LT(glm::length(solver::evaluate_residual(t, test::make_query(v, l, eta, 3), glm::dvec2(1.0 / 3)).f),
                  1e-12);
        solver::BoundaryMesh mesh = test::triangle_mesh({t}, eta);
        SolverStats culled, brute;
        EXPECT_TRUE(connect(mesh, v, l, SolverOptions{}, &culled).empty()) << k.name;
        EXPECT_TRUE(connect(mesh, v, l, no_culling(), &brute).empty()) << k.name;
        uint64_t default_rejections = culled.rejected_sidedness;
        for (int i = 0; i < 4; ++i) default_rejections += culled.nodes_culled[i] + culled.triangles_culled[i];
        EXPECT_GE(default_rejections, 1u) << k.name;  // culled or counted, never silently accepted
        EXPECT_GE(brute.rejected_sidedness, 1u) << k.name;
    }
}

TEST(HardCases, LargeEtaDiamond) {
    const double eta = 2.42;  // θ_c = 24.4°, ρ_max = 0.32ℓ: the spindle culls weakly
    Rng rng(242, 2, 0);
    Recall r;
    for (int i = 0; i < 1000; ++i) {
        test::ShadingConfig c = test::random_shading_config(rng, eta, 0.1, 1.0, 0.05, 3.0);
        tally(c.t, c.q, r);
    }
    // On a mesh, culling at η = 2.42 must keep every connection that brute force finds.
    // A coarser bumpy sphere (1280 triangles) keeps the brute force cheap.
    solver::BoundaryMesh bumpy =
        solver::build_boundary_mesh(test::geodesic_sphere_scene(8, eta, true, test::bumpy_radius), 0);
    SolverOptions guaranteed;
    guaranteed.oracle = solver::Oracle::guaranteed;
    int mesh_roots = 0;
    for (int i = 0; i < 8; ++i) {
        double vz = rng.next_double() - 0.5, vy = rng.next_double() - 0.5, vx = rng.next_double() - 0.5;  // GCC's order
        glm::dvec3 v = 14.0 * glm::dvec3(vx, vy, vz);
        std::vector<Connection> tree = connect(bumpy, v, {157.0, -2.585, 90.35}, guaranteed);
        std::vector<Connection> brute =
            connect(bumpy, v, {157.0, -2.585, 90.35}, no_culling(solver::Oracle::guaranteed));
        ASSERT_EQ(tree.size(), brute.size());
        for (const Connection& c : tree) {
            bool same = false;
            for (const Connection& b : brute) same |= glm::length(b.p - c.p) < 1e-9 * bumpy.scale;
            EXPECT_TRUE(same);
            EXPECT_LE(std::acos(c.cos_v), std::asin(1 / eta) + 1e-9);
        }
        mesh_roots += int(tree.size());
    }
    // No two-root configuration in these 1000 draws (measured): at η = 2.42 the fold cases are the constructed
    // pairs of recall_truth_test.cpp.
    expect_recall(r, "diamond η = 2.42, shading", 100, 0);
    std::printf("diamond η = 2.42: bumpy sphere, %d connections, all kept by the culls\n", mesh_roots);
    EXPECT_GT(mesh_roots, 4);
}

}  // namespace snell
