// Connections to a light at infinity (directional lights, method.md §8.4): each is the limit of a point light
// receding along ω_L with I = E·R² — the root, and D∞ = lim D/d_L² — on flat facets (closed form), shading normals
// (Gauss–Newton, ray differentials), η < 1 and index-matched boundaries; the culls stay conservative.
#include "core/math.h"
#include "core/rng.h"
#include "solver/connect.h"
#include "solver/effective_distance.h"
#include "tests/support/solver_fixtures.h"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

using solver::Connection;
using solver::SolverOptions;

/// The far point light standing in for the light at infinity: R = 1e10 scene units along ω_L from the origin. Its
/// directions over a boundary of size S ≤ 21 differ from ω_L by ≤ 2e-9 rad, which moves roots by ~2e-9·d_V (times
/// the focusing near a fold) and changes D/d_L² relative to D∞ by ~d_V/R ≤ 2e-9; in f64, L − P at |L| = 1e10
/// carries ~1e-6 of rounding, which turns directions by 1e-16. The tolerances below (1e-5 relative, 1e-6·S for points)
/// sit orders above that, and far below any error a wrong formula would make (a missing focusing factor changes D∞ by
/// tens of percent, a wrong root moves by a fraction of S).
constexpr double k_far = 1e10;
constexpr double k_tol = 1e-5;

glm::dvec3 upper_hemisphere(Rng& rng, double min_cos) {
    for (;;) {
        double z = rng.next_double(), y = 2 * rng.next_double() - 1, x = 2 * rng.next_double() - 1;
        glm::dvec3 w(x, y, z);
        double len = glm::length(w);
        if (len > 0.1 && len <= 1 && z / len >= min_cos) return w / len;
    }
}

std::vector<Connection> at_infinity(const solver::BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& w_l,
                                    const SolverOptions& o = {}) {
    std::vector<Connection> out;
    solver::SolverStats stats;
    solver::find_connections(mesh, v, w_l, o, out, stats, true);
    return out;
}

std::vector<Connection> far_point(const solver::BoundaryMesh& mesh, const glm::dvec3& v, const glm::dvec3& w_l) {
    std::vector<Connection> out;
    solver::SolverStats stats;
    solver::find_connections(mesh, v, k_far * w_l, SolverOptions{}, out, stats, false);
    return out;
}

/// Every connection of `a` has one of `b` at the same point, with D∞ equal to b's D/d_L².
void expect_limit(const std::vector<Connection>& inf, const std::vector<Connection>& far, double scale,
                  const char* what) {
    ASSERT_EQ(inf.size(), far.size()) << what;
    for (const Connection& c : inf) {
        const Connection* match = nullptr;
        for (const Connection& f : far)
            if (glm::length(f.p - c.p) < 0.1 * k_tol * scale) match = &f;
        ASSERT_NE(match, nullptr) << what << ": no far-light root near the root at infinity";
        EXPECT_NEAR(c.D / (match->D / (match->d_l * match->d_l)), 1.0, k_tol) << what;
        EXPECT_NEAR(c.transmittance, match->transmittance, k_tol) << what;
        EXPECT_FALSE(std::isfinite(c.d_l)) << what;
    }
}

}  // namespace

TEST(DirectionalLight, FlatFacetRootAndDistanceAreTheFarPointLightsLimit) {
    // The faceted (flat) sphere: one root per facet the closed form solves, every facet's D∞ = η² cos θ_V/cos θ_L.
    for (double eta : {1.5, 1.33, 0.75}) {
        const solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::geodesic_sphere_scene(4, eta, false), 0);
        Rng rng(7, 0, 1);
        int roots = 0;
        for (int k = 0; k < 200; ++k) {
            const glm::dvec3 w_l = upper_hemisphere(rng, 0.0);
            const glm::dvec3 v = 0.8 * rng.next_double() * upper_hemisphere(rng, -1.0);
            std::vector<Connection> inf = at_infinity(mesh, v, w_l);
            expect_limit(inf, far_point(mesh, v, w_l), 2.0, "faceted sphere");
            for (const Connection& c : inf) {
                EXPECT_TRUE(c.flat);
                EXPECT_NEAR(c.D, eta * eta * c.cos_v / c.cos_l, 1e-12 * c.D);
                // Snell's law at the root: η sin θ_V = sin θ_L.
                EXPECT_NEAR(eta * std::sqrt(1 - c.cos_v * c.cos_v), std::sqrt(1 - c.cos_l * c.cos_l), 1e-9);
            }
            roots += int(inf.size());
        }
        EXPECT_GT(roots, 100) << "eta " << eta;  // the comparison was not vacuous
    }
}

