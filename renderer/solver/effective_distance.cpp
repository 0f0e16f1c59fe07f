// Effective distance (method.md §8.2–§8.3).
#include "solver/effective_distance.h"

#include "core/math.h"

#include <cmath>

namespace snell::solver {

double effective_distance_flat(double d_v, double d_l, double cos_l, double cos_v, double eta) {
    // Sagittal width per unit angle times tangential width (an angle change at V moves P by d_V/cos θ_V and
    // turns the outgoing ray by η cos θ_V / cos θ_L).
    return (d_v + eta * d_l) * ((cos_l / cos_v) * d_v + (cos_v / cos_l) * eta * d_l);
}

namespace {

/// The two backward ray differentials of §8.3 at the root, for an orthonormal pair u_1, u_2 ⊥ w_v: the change dP of
/// the boundary point and dω_L of the outgoing direction per unit change of the backward ray's direction.
void ray_differentials(const SolverTriangle& t, const glm::dvec3& p, const glm::dvec3& w_v, const glm::dvec3& w_l,
                       double d_v, double eta, glm::dvec3 dp_out[2], glm::dvec3 dwl_out[2]) {
    const glm::dvec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double gdet = g11 * g22 - g12 * g12;
    glm::dvec2 uv;
    {
        glm::dvec3 d = p - t.p0;
        double r1 = glm::dot(d, e1), r2 = glm::dot(d, e2);
        uv = {(g22 * r1 - g12 * r2) / gdet, (g11 * r2 - g12 * r1) / gdet};
    }
    const glm::dvec3 n_tilde = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
    const double n_len = glm::length(n_tilde);
    const glm::dvec3 n_s = n_tilde / n_len;
    const double c_l = glm::dot(w_l, n_s);
    const double c_v = glm::dot(w_v, n_s);  // signed: < 0
    const double mu = c_l + eta * c_v;      // h̃·N_s
    const double wv_ng = glm::dot(w_v, t.ng);
    // Any orthonormal pair perpendicular to w_v gives the same D (a general basis, valid at normal incidence).
    glm::dvec3 u_axes[2];
    orthonormal_basis(w_v, u_axes[0], u_axes[1]);
    for (int k = 0; k < 2; ++k) {
        const glm::dvec3& u = u_axes[k];
        // 1. the backward ray (direction −w_v perturbed by u) cut with the triangle plane
        glm::dvec3 dp = d_v * (u - (glm::dot(u, t.ng) / wv_ng) * w_v);
        // 2. barycentric change, 3.–4. normal change projected off N_s
        double r1 = glm::dot(dp, e1), r2 = glm::dot(dp, e2);
        double du = (g22 * r1 - g12 * r2) / gdet, dv = (g11 * r2 - g12 * r1) / gdet;
        glm::dvec3 dn_tilde = du * (t.n1 - t.n0) + dv * (t.n2 - t.n0);
        glm::dvec3 dn = (dn_tilde - n_s * glm::dot(n_s, dn_tilde)) / n_len;
        // 5.–6. differentiate w_l = −η w_v + μ N_s with μ fixed by |w_l| = 1 (dw_v = −u)
        double dmu = eta * (mu / c_l) * (-glm::dot(u, n_s) + glm::dot(w_v, dn));
        dp_out[k] = dp;
        dwl_out[k] = eta * u + dmu * n_s + mu * dn;
    }
}

}  // namespace

double effective_distance_ray_differential(const SolverTriangle& t, const glm::dvec3& p, const glm::dvec3& w_v,
                                           const glm::dvec3& w_l, double d_v, double d_l, double eta) {
    glm::dvec3 dp[2], dwl[2], delta[2];
    ray_differentials(t, p, w_v, w_l, d_v, eta, dp, dwl);
    // 7. the outgoing ray's displacement perpendicular to w_l at distance d_L beyond P
    for (int k = 0; k < 2; ++k) delta[k] = dp[k] - glm::dot(dp[k], w_l) * w_l + d_l * dwl[k];
    return glm::length(glm::cross(delta[0], delta[1]));
}

// A light at infinity (method.md §8.4). Take a point light at distance R along ω_L with I = E·R², which gives the
// beam's irradiance E at the medium as R → ∞. Its D of §8.1 is |Δ(u_1) × Δ(u_2)| with Δ = dP⊥ + d_L·dω_L, and d_L/R →
// 1: D/R² → |dω_L(u_1) × dω_L(u_2)| =: D∞, since dP and dω_L do not depend on d_L (the root P and w_L tend to their
// at-infinity values, which the solver finds directly). The irradiance T·η²·I/D → T·η²·E/D∞: no 1/d² from the light
// and the boundary's focusing, dω_L, kept. On a flat facet (dN = 0) dω_L = η u + dμ N with
// dμ = −η (μ/c_L)(u·N), and |dω_L(u_1) × dω_L(u_2)| = η²·cos θ_V/cos θ_L, which is the d_L² coefficient of §8.2's
// D = (d_V + η d_L)((c_L/c_V) d_V + (c_V/c_L) η d_L): E = T·E·cos θ_L/cos θ_V, the beam's flux per area of the facet
// (E cos θ_L, times T) spread over the refracted beam's cross-section per area (cos θ_V).
double effective_distance_flat_at_infinity(double cos_l, double cos_v, double eta) { return eta * eta * cos_v / cos_l; }

double effective_distance_ray_differential_at_infinity(const SolverTriangle& t, const glm::dvec3& p,
                                                       const glm::dvec3& w_v, const glm::dvec3& w_l, double d_v,
                                                       double eta) {
    glm::dvec3 dp[2], dwl[2];
    ray_differentials(t, p, w_v, w_l, d_v, eta, dp, dwl);
    return glm::length(glm::cross(dwl[0], dwl[1]));
}

}  // namespace snell::solver
