// Taylor-model exclusion of roots on a sub-triangle (root_exclusion.h). The argument, step by step:
//
//  1. At a root h̃ = η w_V + w_L is parallel to N_s, so K(P) = h̃(P) × Ñ(P) = 0 (Ñ the unnormalised interpolated
//     normal). A root that accept_root accepts has |H + σN_s| < τ (residual_tolerance), hence
//     |K| = |h̃||Ñ||H × N_s| = |h̃||Ñ||(H + σN_s) × N_s| < (η + 1)·|Ñ|·τ. K has no normalisation in it, so its
//     curvature stays small where |h̃| is (water near normal incidence: |h̃| ≈ η − 1 = 0.33), unlike F's.
//  2. Taylor at the centroid c: K(c + h) = K(c) + J_K h + R with |R| ≤ ½ sup |K''[h, h]| over the segment. Ñ is
//     affine (Ñ'' = 0), so K'' = h̃'' × Ñ + 2 h̃' × Ñ', and |K''[h, h]| ≤ |h̃''[h, h]|·|Ñ| + 2|h̃'[h]||Ñ'[h]|.
//  3. For w = (X − P)/|X − P| moved by δ = P' in the plane: |w'| ≤ |δ|/d and |w''| = |δ|² sin γ sqrt(1 + 3cos²γ)/d²
//     (γ = angle(δ, w)), at most sqrt(4/3)|δ|²/d², and c²(4 − 3c²)|δ|²/d² with c = sin γ ≥ h/d_max once c² ≥ 2/3
//     (w makes the angle acos(h/d) with the plane). With d ≥ d_min over the set: |h̃'[h]| ≤ (η/d_V + 1/d_L)|Eh|,
//     |h̃''[h, h]| ≤ (η k_V/d_V² + k_L/d_L²)|Eh|², and |Eh| ≤ ρ_w (the set's world radius about c), |Ñ'[h]| ≤ ρ_n
//     (the largest |Ñ(corner) − Ñ(c)|, convex in h, so its maximum is at a corner).
//  4. The linear model's minimum over the sub-triangle (the Gauss–Newton point if it lies inside, else the edges)
//     less |J_K|·(the band's width in barycentrics), minus the remainder bound, above the tolerance of 1: excluded.
// Every bound carries slack for rounding (relative 1e-12, far above the ~1e-15 of these few operations).
#include "solver/root_exclusion.h"

#include "core/math.h"
#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snell::solver {

namespace {

/// Bound of |w''|·d²/|δ|² for w = unit(X − P), P moving in a plane that X lies h above, d ≤ d_max (step 3 above).
double unit_vector_curvature(double h, double d_max) {
    const double c2 = std::min(1.0, (h / d_max) * (h / d_max));
    return 1.000001 * std::sqrt(c2 >= 2.0 / 3.0 ? c2 * (4 - 3 * c2) : 4.0 / 3.0);
}

}  // namespace

TriangleShape triangle_shape(const SolverTriangle& t) {
    TriangleShape sh;
    const glm::dvec3 e[2] = {t.p1 - t.p0, t.p2 - t.p0};
    const glm::dvec3 dn[2] = {t.n1 - t.n0, t.n2 - t.n0};
    sh.twice_area = glm::length(glm::cross(e[0], e[1]));
    sh.longest = std::max({glm::length(e[0]), glm::length(e[1]), glm::length(t.p2 - t.p1)});
    sh.e_op = std::sqrt(glm::dot(e[0], e[0]) + glm::dot(e[1], e[1]));  // ≥ ‖[e1 e2]‖
    sh.n_op = std::sqrt(glm::dot(dn[0], dn[0]) + glm::dot(dn[1], dn[1]));
    const glm::dvec2 corners[3] = {{0, 0}, {1, 0}, {0, 1}}, cu(1.0 / 3.0, 1.0 / 3.0);
    for (const glm::dvec2& x : corners) {
        const glm::dvec2 h = x - cu;
        sh.rho_uv = std::max(sh.rho_uv, glm::length(h));
        sh.rho_w = std::max(sh.rho_w, glm::length(h.x * e[0] + h.y * e[1]));
        sh.rho_n = std::max(sh.rho_n, glm::length(h.x * dn[0] + h.y * dn[1]));
    }
    return sh;
}