TEST(DirectionalLight, ShadingNormalRootsAndRayDifferentialsAreTheFarPointLightsLimit) {
    // The smooth (shading-normal) sphere, and the bumpy sphere with its folds: roots by Gauss–Newton with a fixed w_L,
    // D∞ = |dω_L(u_1) × dω_L(u_2)| against the far light's ray-differential D/d_L².
    const solver::BoundaryMesh smooth = solver::build_boundary_mesh(test::geodesic_sphere_scene(8, 1.5, true), 0);
    const solver::BoundaryMesh bumpy = solver::build_boundary_mesh(test::bumpy_sphere_scene(1.5), 0);
    Rng rng(11, 0, 1);
    int roots = 0, bumpy_roots = 0;
    for (int k = 0; k < 120; ++k) {
        const glm::dvec3 w_l = upper_hemisphere(rng, 0.0);
        const glm::dvec3 dir = upper_hemisphere(rng, -1.0);
        const double depth = rng.next_double();
        std::vector<Connection> s = at_infinity(smooth, 0.9 * depth * dir, w_l);
        expect_limit(s, far_point(smooth, 0.9 * depth * dir, w_l), 2.0, "smooth sphere");
        std::vector<Connection> b = at_infinity(bumpy, 9.0 * depth * dir, w_l);
        expect_limit(b, far_point(bumpy, 9.0 * depth * dir, w_l), 21.0, "bumpy sphere");
        roots += int(s.size() + b.size());
        bumpy_roots += int(b.size());
        for (const Connection& c : s) EXPECT_FALSE(c.flat);
    }
    EXPECT_GT(roots, 120);
    EXPECT_GT(bumpy_roots, 60);  // the comparison was not vacuous on the curved mesh
}

TEST(DirectionalLight, RayDifferentialEqualsTheClosedFormOnAFlatFacet) {
    // §8.4's flat closed form from the ray differential with constant normals (dN = 0), as §8.7 item 2 for points.
    const glm::dvec3 n(0, 0, 1);
    const solver::SolverTriangle t = test::make_triangle({-3, -3, 0}, {3, -3, 0}, {0, 4, 0}, &n, &n, &n);
    Rng rng(3, 0, 1);
    for (double eta : {1.5, 2.42, 0.75}) {
        for (int k = 0; k < 100; ++k) {
            const glm::dvec3 w_l = upper_hemisphere(rng, 0.05);
            solver::TriangleQuery q = test::make_query({0.3, -0.2, -0.5 - rng.next_double()}, w_l, eta);
            q.l_at_infinity = true;
            glm::dvec3 p;
            uint32_t iterations = 0;
            if (!solver::solve_flat_plane(t, q, p, iterations)) {
                // No root only past the light side's critical angle (η < 1).
                EXPECT_LT(eta, 1.0);
                EXPECT_GE(std::sqrt(1 - w_l.z * w_l.z), eta - 1e-12);
                continue;
            }
            const glm::dvec3 w_v = glm::normalize(q.v - p);
            const double cos_l = w_l.z, cos_v = -w_v.z;
            EXPECT_NEAR(eta * std::sqrt(1 - cos_v * cos_v), std::sqrt(1 - cos_l * cos_l), 1e-12);
            const double rd =
                solver::effective_distance_ray_differential_at_infinity(t, p, w_v, w_l, glm::length(q.v - p), eta);
            EXPECT_NEAR(rd / solver::effective_distance_flat_at_infinity(cos_l, cos_v, eta), 1.0, 1e-9);
        }
    }
}

TEST(DirectionalLight, CullsAreConservative) {
    // The tree and every cull against testing every triangle with no cull: the same roots (method.md §6 holds with
    // θ_L = 0 and the spindle's cone from V).
    const solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::bumpy_sphere_scene(1.5), 0);
    SolverOptions none;
    none.use_tree = false;
    none.cull_sidedness = none.cull_critical = none.cull_spindle = none.cull_hcone = false;
    Rng rng(5, 0, 1);
    int roots = 0;
    for (int k = 0; k < 40; ++k) {
        const glm::dvec3 w_l = upper_hemisphere(rng, -0.5);
        const glm::dvec3 v = 9.0 * rng.next_double() * upper_hemisphere(rng, -1.0);
        std::vector<Connection> culled = at_infinity(mesh, v, w_l), all = at_infinity(mesh, v, w_l, none);
        test::RootMatch m = test::match_roots(
            [&] {
                std::vector<glm::dvec3> p;
                for (const Connection& c : all) p.push_back(c.p);
                return p;
            }(),
            [&] {
                std::vector<glm::dvec3> p;
                for (const Connection& c : culled) p.push_back(c.p);
                return p;
            }(),
            1e-7);
        EXPECT_EQ(m.missed, 0) << "receiver " << k;
        EXPECT_EQ(m.unmatched, 0) << "receiver " << k;
        roots += int(all.size());
    }
    EXPECT_GT(roots, 20);
}

TEST(DirectionalLight, IndexMatchedBoundaryIsTheStraightBeam) {
    // |η − 1| < ε_η: the ray from V along ω_L, D∞ = 1 (the beam keeps its cross-section), T = 1.
    const solver::BoundaryMesh mesh = solver::build_boundary_mesh(test::geodesic_sphere_scene(4, 1.0, false), 0);
    Rng rng(9, 0, 1);
    for (int k = 0; k < 50; ++k) {
        const glm::dvec3 w_l = upper_hemisphere(rng, 0.0);
        const glm::dvec3 v = 0.5 * rng.next_double() * upper_hemisphere(rng, -1.0);
        std::vector<Connection> cs = at_infinity(mesh, v, w_l);
        ASSERT_EQ(cs.size(), 1u);
        EXPECT_DOUBLE_EQ(cs[0].D, 1.0);
        EXPECT_NEAR(cs[0].transmittance, 1.0, 1e-12);
        EXPECT_NEAR(glm::dot(glm::normalize(cs[0].p - v), w_l), 1.0, 1e-9);
    }
}

}  // namespace snell
