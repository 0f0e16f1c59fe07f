// The hard cases of method.md §10 that concern the mesh geometry: sliver triangles, roots on shared edges and
// vertices, nearby roots at a caustic fold and the singularity of D there, and receiver or light on the boundary.
// One test per row, each against independent truth (constructed paths, a 1-D bracketing search on a symmetric
// fold, closed-form limits). The index and sidedness rows are in hard_cases_test.cpp.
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

/// The fold configuration: a 4-unit triangle in z = 0 whose normals tilt like a dome, Ñ ≈ (x, 0, 1), with
/// V = (x_V, 0, −6) and L = (0, 0, 10). Every normal lies in the xz-plane, so roots on y = 0 obey a 1-D
/// equation; as x_V grows past ≈ 0.0576 two of them merge on a fold of the refracted caustic and vanish.
solver::SolverTriangle fold_triangle() {
    glm::dvec3 p0(-2, -1.1, 0), p1(2, -1.1, 0), p2(0, 2.9, 0);
    glm::dvec3 n0(p0.x, 0, 1), n1(p1.x, 0, 1), n2(p2.x, 0, 1);
    return test::make_triangle(p0, p1, p2, &n0, &n1, &n2);
}
const glm::dvec3 k_fold_light(0, 0, 10);

/// Roots of the fold triangle on y = 0: sign changes of the tangential half-vector component (η w_v + w_l)×N_s
/// on 10⁵ cells, bisected to rounding and kept where h̃·N_s < 0 (a transmission, not a mirror root).
std::vector<double> fold_line_roots(const solver::SolverTriangle& t, const glm::dvec3& v, double eta) {
    auto g = [&](double x, bool& transmits) {
        glm::dvec3 p(x, 0, 0);
        glm::dvec2 uv = solver::barycentrics(t, p);
        glm::dvec3 n = glm::normalize((1 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2);
        glm::dvec3 h = eta * glm::normalize(v - p) + glm::normalize(k_fold_light - p);
        transmits = glm::dot(h, n) < 0;
        return h.x * n.z - h.z * n.x;
    };
    std::vector<double> out;
    const int cells = 100000;  // pairs closer than 3e-5 merge into no sign change; the tests stay far above that
    const double a = -1.45 + 1e-9, b = 1.45 - 1e-9;  // the triangle's chord on y = 0
    bool ok;
    double xa = a, ga = g(a, ok);
    for (int i = 1; i <= cells; ++i) {
        double xb = a + (b - a) * i / cells, gb = g(xb, ok);
        if ((ga < 0) != (gb < 0)) {
            double lo = xa, hi = xb, glo = ga;
            for (int k = 0; k < 200 && hi - lo > 0; ++k) {
                double m = 0.5 * (lo + hi), gm = g(m, ok);
                if ((gm < 0) == (glo < 0)) lo = m, glo = gm;
                else hi = m;
            }
            if (g(0.5 * (lo + hi), ok), ok) out.push_back(0.5 * (lo + hi));
        }
        xa = xb, ga = gb;
    }
    return out;
}

/// x_V of the fold (bisection on the number of line roots, 2 below and 0 above).
double fold_position(const solver::SolverTriangle& t, double eta) {
    double lo = 0.0575, hi = 0.0600;  // bracket read off a scan of the root count
    EXPECT_EQ(fold_line_roots(t, {lo, 0, -6}, eta).size(), 2u);
    EXPECT_EQ(fold_line_roots(t, {hi, 0, -6}, eta).size(), 0u);
    for (int k = 0; k < 45; ++k) {
        double m = 0.5 * (lo + hi);
        (fold_line_roots(t, {m, 0, -6}, eta).size() >= 2 ? lo : hi) = m;
    }
    return lo;
}

}  // namespace