namespace {

/// The first-order model of K about the sub-triangle's centroid and the bounds of the argument above.
struct TaylorModel {
    bool valid = false;
    glm::dvec2 cu{0.0};          ///< the centroid (parent barycentrics)
    glm::dvec3 k0{0.0}, jk[2];   ///< K(c) and ∂K/∂(u, v)
    double need = 0;             ///< what |K| must exceed over the set to exclude it: remainder + tolerance + slack
    double jacobian_spread = 0;  ///< bound on ‖J_K(x) − J_K(c)‖ over the set (operator norm, barycentric units)
};

TaylorModel taylor_model(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s,
                         const TriangleShape& shape) {
    TaylorModel m;
    const glm::dvec3 e[2] = {t.p1 - t.p0, t.p2 - t.p0};
    const glm::dvec3 dn[2] = {t.n1 - t.n0, t.n2 - t.n0};
    const glm::dvec2 cu = (s.a + s.b + s.c) / 3.0;
    const glm::dvec3 p = t.p0 + cu.x * e[0] + cu.y * e[1];
    // A light at infinity: d_L = ∞ and w_L fixed, so every 1/d_L and 1/d_L² term below is 0 (h_l is then ω_L·N_g,
    // used only for its sign and in unit_vector_curvature, whose result is divided by d_L² = ∞).
    const glm::dvec3 to_v = q.v - p, to_l = light_offset(q, p);
    const double dv_c = glm::length(to_v),
                 dl_c = q.l_at_infinity ? std::numeric_limits<double>::infinity() : glm::length(to_l);
    const double h_v = -glm::dot(q.v - t.p0, t.ng), h_l = glm::dot(light_offset(q, t.p0), t.ng);
    if (!(dv_c > 0) || !(dl_c > 0) || !(h_v > 0) || !(h_l > 0)) return m;
    const double inv_dv = 1 / dv_c, inv_dl = q.l_at_infinity ? 0.0 : 1 / dl_c;
    const glm::dvec3 w_v = to_v * inv_dv, w_l = q.l_at_infinity ? q.l : to_l * inv_dl;
    const glm::dvec3 h_tilde = q.eta * w_v + w_l;
    const glm::dvec3 n_tilde = t.n0 + cu.x * dn[0] + cu.y * dn[1];
    // K(c) and its Jacobian ∂K/∂s = ∂h̃/∂s × Ñ + h̃ × ∂Ñ/∂s (∂w/∂s = −(I − w wᵀ) e_s / d, as residual_jacobian).
    m.k0 = glm::cross(h_tilde, n_tilde);
    for (int i = 0; i < 2; ++i) {
        const glm::dvec3 dwv = (w_v * glm::dot(w_v, e[i]) - e[i]) * inv_dv;
        const glm::dvec3 dwl = (w_l * glm::dot(w_l, e[i]) - e[i]) * inv_dl;
        m.jk[i] = glm::cross(q.eta * dwv + dwl, n_tilde) + glm::cross(h_tilde, dn[i]);
    }

    // The edge band inside_owned accepts, w_i ≥ −β/h_i (h_i the altitude onto edge i), in barycentric units; β is
    // band_width's at the farthest point of the set from V.
    // The set's radii about its centroid: a split4 child is the parent shrunk by ½ about a point (the corner children)
    // or reflected through its centroid and shrunk by ½ (the middle one), so every depth-d sub-triangle has the
    // whole triangle's radii times 2^−d. Any other sub-triangle has them measured.
    const glm::dvec2 corners[3] = {s.a, s.b, s.c};
    const double scale = std::ldexp(1.0, -s.depth);
    double rho_uv2 = 0, rho_w = shape.rho_w * scale, rho_n = shape.rho_n * scale;
    for (const glm::dvec2& x : corners) rho_uv2 = std::max(rho_uv2, glm::dot(x - cu, x - cu));
    const double rho_uv = shape.rho_uv * scale;
    if (!(std::abs(rho_uv2 - rho_uv * rho_uv) <= 1e-12 * rho_uv2)) {
        rho_w = rho_n = 0;
        for (const glm::dvec2& x : corners) {
            const glm::dvec2 h = x - cu;
            rho_w = std::max(rho_w, glm::length(h.x * e[0] + h.y * e[1]));
            rho_n = std::max(rho_n, glm::length(h.x * dn[0] + h.y * dn[1]));
        }
    }
    rho_w *= 1 + 1e-15, rho_n *= 1 + 1e-15;  // the scaled radii carry a rounding or two
    const double twice_area = shape.twice_area, longest = shape.longest, e_op = shape.e_op, n_op = shape.n_op;
    if (!(twice_area > 0)) return m;
    const double beta_reach =
        dv_c + rho_w + e_op * 2.0;  // |V − P| over the set and a band of at most 2 (checked below)
    const double beta = 1.01 * std::max(q.eps_len, 10.0 * tol::gauss_newton * beta_reach);
    const double band_uv = 6.0 * beta * longest / twice_area;  // 2·Σ β/h_i ≥ the band's reach in (u, v)
    if (!(band_uv < 2.0)) return m;
    const double r_w = rho_w + e_op * band_uv, r_n = rho_n + n_op * band_uv;
    const double dv_min = std::max(h_v, dv_c - r_w), dl_min = std::max(h_l, dl_c - r_w);
    if (!(dv_min > 0) || !(dl_min > 0)) return m;
    const double d1 = q.eta / dv_min + 1 / dl_min;
    const double d2 = q.eta * unit_vector_curvature(h_v, dv_c + r_w) / (dv_min * dv_min) +
                      unit_vector_curvature(h_l, dl_c + r_w) / (dl_min * dl_min);
    const double n_max = 1 + 3 * band_uv;  // |Ñ| ≤ Σ|w_i| over the band
    const double remainder = 0.5 * (d2 * r_w * r_w * n_max + 2 * d1 * r_w * r_n);
    // The accepted residual: τ_F, or residual_tolerance's rounding floor with |P|, 1/d and 1/|h̃| at their bounds.
    const double h_min = std::max(std::abs(q.eta - 1), glm::length(h_tilde) - d1 * r_w);
    if (!(h_min > 0)) return m;
    const double p_mag = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + r_w;
    const double tau = std::max(tol::gauss_newton, 16 * std::numeric_limits<double>::epsilon() * p_mag * d1 / h_min);
    const double jk_norm = std::sqrt(glm::dot(m.jk[0], m.jk[0]) + glm::dot(m.jk[1], m.jk[1]));
    m.need =
        remainder + (q.eta + 1) * n_max * tau + jk_norm * band_uv + 1e-12 * (1 + glm::length(m.k0) + jk_norm * rho_uv);
    // J_K(x) − J_K(c) = ∫ K''[x − c, ·]: |K''[a, b]| ≤ |h̃''[a, b]||Ñ| + |h̃'[a]||Ñ'[b]| + |h̃'[b]||Ñ'[a]|, the quadratic
    // bounds of step 3 holding for the symmetric bilinear form too (its norm is that of its quadratic form).
    m.jacobian_spread = d2 * r_w * e_op * n_max + d1 * (r_w * n_op + e_op * r_n);
    m.cu = cu;
    m.valid = true;
    return m;
}

}  // namespace

