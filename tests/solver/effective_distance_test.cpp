// The effective distance D of method.md §8 against the unit tests of §8.7: η = 1, closed form versus ray
// differential, light-side solid angle by finite differences, a refract-and-propagate trace with interpolated
// normals, and energy conservation under a flat interface.
#include "core/math.h"
#include "core/optics.h"
#include "core/rng.h"
#include "solver/connect.h"
#include "solver/effective_distance.h"
#include "solver/triangle_solve.h"
#include "tests/support/solver_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

namespace snell {

namespace {

double uniform(Rng& rng, double a, double b) { return a + (b - a) * rng.next_double(); }

glm::dvec3 random_unit(Rng& rng) {
    double z = uniform(rng, -1, 1), phi = uniform(rng, 0, 2 * k_pi), r = std::sqrt(1 - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Solid angle of the spherical triangle (a, b, c) of unit vectors (Van Oosterom & Strackee 1983), written here
/// independently of the solver's copy. The triple product is formed from the differences, a·((b − a)×(c − a)):
/// for nearly parallel vectors a·(b×c) is second order and cancels to ~1e-16 absolute, which was 1e-2 relative
/// for the ~1e-14 sr cones below.
double solid_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    double num = glm::dot(a, glm::cross(b - a, c - a));
    double den = 1 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(a, c);
    return 2 * std::atan2(std::abs(num), den);
}

/// A flat configuration in a random plane through the origin (normal n): V at depth h_V, L at height h_L, their
/// feet d apart (the ranges of §3.4, d ≥ 0.05 to stay off normal incidence where the plane of V, L, n is undefined).
struct FlatConfig {
    glm::dvec3 n, v, l;
    double h_v, h_l, d;
    glm::dvec3 t;  ///< unit, from V's foot towards L's foot
};

FlatConfig random_flat(Rng& rng) {
    FlatConfig c;
    c.n = random_unit(rng);
    glm::dvec3 a, b;
    orthonormal_basis(c.n, a, b);
    c.h_v = uniform(rng, 0.01, 3), c.h_l = uniform(rng, 0.01, 10), c.d = uniform(rng, 0.05, 10);
    double phi = uniform(rng, 0, 2 * k_pi);
    c.t = std::cos(phi) * a + std::sin(phi) * b;
    // Draws sequenced in GCC's order (right to left; C++ leaves it unspecified and clang goes left to right).
    double fb = uniform(rng, -1, 1), fa = uniform(rng, -1, 1);
    glm::dvec3 foot = fa * a + fb * b;
    c.v = foot - c.h_v * c.n;
    c.l = foot + c.d * c.t + c.h_l * c.n;
    return c;
}

/// The plane's refraction point for receiver `v` (any point below the plane) and light `l`, independent of the
/// solver: bisection to rounding on η sin θ_V = sin θ_L along the line of the feet (§3.1, f increasing).
glm::dvec3 plane_root(const glm::dvec3& n, const glm::dvec3& v, const glm::dvec3& l, double eta) {
    double h_v = -glm::dot(v, n), h_l = glm::dot(l, n);
    glm::dvec3 fv = v + h_v * n, fl = l - h_l * n;
    double d = glm::length(fl - fv);
    glm::dvec3 t = (fl - fv) / d;
    double lo = 0, hi = d;
    for (int k = 0; k < 200 && hi - lo > 0; ++k) {
        double x = 0.5 * (lo + hi);
        double f = eta * x / std::hypot(x, h_v) - (d - x) / std::hypot(d - x, h_l);
        (f > 0 ? hi : lo) = x;
        if (x == lo && x == hi) break;
    }
    return fv + 0.5 * (lo + hi) * t;
}

}  // namespace

TEST(EffectiveDistance, EtaOneGivesSquaredPathLength) {
    // §8.7 (1): with η = 1 the path is straight and D = (d_V + d_L)², for the closed form and, whatever the
    // normals do, for the ray differential (μ = 0 and dω_L = u).
    Rng rng(1, 0, 8);
    for (int i = 0; i < 2000; ++i) {
        test::ShadingConfig c = test::random_shading_config(rng, 1.0, 0.1, 1.0, 0.05, 3.0);
        double uv_y = uniform(rng, 0.05, 0.35), uv_x = uniform(rng, 0.05, 0.6);  // GCC's order, as in random_flat
        glm::dvec2 uv(uv_x, uv_y);
        glm::dvec3 p = c.t.p0 + uv.x * (c.t.p1 - c.t.p0) + uv.y * (c.t.p2 - c.t.p0);
        glm::dvec3 n = glm::normalize((1 - uv.x - uv.y) * c.t.n0 + uv.x * c.t.n1 + uv.y * c.t.n2);
        double ty = uniform(rng, -0.5, 0.5), tx = uniform(rng, -0.5, 0.5);
        glm::dvec3 w_l = glm::normalize(n + glm::dvec3(tx, ty, 0));
        double d_v = uniform(rng, 0.05, 3), d_l = uniform(rng, 0.5, 10), cos_l = glm::dot(w_l, n);
        double expected = (d_v + d_l) * (d_v + d_l);
        // Relative 1e-12: a handful of roundings on quantities of order one.
        EXPECT_NEAR(solver::effective_distance_flat(d_v, d_l, cos_l, cos_l, 1.0) / expected, 1.0, 1e-12);
        double rd = solver::effective_distance_ray_differential(c.t, p, -w_l, w_l, d_v, d_l, 1.0);
        EXPECT_NEAR(rd / expected, 1.0, 1e-12);
    }
}

TEST(EffectiveDistance, FlatClosedFormMatchesRayDifferential) {
    // §8.7 (2): on flat triangles §8.2 equals §8.3 to 1e-6 relative (the spec's bound; they agree to rounding).
    Rng rng(2, 0, 8);
    double worst = 0;
    int n = 0;
    for (double eta : {1.33, 1.5, 2.42, 1 / 1.33})
        for (int i = 0; i < 2500; ++i) {
            FlatConfig c = random_flat(rng);
            glm::dvec3 a, b;
            orthonormal_basis(c.n, a, b);
            solver::SolverTriangle t = test::make_triangle(-100.0 * a - 100.0 * b, 100.0 * a - 100.0 * b, 100.0 * b);
            ASSERT_GT(glm::dot(t.ng, c.n), 0.999);
            glm::dvec3 p;
            uint32_t iterations;
            ASSERT_TRUE(solver::solve_flat_plane(t, test::make_query(c.v, c.l, eta, 10.0), p, iterations));
            double d_v = glm::length(c.v - p), d_l = glm::length(c.l - p);
            glm::dvec3 w_v = (c.v - p) / d_v, w_l = (c.l - p) / d_l;
            double closed = solver::effective_distance_flat(d_v, d_l, glm::dot(w_l, t.ng), -glm::dot(w_v, t.ng), eta);
            double rd = solver::effective_distance_ray_differential(t, p, w_v, w_l, d_v, d_l, eta);
            ASSERT_TRUE(std::isfinite(closed) && closed > 0);
            worst = std::max(worst, std::abs(rd / closed - 1));
            ++n;
        }
    std::printf("flat: closed form vs ray differential, %d configurations, worst relative difference %.2e\n", n, worst);
    EXPECT_LT(worst, 1e-6);
}

TEST(EffectiveDistance, FlatEtaSquaredOverDMatchesLightSolidAngle) {
    // §8.7 (3): η²/D = dΩ_L/dA_V, the solid angle at L of the rays that reach a small receiver patch ⊥ w_v
    // around V, per unit patch area. Each patch corner is re-solved independently (bisection to rounding).
    Rng rng(3, 0, 8);
    double worst = 0;
    int n = 0;
    for (double eta : {1.33, 1.5, 2.42, 1 / 1.33})
        for (int i = 0; i < 500; ++i) {
            FlatConfig c = random_flat(rng);
            glm::dvec3 p = plane_root(c.n, c.v, c.l, eta);
            double d_v = glm::length(c.v - p), d_l = glm::length(c.l - p);
            glm::dvec3 w_v = (c.v - p) / d_v, w_l = (c.l - p) / d_l;
            double cos_l = glm::dot(w_l, c.n), cos_v = -glm::dot(w_v, c.n);
            // A square of half-side a = 1e-5·d_V·cos θ_L centred on V. Near grazing the map V → w_l bends on the
            // scale d_V·cos²θ_L (dθ_L/dθ_V = η cos θ_V/cos θ_L blows up), giving a centred-difference error
            // ~(1e-5/cos θ_L)², while rounding in the corner roots (~1e-16·d) costs ~1e-16/(1e-5·cos²θ_L); both
            // stay ≤ 1e-6 for cos θ_L ≥ 0.01. Grazing itself is HardCases.GrazingExitNearCritical.
            if (cos_l < 0.01) continue;
            double D = solver::effective_distance_flat(d_v, d_l, cos_l, cos_v, eta);
            glm::dvec3 u1, u2;
            orthonormal_basis(w_v, u1, u2);
            const double a = 1e-5 * d_v * cos_l;
            glm::dvec3 dir[4];
            const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
            for (int k = 0; k < 4; ++k) {
                glm::dvec3 vk = c.v + a * (sx[k] * u1 + sy[k] * u2);
                dir[k] = glm::normalize(plane_root(c.n, vk, c.l, eta) - c.l);  // from L towards the corner's root
            }
            double omega = solid_angle(dir[0], dir[1], dir[2]) + solid_angle(dir[0], dir[2], dir[3]);
            double ratio = (omega / (4 * a * a)) / (eta * eta / D);
            worst = std::max(worst, std::abs(ratio - 1));
            ++n;
        }
    std::printf("flat: η²/D vs finite-difference dΩ_L/dA_V, %d configurations, worst relative difference %.2e\n", n,
                worst);
    EXPECT_GT(n, 1900);  // 2000 drawn; about 1% fall below cos θ_L = 0.01
    EXPECT_LT(worst, 1e-5);
}

TEST(EffectiveDistance, ShadingRayDifferentialMatchesRefractAndPropagateTrace) {
    // §8.7 (4): from V, trace towards P with the direction tilted by ±ε along u ⊥ w_v, hit the triangle plane,
    // refract (η → 1) through the INTERPOLATED normal there, propagate d_L, and measure the spread ⊥ w_l.
    Rng rng(4, 0, 8);
    double worst = 0;
    int n = 0;
    for (double eta : {1.33, 1.5, 2.42, 1 / 1.33})
        for (int i = 0; i < 800; ++i) {
            test::ShadingConfig c = test::random_shading_config(rng, eta, 0.1, 1.0, 0.05, 3.0);
            std::vector<solver::Root> roots;
            solver::SolverStats stats;
            solver::solve_triangle(c.t, c.q, solver::SolverOptions{}, roots, stats);
            for (const solver::Root& r : roots) {
                double d_v = glm::length(c.q.v - r.p), d_l = glm::length(c.q.l - r.p);
                glm::dvec3 w_v = (c.q.v - r.p) / d_v, w_l = (c.q.l - r.p) / d_l;
                double D = solver::effective_distance_ray_differential(c.t, r.p, w_v, w_l, d_v, d_l, eta);
                auto trace = [&](const glm::dvec3& d, glm::dvec3& out_dir) {
                    double s = glm::dot(c.t.p0 - c.q.v, c.t.ng) / glm::dot(d, c.t.ng);
                    glm::dvec3 hit = c.q.v + s * d;
                    glm::dvec2 uv = solver::barycentrics(c.t, hit);
                    glm::dvec3 ns = glm::normalize((1 - uv.x - uv.y) * c.t.n0 + uv.x * c.t.n1 + uv.y * c.t.n2);
                    double cos_t = 0;
                    if (fresnel_dielectric(-glm::dot(d, -ns), eta, 1.0, cos_t) >= 1.0) return false;
                    out_dir = refract_direction(d, -ns, eta, 1.0, cos_t);  // -ns faces the inside, where d comes from
                    return true;
                };
                glm::dvec3 dir0;
                ASSERT_TRUE(trace(-w_v, dir0));
                // The unperturbed trace must retrace the root's own path (the root is polished to ~1e-15).
                ASSERT_LT(glm::length(dir0 - w_l), 1e-8);
                glm::dvec3 u[2], delta[2];
                orthonormal_basis(w_v, u[0], u[1]);
                // The centred difference errs by ~(ε/cos²θ_L)² (near grazing the refracted direction bends on that
                // angular scale) and rounding by ~1e-16/(ε·cos²θ_L): ε = 1e-5·cos θ_L keeps both ≤ 1e-7 for
                // cos θ_L ≥ 0.03 (grazing itself is HardCases.GrazingExitNearCritical).
                const glm::dvec3 ns =
                    glm::normalize((1 - r.uv.x - r.uv.y) * c.t.n0 + r.uv.x * c.t.n1 + r.uv.y * c.t.n2);
                const double cos_l = glm::dot(w_l, ns);
                if (cos_l < 0.03) continue;
                const double eps = 1e-5 * cos_l;
                bool ok = true;
                for (int k = 0; k < 2; ++k) {
                    glm::dvec3 q[2];
                    for (int s = 0; s < 2; ++s) {
                        glm::dvec3 d = glm::normalize(-w_v + (s == 0 ? eps : -eps) * u[k]), out(0.0);
                        double hit_s = glm::dot(c.t.p0 - c.q.v, c.t.ng) / glm::dot(d, c.t.ng);
                        ok = ok && trace(d, out);
                        q[s] = c.q.v + hit_s * d + d_l * out;
                    }
                    glm::dvec3 dq = (q[0] - q[1]) / (2 * eps);
                    delta[k] = dq - glm::dot(dq, w_l) * w_l;
                }
                if (!ok) continue;  // a perturbed ray hit TIR: the root sits on the critical angle
                double fd = glm::length(glm::cross(delta[0], delta[1]));
                worst = std::max(worst, std::abs(fd / D - 1));
                ++n;
            }
        }
    std::printf(
        "shading: ray-differential D vs refract-and-propagate trace, %d roots, worst relative difference %.2e\n", n,
        worst);
    EXPECT_GT(n, 300);       // the generator's yield: ~400 roots with cos θ_L ≥ 0.03
    EXPECT_LT(worst, 1e-6);  // the spec measured 7 digits; 2.4e-7 here
}

TEST(EffectiveDistance, EnergyUnderFlatInterfaceIsTheTransmittedFlux) {
    // §8.7 (5): a unit-intensity point light at height h_L over the plane z = 0, the medium below. The flux
    // through a horizontal receiver disc of radius R at depth z_r, ∫ E·cos θ dA with E = T·η²·I/D from the solver,
    // must equal the flux the light sends into the cone that reaches the disc, 2π I ∫₀^{θ_L(R)} T(θ) sin θ dθ:
    // the rays refracted to the disc's rim leave L at θ_L(R), and every tube of rays keeps its flux.
    const double h_l = 1.3, z_r = 0.8, radius = 12.0;
    for (double eta : {1.33, 1.5, 2.42}) {
        const solver::BoundaryMesh mesh =
            test::triangle_mesh({test::make_triangle({-1000, -1000, 0}, {1000, -1000, 0}, {0, 1000, 0})}, eta);
        const glm::dvec3 light(0, 0, h_l);
        auto receiver_flux_density = [&](double rho, double* theta_l) {
            std::vector<solver::Connection> cs;
            solver::SolverStats stats;
            solver::find_connections(mesh, {rho, 0, -z_r}, light, solver::SolverOptions{}, cs, stats);
            EXPECT_EQ(cs.size(), 1u);
            if (cs.empty()) return 0.0;
            const solver::Connection& c = cs[0];
            if (theta_l) *theta_l = std::acos(c.cos_l);
            return c.transmittance * eta * eta / c.D * c.cos_v * 2 * k_pi * rho;  // E·cos θ_V·2πρ
        };
        // Composite Simpson on [0, R] and [0, θ_L(R)]: both integrands are smooth, so the error falls like
        // panels⁻⁴; 2000 and 4000 panels must agree to 1e-9, which bounds the quadrature error far below the
        // 1e-6 asserted for the physics.
        auto simpson = [](auto f, double a, double b, int panels) {
            double h = (b - a) / panels, sum = f(a) + f(b);
            for (int i = 1; i < panels; ++i) sum += f(a + i * h) * (i % 2 ? 4 : 2);
            return sum * h / 3;
        };
        double theta_max = 0;
        receiver_flux_density(radius, &theta_max);
        auto transmitted_density = [&](double theta) {
            double cos_l = std::cos(theta), cos_v = std::sqrt(1 - std::sin(theta) * std::sin(theta) / (eta * eta));
            return 2 * k_pi * fresnel_transmittance_connection(cos_l, cos_v, eta) * std::sin(theta);
        };
        auto at_receiver = [&](double rho) { return receiver_flux_density(rho, nullptr); };
        double received = simpson(at_receiver, 0, radius, 4000);
        double received_coarse = simpson(at_receiver, 0, radius, 2000);
        double transmitted = simpson(transmitted_density, 0, theta_max, 4000);
        std::printf("η %.2f: disc of radius %.0f receives %.9f, the cone θ_L ≤ %.2f° transmits %.9f\n", eta, radius,
                    received, theta_max * 180 / k_pi, transmitted);
        EXPECT_NEAR(received_coarse / received, 1.0, 1e-9);
        EXPECT_NEAR(received / transmitted, 1.0, 1e-6);
        EXPECT_GT(theta_max, 1.3);  // the disc must reach grazing light (θ_L > 75°) for the test to mean much
    }
}

}  // namespace snell