TEST(HardCases, DegenerateSliverTriangles) {
    // A fan around C = (0, 0) in z = 0 with M = (1, 0) on its right side, plus three slivers listed FIRST so that
    // they have the smallest indices: zero area on the fan edge C–M, a repeated vertex at C, and a needle of
    // relative height 1e-14. They are skipped, and must not take edge or vertex ownership from the fan.
    std::vector<glm::vec3> pos = {{0, 0, 0}, {-1, -1, 0}, {1, -1, 0},   {1, 0, 0},
                                  {1, 1, 0}, {-1, 1, 0},  {0.5f, 0, 0}, {0.25f, 1e-14f, 0}};
    std::vector<glm::vec3> nrm(pos.size(), glm::vec3(0, 0, 1));
    std::vector<glm::uvec3> tris = {{0, 6, 3}, {0, 0, 3}, {0, 3, 7},  // slivers
                                    {0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {0, 5, 1}};
    for (bool shading : {false, true}) {
        if (shading) nrm[0] = glm::normalize(glm::vec3(0.05f, 0, 1));  // curved at C: the fan is no longer flat
        solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::boundary_scene(pos, nrm, tris, 1.5), 0);
        int slivers = 0;
        for (const solver::SolverTriangle& t : mesh.triangles) {
            slivers += t.sliver;
            EXPECT_TRUE(all_finite(t.ng) && all_finite(t.cone.axis) && std::isfinite(t.cone.angle) &&
                        std::isfinite(t.radius));
        }
        EXPECT_EQ(slivers, 3);
        // Roots exactly at C (a vertex of every triangle) and on the edge C–M, and one inside a fan triangle.
        const glm::dvec3 targets[] = {{0, 0, 0}, {0.5, 0, 0}, {0.75, 0, 0}, {0.3, -0.4, 0}};
        for (const glm::dvec3& target : targets) {
            glm::dvec3 v = target - glm::dvec3(0, 0, 1), l = target + glm::dvec3(0, 0, 2);
            if (shading) {
                // Aim the straight segment at the target; the root moves a little with the curved normals.
                v = target + glm::dvec3(-0.1, 0.05, -1), l = target + glm::dvec3(0.2, -0.1, 2);
            }
            SolverStats stats;
            std::vector<Connection> cs = connect(mesh, v, l, SolverOptions{}, &stats);
            ASSERT_EQ(cs.size(), 1u) << "target (" << target.x << ", " << target.y << ") shading " << shading;
            EXPECT_TRUE(finite(cs[0]));
            EXPECT_FALSE(mesh.triangles[cs[0].triangle].sliver);
            if (!shading) {
                EXPECT_LT(glm::length(cs[0].p - target), 1e-12);  // normal incidence: the foot
            }
        }
    }
    // A near-sliver just above ε_area, solved directly: ill-conditioned but finite.
    glm::dvec3 n0(0.3, 0, 1), n1(0, 0.3, 1), n2(-0.2, -0.2, 1);
    solver::SolverTriangle needle = test::make_triangle({-1, 0, 0}, {1, 0, 0}, {0, 1e-9, 0}, &n0, &n1, &n2);
    std::vector<solver::Root> roots;
    SolverStats stats;
    for (double x = -1; x <= 1; x += 0.05)
        solver::solve_triangle(needle, test::make_query({x, 0.3, -1}, {x + 0.2, -0.3, 2}, 1.5, 2.0), SolverOptions{},
                               roots, stats);
    for (const solver::Root& r : roots) EXPECT_TRUE(all_finite(r.p));
}