bool excludes_roots(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s) {
    return excludes_roots(t, q, s, triangle_shape(t));
}

bool at_most_one_root(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s) {
    return at_most_one_root(t, q, s, triangle_shape(t));
}

bool excludes_roots(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, const TriangleShape& shape) {
    const TaylorModel m = taylor_model(t, q, s, shape);
    if (!m.valid) return false;
    const glm::dvec3& k0 = m.k0;
    const glm::dvec3* jk = m.jk;
    const glm::dvec2 cu = m.cu;
    const double need = m.need;
    const double need2 = need * need;
    if (!(glm::dot(k0, k0) > need2)) return false;  // |K(c)| bounds the linear model's minimum from above

    // Minimum of |K(c) + J_K (x − c)| over the sub-triangle: where the unconstrained (Gauss–Newton) minimiser may lie
    // inside, the global minimum |K(c)·n̂| (n̂ ⊥ both columns of J_K), a lower bound; else the smallest over the
    // three edges (a convex function's minimum over a polygon lies on its boundary when its minimiser is outside).
    // A near-singular model (a fold) makes no claim.
    const glm::dvec3 normal = glm::cross(jk[0], jk[1]);
    const double normal2 = glm::dot(normal, normal);
    const double a = glm::dot(jk[0], jk[0]), b = glm::dot(jk[0], jk[1]), c = glm::dot(jk[1], jk[1]);
    if (!(normal2 > 1e-16 * a * c)) return false;
    const double det = a * c - b * b;
    const double g1 = glm::dot(jk[0], k0), g2 = glm::dot(jk[1], k0);
    const glm::dvec2 x = cu - glm::dvec2(c * g1 - b * g2, a * g2 - b * g1) / det;
    {
        // x in the sub-triangle's barycentrics, inside up to a margin that covers the rounding of x (cond ≤ 1e8).
        const glm::dvec2 e1 = s.b - s.a, e2 = s.c - s.a, d = x - s.a;
        const double sd = e1.x * e2.y - e1.y * e2.x;
        const double inv_sd = 1 / sd;
        const double bs = (d.x * e2.y - d.y * e2.x) * inv_sd, bt = (e1.x * d.y - e1.y * d.x) * inv_sd;
        const double margin = 1e-6;
        const double kn = glm::dot(k0, normal);
        if (!(bs < -margin || bt < -margin || bs + bt > 1 + margin)) return kn * kn > need2 * normal2;
    }
    auto model = [&](const glm::dvec2& y) { return k0 + (y.x - cu.x) * jk[0] + (y.y - cu.y) * jk[1]; };
    const glm::dvec2 corners[3] = {s.a, s.b, s.c};
    for (int i = 0; i < 3; ++i) {
        const glm::dvec2 xa = corners[i], xb = corners[(i + 1) % 3];
        const glm::dvec3 fa = model(xa), d = (xb.x - xa.x) * jk[0] + (xb.y - xa.y) * jk[1];
        const double dd = glm::dot(d, d);
        const double tt = dd > 0 ? std::clamp(-glm::dot(fa, d) / dd, 0.0, 1.0) : 0.0;
        const glm::dvec3 f = fa + tt * d;
        if (!(glm::dot(f, f) > need2)) return false;
    }
    return true;
}

bool at_most_one_root(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s,
                      const TriangleShape& shape) {
    const TaylorModel m = taylor_model(t, q, s, shape);
    if (!m.valid) return false;
    // σ_min(J_K(c))² = det/λ_max of the 2×2 Gram matrix (det from the cross product, free of cancellation).
    const double a = glm::dot(m.jk[0], m.jk[0]), c = glm::dot(m.jk[1], m.jk[1]), b = glm::dot(m.jk[0], m.jk[1]);
    const glm::dvec3 cr = glm::cross(m.jk[0], m.jk[1]);
    const double lambda_max = 0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    if (!(lambda_max > 0)) return false;
    const double sigma_min = std::sqrt(glm::dot(cr, cr) / lambda_max);
    // |K(x) − K(y)| ≥ (σ_min − spread)|x − y|: K is one-to-one on the set, so it has one zero there at most.
    return sigma_min * (1 - 1e-9) > m.jacobian_spread + 1e-12 * std::sqrt(a + c);
}

}  // namespace snell::solver