TEST(HardCases, RootsOnSharedEdges) {
    // A smooth geodesic sphere (radial vertex normals). Paths are built backwards through a chosen P: the midpoint
    // of a shared edge, or a shared vertex, where every incident triangle sees the same N_s. Exactly one of them
    // must claim the root: no double count, no gap. Then the index-matched case, with V–L straight through P.
    solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::geodesic_sphere_scene(8, 1.5, true), 0);
    solver::BoundaryMesh matched = solver::build_boundary_mesh(test::geodesic_sphere_scene(8, 1 + 1e-7, true), 0);
    Rng rng(31, 4, 1);
    int checked = 0;
    for (int i = 0; i < 200; ++i) {
        const solver::SolverTriangle& t = mesh.triangles[rng.next_u32() % mesh.triangles.size()];
        int k = int(rng.next_u32() % 3);
        const glm::dvec3 ps[3] = {t.p0, t.p1, t.p2}, ns[3] = {t.n0, t.n1, t.n2};
        const bool at_vertex = i % 2 == 1;
        glm::dvec3 p = at_vertex ? ps[k] : 0.5 * (ps[(k + 1) % 3] + ps[(k + 2) % 3]);
        glm::dvec3 n = at_vertex ? ns[k] : glm::normalize(ns[(k + 1) % 3] + ns[(k + 2) % 3]);
        // w_l within 60° of N_s (steep enough for every incident facet's N_g), refracted into the medium.
        glm::dvec3 tx, ty;
        orthonormal_basis(n, tx, ty);
        double phi = 2 * k_pi * rng.next_double(), s = 0.85 * rng.next_double();
        glm::dvec3 w_l = s * (std::cos(phi) * tx + std::sin(phi) * ty) + std::sqrt(1 - s * s) * n;
        double cos_t = 0;
        fresnel_dielectric(glm::dot(w_l, n), 1.0, 1.5, cos_t);
        glm::dvec3 w_v = refract_direction(-w_l, n, 1.0, 1.5, cos_t);
        double chord = -2 * glm::dot(p, w_v);  // the inner ray stays inside the unit sphere for this length
        glm::dvec3 v = p + (0.2 + 0.6 * rng.next_double()) * chord * w_v, l = p + (0.5 + 4 * rng.next_double()) * w_l;
        for (const solver::BoundaryMesh* m : {&mesh, &matched}) {
            glm::dvec3 lm = m == &matched ? p + (p - v) * (1 + 3 * rng.next_double()) : l;
            int near = 0;
            for (const Connection& c : connect(*m, v, lm)) {
                ASSERT_TRUE(finite(c));
                // 1e-3 is far beyond any solver error (polished roots: ~1e-14) and far below the distance to
                // any other root of these configurations.
                if (glm::length(c.p - p) < 1e-3) {
                    ++near;
                    EXPECT_LT(glm::length(c.p - p), 1e-9);
                }
            }
            EXPECT_EQ(near, 1) << (at_vertex ? "vertex" : "edge") << (m == &matched ? " index-matched" : " refracted")
                               << " at (" << p.x << ", " << p.y << ", " << p.z << ")";
            ++checked;
        }
    }
    EXPECT_EQ(checked, 400);
}

TEST(HardCases, MultipleNearbyRootsFolds) {
    // Approaching the fold, the two roots merge like sqrt(distance); the heuristic must find both while they are
    // resolvable, and the guaranteed oracle must find both or flag what it could not certify. Never a duplicate.
    const double eta = 1.5;
    const solver::SolverTriangle t = fold_triangle();
    const double x_fold = fold_position(t, eta);
    const solver::BoundaryMesh mesh = test::triangle_mesh({t}, eta);
    std::printf("fold at x_V = %.12f\n", x_fold);
    for (double d : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) {
        const glm::dvec3 v(x_fold - d, 0, -6);
        std::vector<double> truth = fold_line_roots(t, v, eta);
        ASSERT_EQ(truth.size(), 2u) << d;
        if (d == 1e-2) {  // off the symmetry line there are no other roots
            EXPECT_EQ(test::exhaustive_roots(t, test::make_query(v, k_fold_light, eta, 6), 40, 1e-7).size(), 2u);
        }
        const double separation = std::abs(truth[0] - truth[1]);
        for (solver::Oracle oracle : {solver::Oracle::heuristic, solver::Oracle::guaranteed}) {
            SolverOptions o;
            o.oracle = oracle;
            SolverStats stats;
            std::vector<Connection> cs = connect(mesh, v, k_fold_light, o, &stats);
            int matched[2] = {0, 0}, spurious = 0, uncertified = 0;
            for (const Connection& c : cs) {
                uncertified += !c.certified;
                bool any = false;
                for (int k = 0; k < 2; ++k) {
                    // Position tolerance: |F| is polished to ~1e-16, and near the fold σ_min(J) ~ separation, so
                    // roots are good to ~1e-16/separation ≪ 1e-8 (well inside either root's basin).
                    bool hit = std::abs(c.p.x - truth[size_t(k)]) < 1e-8 && std::abs(c.p.y) < 1e-8;
                    matched[k] += hit, any |= hit;
                }
                spurious += !any;
            }
            bool both = matched[0] == 1 && matched[1] == 1;
            const char* name = oracle == solver::Oracle::heuristic ? "heuristic" : "guaranteed";
            std::printf("  d %.0e separation %.2e %s: %zu roots, uncertified %d (counter %llu)\n", d, separation, name,
                        cs.size(), uncertified, (unsigned long long)stats.uncertified_roots);
            EXPECT_EQ(spurious, 0) << name << " d " << d;
            EXPECT_LE(matched[0], 1) << name << " d " << d;  // a root found twice is a double count
            EXPECT_LE(matched[1], 1) << name << " d " << d;
            if (oracle == solver::Oracle::heuristic) {
                EXPECT_TRUE(both) << "d " << d;
            } else {
                EXPECT_TRUE(both || (uncertified > 0 && stats.uncertified_roots > 0)) << "d " << d;
            }
        }
    }
}

TEST(HardCases, CausticSingularityOfD) {
    // D at the merging roots vanishes like sqrt(distance to the fold) (E ~ distance^(−1/2), §8.6); the clamp
    // D ≥ η²·d_eff,min² applies exactly where D is below the floor and is counted.
    const double eta = 1.5;
    const solver::SolverTriangle t = fold_triangle();
    const double x_fold = fold_position(t, eta);
    const solver::BoundaryMesh mesh = test::triangle_mesh({t}, eta);
    SolverOptions clamp;
    clamp.d_eff_min = std::sqrt(0.1) / eta;  // floor η²d² = 0.1, between D at 1e-6 and at 1e-7 from the fold
    double prev[2] = {0, 0};
    uint64_t expected_clamps = 0;
    SolverStats clamp_stats;
    for (double d : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
        const glm::dvec3 v(x_fold - d, 0, -6);
        std::vector<Connection> cs = connect(mesh, v, k_fold_light);
        ASSERT_EQ(cs.size(), 2u) << d;
        std::sort(cs.begin(), cs.end(), [](const Connection& a, const Connection& b) { return a.p.x < b.p.x; });
        for (int k = 0; k < 2; ++k) {
            ASSERT_TRUE(finite(cs[size_t(k)]) && cs[size_t(k)].D > 0);
            if (prev[k] > 0) {
                // log10 of the decade ratio: 0.5 for a fold; ±0.1 covers the next order of the expansion at
                // 1e-3 (measured 0.47–0.50).
                double slope = std::log10(prev[k] / cs[size_t(k)].D);
                EXPECT_NEAR(slope, 0.5, 0.1) << "d " << d << " root " << k;
            }
            prev[k] = cs[size_t(k)].D;
            expected_clamps += cs[size_t(k)].D < eta * eta * clamp.d_eff_min * clamp.d_eff_min;
        }
        std::vector<Connection> clamped = connect(mesh, v, k_fold_light, clamp, &clamp_stats);
        ASSERT_EQ(clamped.size(), 2u);
        std::sort(clamped.begin(), clamped.end(),
                  [](const Connection& a, const Connection& b) { return a.p.x < b.p.x; });
        for (int k = 0; k < 2; ++k)
            EXPECT_NEAR(clamped[size_t(k)].D, std::max(cs[size_t(k)].D, 0.1), 1e-12 * cs[size_t(k)].D);
    }
    std::printf("caustic: D at 1e-9 from the fold %.3g and %.3g; clamped %llu of 14\n", prev[0], prev[1],
                (unsigned long long)clamp_stats.clamped);
    EXPECT_EQ(clamp_stats.clamped, expected_clamps);
    EXPECT_GE(expected_clamps, 4u);  // 1e-7, 1e-8 and 1e-9 lie below the floor; the test must exercise the clamp
}

TEST(HardCases, VCloseToBoundary) {
    // V at depth h below a boundary point X; as h → 0, E tends to its value just below the surface, where d_V = 0
    // in §8.3: D = η² d_L² cos θ_V / cos θ_L for flat and shading triangles alike.
    const double eta = 1.5;
    solver::BoundaryMesh sphere = solver::build_boundary_mesh(test::geodesic_sphere_scene(16, eta, true), 0);
    solver::BoundaryMesh plane = test::triangle_mesh({plane_triangle(false, 3.0)}, eta);
    for (const solver::BoundaryMesh* mesh : {&plane, &sphere}) {
        const solver::SolverTriangle& t = mesh->triangles[mesh == &plane ? 0 : 1234];
        const glm::dvec3 x = 0.3 * t.p0 + 0.3 * t.p1 + 0.4 * t.p2;
        const glm::dvec3 n = glm::normalize(0.3 * t.n0 + 0.3 * t.n1 + 0.4 * t.n2);
        glm::dvec3 tx, ty;
        orthonormal_basis(n, tx, ty);
        for (double tilt : {0.8, 0.0}) {  // θ_L ≈ 39°, and normal incidence (d_V at its floor)
            const glm::dvec3 l = x + 2.0 * glm::normalize(n + tilt * tx);
            // The limit from X itself.
            const glm::dvec3 w_l = glm::normalize(l - x);
            const double c_l = glm::dot(w_l, n), c_v = std::sqrt(1 - (1 - c_l * c_l) / (eta * eta));
            const double e_limit =
                fresnel_transmittance_connection(c_l, c_v, eta) * c_l / (c_v * glm::dot(l - x, l - x));
            const double s = mesh->scale;
            for (double h_rel = 1e-3; h_rel > 1e-12 * 0.99; h_rel *= 0.1) {
                const double h = h_rel * s;
                const glm::dvec3 v = x - h * t.ng;
                std::vector<Connection> cs = connect(*mesh, v, l);
                int near = 0;
                for (const Connection& c : cs) {
                    ASSERT_TRUE(finite(c));
                    if (glm::length(c.p - x) > 0.05) continue;  // another root far away on the sphere
                    ++near;
                    double e = c.transmittance * eta * eta / c.D;
                    // First order in h/d_L (P moves by h·tan θ_V, both widths of §8.2 gain O(d_V)): 10·h/d_L, or
                    // 10·ε_len/d_L once V is pushed to depth ε_len (§10), plus rounding.
                    double bound = 10 * std::max(h, solver::tol::length_rel * s) / 2.0 + 1e-9;
                    EXPECT_NEAR(e / e_limit, 1.0, bound)
                        << "h/S = " << h_rel << (mesh == &plane ? " plane" : " sphere");
                    EXPECT_LT(glm::length(c.p - x), 10 * std::max(h, solver::tol::length_rel * s));
                }
                EXPECT_EQ(near, 1) << "h/S = " << h_rel << (mesh == &plane ? " plane" : " sphere") << " tilt " << tilt;
            }
        }
    }
}

TEST(HardCases, LCloseToBoundary) {
    // L at height h above the boundary: d_L ≈ h/cos θ_L. Roots with d_L < ε_len are rejected, never NaN.
    const double eta = 1.5;
    glm::dvec3 n0(0.1, 0, 1), n1(0, 0.1, 1), n2(-0.1, -0.1, 1);
    const solver::SolverTriangle curved = test::make_triangle({-3, -3, 0}, {3, -3, 0}, {0, 3, 0}, &n0, &n1, &n2);
    for (const solver::SolverTriangle& t : {plane_triangle(false, 3.0), curved}) {
        const solver::BoundaryMesh mesh = test::triangle_mesh({t}, eta);
        const double eps_len = solver::tol::length_rel * mesh.scale;
        const glm::dvec3 foot(0.2, 0.1, 0), v(-0.4, 0.5, -1.2);
        for (double h_rel : {1e-6, 1e-7, 1e-8, 1e-10, 1e-11, 1e-12, 0.0, -1e-12}) {
            const glm::dvec3 l = foot + glm::dvec3(0, 0, h_rel * mesh.scale);
            std::vector<Connection> cs = connect(mesh, v, l);
            for (const Connection& c : cs) {
                EXPECT_TRUE(finite(c));
                EXPECT_GE(c.d_l, eps_len);
            }
            // cos θ_L ≥ 0.5 here, so h ≥ 1e-8·S keeps d_L ≥ ε_len = 1e-9·S and h ≤ 1e-10·S gives d_L < ε_len.
            if (h_rel >= 1e-8) {
                EXPECT_EQ(cs.size(), 1u) << h_rel << (t.flat ? " flat" : " shading");
            }
            if (h_rel <= 1e-10) {
                EXPECT_TRUE(cs.empty()) << h_rel << (t.flat ? " flat" : " shading");
            }
        }
    }
}

}  // namespace snell
