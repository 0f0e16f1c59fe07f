// One-triangle solves (method.md §3–§5.2, §4.7).
#include "solver/triangle_solve.h"

#include "core/math.h"
#include "solver/krawczyk.h"
#include "solver/root_exclusion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snell::solver {

double band_width(const TriangleQuery& q, const glm::dvec3& p) {
    return std::max(q.eps_len, 10.0 * tol::gauss_newton * glm::length(q.v - p));
}

double residual_tolerance(const TriangleQuery& q, const Residual& r) {
    // Moving P by one rounding unit ε|P| turns w_V by ε|P|/d_V (and w_L by ε|P|/d_L), and H by that over |h̃|.
    // With V (or L) within ~1e-6·|P| of the surface this floor exceeds τ_F and Gauss–Newton stalled short of it,
    // so no root was found at all (hard_cases_geometry_test.cpp, VCloseToBoundary and LCloseToBoundary). 16 ulps
    // cover the handful of roundings in P, w_V, w_L and the normalisations; elsewhere the floor is ≪ τ_F.
    const double p_mag = std::max({std::abs(r.p.x), std::abs(r.p.y), std::abs(r.p.z)});
    const double floor = 16 * std::numeric_limits<double>::epsilon() * p_mag * (q.eta / r.d_v + 1 / r.d_l) / r.h_len;
    return std::max(tol::gauss_newton, floor);
}

glm::dvec3 effective_receiver(const SolverTriangle& t, const glm::dvec3& v, double eps_len) {
    double h_v = -glm::dot(v - t.p0, t.ng);
    if (std::abs(h_v) >= eps_len) return v;
    return v - (2 * eps_len - h_v) * t.ng;
}

glm::dvec2 barycentrics(const SolverTriangle& t, const glm::dvec3& p) {
    glm::dvec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, d = p - t.p0;
    double a = glm::dot(e1, e1), b = glm::dot(e1, e2), c = glm::dot(e2, e2);
    double r1 = glm::dot(d, e1), r2 = glm::dot(d, e2);
    double det = a * c - b * b;
    if (!(std::abs(det) > 0)) return {1e300, 1e300};
    return {(c * r1 - b * r2) / det, (a * r2 - b * r1) / det};
}

glm::dvec2 straight_line_seed(const SolverTriangle& t, const TriangleQuery& q) {
    // The line from V towards the light: to L, or along ω_L for a light at infinity.
    const glm::dvec3 to_l = light_offset(q, q.v);
    double denom = glm::dot(to_l, t.ng);  // h_V + h_L (or ω_L·N_g) > 0 after the plane sidedness test
    double s = denom != 0 ? glm::dot(t.p0 - q.v, t.ng) / denom : 0.5;
    return barycentrics(t, q.v + s * to_l);
}

bool inside_owned(const SolverTriangle& t, const glm::dvec2& uv, double beta) {
    double w[3] = {1.0 - uv.x - uv.y, uv.x, uv.y};
    double twice_area = glm::length(glm::cross(t.p1 - t.p0, t.p2 - t.p0));
    double edge_len[3] = {glm::length(t.p2 - t.p1), glm::length(t.p2 - t.p0), glm::length(t.p1 - t.p0)};
    int band[3], n_band = 0;
    for (int i = 0; i < 3; ++i) {
        double dist = w[i] * twice_area / edge_len[i];  // signed distance to the line of edge i
        if (dist < -beta) return false;
        if (dist <= beta) band[n_band++] = i;
    }
    if (n_band == 0) return true;
    if (n_band == 1) return (t.owns_edge >> band[0]) & 1u;
    if (n_band == 2) {
        int vertex = 3 - band[0] - band[1];  // the two edges meet at the remaining vertex
        return (t.owns_vertex >> vertex) & 1u;
    }
    return t.owns_vertex != 0;  // a triangle smaller than the band: any owned vertex claims it
}

Residual evaluate_residual(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv) {
    Residual r;
    r.p = t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
    glm::dvec3 to_v = q.v - r.p, to_l = light_offset(q, r.p);
    r.d_v = glm::length(to_v);
    r.d_l = q.l_at_infinity ? std::numeric_limits<double>::infinity() : glm::length(to_l);
    if (!(r.d_v > q.eps_len) || !(r.d_l > q.eps_len)) return r;
    r.w_v = to_v / r.d_v;
    r.w_l = q.l_at_infinity ? q.l : to_l / r.d_l;
    r.h_tilde = q.eta * r.w_v + r.w_l;
    r.h_len = glm::length(r.h_tilde);
    r.n_tilde = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
    r.n_len = glm::length(r.n_tilde);
    if (!(r.h_len > tol::small_vector) || !(r.n_len > tol::small_vector)) return r;
    r.n_s = r.n_tilde / r.n_len;
    r.f = r.h_tilde / r.h_len + q.sigma * r.n_s;
    r.valid = true;
    return r;
}

void residual_jacobian(const SolverTriangle& t, const TriangleQuery& q, const Residual& r, glm::dvec3& du,
                       glm::dvec3& dv) {
    const glm::dvec3 e[2] = {t.p1 - t.p0, t.p2 - t.p0};
    const glm::dvec3 n[2] = {t.n1 - t.n0, t.n2 - t.n0};
    const glm::dvec3 h = r.h_tilde / r.h_len;
    glm::dvec3 out[2];
    for (int s = 0; s < 2; ++s) {
        // ∂w/∂s = −(I − w wᵀ) e_s / d for both legs; H and N_s differentiate as normalisations.
        glm::dvec3 dwv = -(e[s] - r.w_v * glm::dot(r.w_v, e[s])) / r.d_v;
        // A light at infinity: w_L does not move with P.
        glm::dvec3 dwl = q.l_at_infinity ? glm::dvec3(0.0) : -(e[s] - r.w_l * glm::dot(r.w_l, e[s])) / r.d_l;
        glm::dvec3 dht = q.eta * dwv + dwl;
        glm::dvec3 dh = (dht - h * glm::dot(h, dht)) / r.h_len;
        glm::dvec3 dn = (n[s] - r.n_s * glm::dot(r.n_s, n[s])) / r.n_len;
        out[s] = dh + q.sigma * dn;
    }
    du = out[0], dv = out[1];
}

namespace {

/// §3 with the light at infinity (method.md §8.4): sin θ_L = |ω_L,t| is fixed, so f(x) = η x/sqrt(x² + h_V²) − sin θ_L
/// along the tangential direction of ω_L from V's foot, and f = 0 has the closed form x = h_V sin θ_L/sqrt(η² − sin²
/// θ_L) (the limit of the point light's root as L recedes along ω_L). No root when η ≤ sin θ_L: for η < 1 the light is
/// past the critical angle of the light side (θ_L > θ_L,max).
bool solve_flat_plane_at_infinity(const SolverTriangle& t, const TriangleQuery& q, glm::dvec3& p) {
    const double cos_l = glm::dot(q.l, t.ng);
    if (!(cos_l > tol::grazing)) return false;  // light below or grazing the plane: T → 0 (§8.5)
    double h_v = -glm::dot(q.v - t.p0, t.ng);
    if (!(h_v > -q.eps_len)) return false;  // V above the plane: wrong side (S4)
    const glm::dvec3 v = effective_receiver(t, q.v, q.eps_len);
    h_v = -glm::dot(v - t.p0, t.ng);
    const glm::dvec3 v_foot = v + h_v * t.ng;
    const glm::dvec3 tangential = q.l - cos_l * t.ng;
    const double sin_l = glm::length(tangential);
    if (!(sin_l > 1e-300)) {  // normal incidence
        p = v_foot;
        return true;
    }
    const double rest = q.eta * q.eta - sin_l * sin_l;
    if (!(rest > 0)) return false;
    p = v_foot + (h_v * sin_l / std::sqrt(rest)) * (tangential / sin_l);
    return true;
}

}  // namespace

bool solve_flat_plane(const SolverTriangle& t, const TriangleQuery& q, glm::dvec3& p, uint32_t& iterations,
                      const glm::dvec3* seed) {
    iterations = 0;
    if (q.l_at_infinity) return solve_flat_plane_at_infinity(t, q, p);
    double h_v = -glm::dot(q.v - t.p0, t.ng);
    double h_l = glm::dot(q.l - t.p0, t.ng);
    if (!(h_l > q.eps_len)) return false;  // the light touches the plane (warned at load)
    // V above the plane is on the wrong side (S4), not "on the boundary": without this, a query with the plane
    // sidedness cull off pushed such a V under the plane and returned a crossing that does not exist.
    if (!(h_v > -q.eps_len)) return false;
    // V on the plane: solve with V pushed under it (error O(ε_len), §10).
    const glm::dvec3 v = effective_receiver(t, q.v, q.eps_len);
    h_v = -glm::dot(v - t.p0, t.ng);
    glm::dvec3 v_foot = v + h_v * t.ng, l_foot = q.l - h_l * t.ng;
    double d = glm::length(l_foot - v_foot);
    if (d < q.eps_len) {  // normal incidence
        p = v_foot;
        return true;
    }
    glm::dvec3 dir = (l_foot - v_foot) / d;
    const double eta = q.eta;
    auto f = [&](double x) {
        return eta * x / std::sqrt(x * x + h_v * h_v) - (d - x) / std::sqrt((d - x) * (d - x) + h_l * h_l);
    };
    auto fp = [&](double x) {
        double a = x * x + h_v * h_v, b = (d - x) * (d - x) + h_l * h_l;
        return eta * h_v * h_v / (a * std::sqrt(a)) + h_l * h_l / (b * std::sqrt(b));
    };
    // f(0) < 0 < f(d) and f' > 0: one root in (0, d); Newton from the straight-line seed, kept in the bracket.
    double lo = 0, hi = d, x = d * h_v / (h_v + h_l);
    // A nearby root (the previous receiver's, when a root is followed along an eye ray) is a closer start.
    if (seed) x = std::clamp(glm::dot(*seed - v_foot, dir), 0.0, d);
    const double scale = std::max({d, h_v, h_l});
    // Rounding level of x: a step or a bracket of 1e-15·scale (4.5 ulps) is as far as f64 resolves the root;
    // where f' is steep (η < 1 with L grazing: f' ~ 1/h_L) that, not |f| < τ_1D, is where convergence ends.
    const double resolution = 1e-15 * scale;
    bool converged = false;
    for (int k = 0; k < tol::newton_1d_iterations && !converged; ++k) {
        double fx = f(x);
        ++iterations;
        if (std::abs(fx) < tol::newton_1d) {
            converged = true;
            break;
        }
        if (fx > 0) hi = x;
        else lo = x;
        double xn = x - fx / fp(x);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        converged = std::abs(xn - x) <= resolution;
        x = xn;
    }
    // K_1D steps can end short of the root where the seed lies where f is flat, far from a root where f is
    // steep (L 1e-3 above the plane and up to 100 away, the parity test's grazing set: 13 of 400 there):
    // Newton leaves the bracket and each fallback only halves it, 12 or more times before Newton takes over.
    // Bisection of the bracket then always converges: it reaches the rounding level of x within 50 halvings
    // (d <= scale, and 2^-50 of it is 1e-15·scale), a few more for the rounding of the midpoint; 4·K_1D
    // leaves room for them.
    for (int k = 0; k < 4 * tol::newton_1d_iterations && !converged; ++k) {
        x = 0.5 * (lo + hi);
        double fx = f(x);
        ++iterations;
        converged = std::abs(fx) < tol::newton_1d || hi - lo <= resolution;
        if (fx > 0) hi = x;
        else lo = x;
    }
    // Never an unconverged root (NaN inputs end here too).
    if (!converged) return false;
    p = v_foot + x * dir;
    return true;
}

namespace {

/// One damped Gauss–Newton step (§4.4): the step clamp relative to `scale`, then up to K_bt halvings until |F|
/// drops. Returns false when J is singular or no trial lowers |F| (stagnation).
bool gauss_newton_step(const SolverTriangle& t, const TriangleQuery& q, glm::dvec2& uv, Residual& r, double& res,
                       double scale, int halvings = tol::backtracking) {
    glm::dvec3 ju, jv;
    residual_jacobian(t, q, r, ju, jv);
    double a = glm::dot(ju, ju), b = glm::dot(ju, jv), c = glm::dot(jv, jv);
    double det = a * c - b * b, trace = a + c;
    if (!(det > tol::singular * trace * trace)) return false;  // singular JᵀJ
    double g1 = glm::dot(ju, r.f), g2 = glm::dot(jv, r.f);
    glm::dvec2 delta(-(c * g1 - b * g2) / det, -(a * g2 - b * g1) / det);
    double len = glm::length(delta);
    double step = std::min(1.0, tol::step_clamp * scale / std::max(len, 1e-300));
    for (int bt = 0; bt < halvings; ++bt) {
        glm::dvec2 trial = uv + step * delta;
        Residual rt = evaluate_residual(t, q, trial);
        if (rt.valid && glm::length(rt.f) < res) {
            uv = trial, r = rt, res = glm::length(rt.f);
            return true;
        }
        step *= 0.5;
    }
    return false;
}

}  // namespace

bool gauss_newton(const SolverTriangle& t, const TriangleQuery& q, glm::dvec2& uv, double scale, SolverStats& stats) {
    ++stats.gauss_newton_runs;
    Residual r = evaluate_residual(t, q, uv);
    if (!r.valid) {
        ++stats.gauss_newton_failures;
        return false;
    }
    double res = glm::length(r.f);
    double before_last = 1e300, last = 1e300;  // |F| one and two iterations ago
    for (int k = 0; k < tol::gauss_newton_iterations && !(res < residual_tolerance(q, r)); ++k) {
        ++stats.gauss_newton_iterations;
        if (!gauss_newton_step(t, q, uv, r, res, scale)) break;
        // Far outside after a few steps: the root belongs to a neighbour (§4.4).
        if (k >= 3 && (uv.x < -0.5 || uv.y < -0.5 || uv.x + uv.y > 1.5)) break;
        // Stagnation: near a root Gauss–Newton converges quadratically; |F| not even halving over two steps after
        // the fourth means a local minimum with |F| > 0, or a root more than a few clamped steps (two sub-triangle
        // sizes) away, which the seeds of the sub-triangles there find. This ends 80% of the failing runs early
        // on the bumpy sphere (Gauss–Newton iterations −60%) with recall unchanged on every random set.
        if (k >= 4 && res > 0.5 * before_last) break;
        before_last = last;
        last = res;
    }
    if (!(res < residual_tolerance(q, r))) {
        ++stats.gauss_newton_failures;
        return false;
    }
    // Polish. |F| < τ_F fixes P only to about τ_F/σ_min(J); near a fold σ_min → 0 and that exceeds the dedupe
    // radius 2β, so copies of one root reached from different seeds or Krawczyk boxes stayed apart (found by
    // hard_cases_geometry_test.cpp, MultipleNearbyRootsFolds). A few more steps, each kept only if it lowers |F|,
    // take the residual to rounding level at the cost of 1–3 iterations per converged run. Below 64 ulps of a
    // unit vector (1.4e-14) |F| is rounding noise: polishing further cannot move P, only cost backtracking.
    for (int k = 0; k < 3 && res > 64 * std::numeric_limits<double>::epsilon(); ++k) {
        ++stats.gauss_newton_iterations;
        if (!gauss_newton_step(t, q, uv, r, res, scale, 2)) break;
    }
    return true;
}

bool accept_root(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv, SolverStats& stats) {
    Residual r = evaluate_residual(t, q, uv);
    if (!r.valid || !(glm::length(r.f) < residual_tolerance(q, r))) return false;
    // Mirror roots of the projected system have h̃ on the wrong side of the facet (§2.3).
    bool ok = q.sigma * glm::dot(r.h_tilde, t.ng) < 0;
    // S1–S5 (§2.2): transmission for N_s and N_g, and N_s not flipped against the facet.
    const glm::dvec3 to_l = light_offset(q, r.p);
    ok = ok && glm::dot(to_l, r.n_s) > 0 && glm::dot(q.v - r.p, r.n_s) < 0;
    ok = ok && glm::dot(to_l, t.ng) > 0 && glm::dot(q.v - r.p, t.ng) < 0;
    ok = ok && glm::dot(r.n_tilde, t.ng) > 0;
    if (!ok) ++stats.rejected_sidedness;
    return ok;
}

namespace {

/// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983).
double solid_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    double num = std::abs(glm::dot(a, glm::cross(b, c)));
    double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::atan2(num, den);
}

glm::dvec3 point_at(const SolverTriangle& t, const glm::dvec2& uv) {
    return t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
}

glm::dvec3 normal_at(const SolverTriangle& t, const glm::dvec2& uv) {
    return safe_normalize((1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2, t.ng);
}

}  // namespace

bool projected_jacobian_det(const SolverTriangle& t, const TriangleQuery& q, const glm::dvec2& uv, double& det) {
    const glm::dvec3 t1 = glm::normalize(t.p1 - t.p0), t2 = glm::cross(t.ng, t1);
    Residual r = evaluate_residual(t, q, uv);
    if (!r.valid) return false;
    glm::dvec3 ju, jv;
    residual_jacobian(t, q, r, ju, jv);
    det = glm::dot(t1, ju) * glm::dot(t2, jv) - glm::dot(t1, jv) * glm::dot(t2, ju);
    return true;
}

bool jacobian_keeps_sign(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, double ratio) {
    const glm::dvec2 points[4] = {s.a, s.b, s.c, (s.a + s.b + s.c) / 3.0};
    double lo = 1e300, hi = -1e300;
    for (const glm::dvec2& uv : points) {
        double det = 0;
        if (!projected_jacobian_det(t, q, uv, det)) return false;
        lo = std::min(lo, det), hi = std::max(hi, det);
    }
    // One sign, and the smallest magnitude at least `ratio` of the largest (0: the sign alone). The factors used
    // by heuristic_accepts were validated, with the two seeds below, against the guaranteed oracle and exhaustive
    // search (tests/solver/shading_solver_test.cpp, hard_cases_test.cpp).
    if (lo > 0) return lo >= ratio * hi;
    if (hi < 0) return -hi >= ratio * -lo;
    return false;
}

/// Smallest |det(BᵀJ)| over the sub-triangle's samples relative to the largest for "no fold inside": 0.25 and
/// 0.1 keep recall at 100% on every random set (tests/solver); 0.1 splits the coarse sphere_80's big curved
/// triangles 30% less (CPU time −25%), which matters most on the GPU, whose loop budget the subdivision spends.
constexpr double k_fold_margin = SNELL_FOLD_MARGIN;  // shared/layouts.h: one value for both solvers

HeuristicVerdict heuristic_verdict(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, double kappa,
                                   int cap) {
    if (s.depth >= cap) return HeuristicVerdict::accept;
    glm::dvec3 qa = point_at(t, s.a), qb = point_at(t, s.b), qc = point_at(t, s.c);
    double omega_v = solid_angle(qa - q.v, qb - q.v, qc - q.v);
    // Seen from a light at infinity every sub-triangle is a point: w_L does not turn over it.
    double omega_l = q.l_at_infinity ? 0.0 : solid_angle(qa - q.l, qb - q.l, qc - q.l);
    double omega_n = solid_angle(normal_at(t, s.a), normal_at(t, s.b), normal_at(t, s.c));
    glm::dvec3 centroid = (qa + qb + qc) / 3.0;
    glm::dvec3 h = q.eta * safe_normalize(q.v - centroid, t.ng) + safe_normalize(light_offset(q, centroid), t.ng);
    double h_len = std::max(glm::length(h), 1e-300);
    double alpha_h = (q.eta * std::sqrt(omega_v) + std::sqrt(omega_l)) / h_len;
    // §5.2: normals turning much more slowly than H make a perturbation of the flat case, which has one root.
    // Deep inside that regime (a quarter of κ_H) accept at once; nearer its edge, accept only if det(BᵀJ) also
    // keeps its sign. That second check recovers the one two-root triangle in 3 000 random bubble (η = 0.75)
    // configurations that the solid-angle test alone accepted whole (tests/solver/hard_cases_test.cpp).
    const double ratio = std::sqrt(omega_n) / std::max(alpha_h, 1e-300);
    if (ratio <= 0.25 * kappa) return HeuristicVerdict::accept;
    if (ratio <= kappa && jacobian_keeps_sign(t, q, s, 0.0)) return HeuristicVerdict::accept;
    // The solid-angle ratio is scale invariant: a sub-triangle it rejects has children it rejects too, so on its
    // own it splits every such triangle to the depth cap (4^D_H Gauss–Newton runs; 60× slower on the smooth
    // spheres). A local test ends the split where F is near-affine: det(BᵀJ) keeps one sign, well away from zero,
    // at the corners and the centroid. Two roots of g need a fold (det = 0) between them, so such a sub-triangle
    // holds at most one; only sub-triangles straddling a fold keep splitting.
    return jacobian_keeps_sign(t, q, s, k_fold_margin) ? HeuristicVerdict::at_most_one : HeuristicVerdict::split;
}

bool heuristic_accepts(const SolverTriangle& t, const TriangleQuery& q, const SubTriangle& s, double kappa, int cap) {
    return heuristic_verdict(t, q, s, kappa, cap) != HeuristicVerdict::split;
}

bool inside_sub(const SubTriangle& s, const glm::dvec2& uv) {
    glm::dvec2 e1 = s.b - s.a, e2 = s.c - s.a, d = uv - s.a;
    double det = e1.x * e2.y - e1.y * e2.x;
    double bs = (d.x * e2.y - d.y * e2.x) / det, bt = (e1.x * d.y - e1.y * d.x) / det;
    return bs >= 0 && bt >= 0 && bs + bt <= 1;
}

glm::dvec2 clamp_into(const SubTriangle& s, const glm::dvec2& uv) {
    glm::dvec2 e1 = s.b - s.a, e2 = s.c - s.a, d = uv - s.a;
    double det = e1.x * e2.y - e1.y * e2.x;
    if (!(std::abs(det) > 0)) return (s.a + s.b + s.c) / 3.0;
    double bs = (d.x * e2.y - d.y * e2.x) / det, bt = (e1.x * d.y - e1.y * d.x) / det;
    bs = std::max(bs, 0.0), bt = std::max(bt, 0.0);
    if (bs + bt > 1.0) {
        double sum = bs + bt;
        bs /= sum, bt /= sum;
    }
    return s.a + bs * e1 + bt * e2;
}

void split4(const SubTriangle& s, SubTriangle out[4]) {
    glm::dvec2 ab = 0.5 * (s.a + s.b), bc = 0.5 * (s.b + s.c), ca = 0.5 * (s.c + s.a);
    int d = s.depth + 1;
    out[0] = {s.a, ab, ca, d};
    out[1] = {ab, s.b, bc, d};
    out[2] = {ca, bc, s.c, d};
    out[3] = {ab, bc, ca, d};
}

namespace {

void push_unique(std::vector<Root>& roots, const Root& r, double beta, SolverStats& stats) {
    for (Root& other : roots)
        if (glm::length(other.p - r.p) <= 2.0 * beta) {
            ++stats.duplicates_merged;
            other.certified = other.certified && r.certified;
            return;
        }
    roots.push_back(r);
}

}  // namespace

void solve_triangle(const SolverTriangle& t, const TriangleQuery& query, const SolverOptions& o,
                    std::vector<Root>& roots, SolverStats& stats) {
    ++stats.triangles_solved;
    // A receiver on the plane is pushed under it (§10); the flat solve, the oracles and the band all see it.
    TriangleQuery q = query;
    q.v = effective_receiver(t, query.v, query.eps_len);
    if (t.flat) {
        glm::dvec3 p;
        uint32_t iterations = 0;
        bool ok = solve_flat_plane(t, q, p, iterations);
        stats.newton_1d_iterations += iterations;
        if (!ok) return;
        glm::dvec2 uv = barycentrics(t, p);
        double beta = band_width(q, p);
        if (inside_owned(t, uv, beta)) push_unique(roots, {p, uv, true}, beta, stats);
        return;
    }
    // A triangle whose residual is provably bounded away from zero over it and its edge band holds no root that the
    // inside test below could accept: skip the oracle and every Gauss–Newton run (root_exclusion.h). On the bumpy
    // sphere this removes 16 of the 18 shading triangles solved per receiver and 93% of the Gauss–Newton runs, on
    // the Pool 3.3 of 5.5 (tests/bench/solver_bench.cpp); the roots returned are the same by construction.
    // Where the whole triangle's model is too coarse, its four halves' may still each exclude (the remainder bound
    // shrinks with the square of the size): the union is the triangle and its band, so the same holds. It stops at the
    // first half that fails, and starts with the half holding the straight-line seed, where a root usually is (Pool:
    // 0.8 more triangles excluded per receiver, bumpy sphere 0.6; Gauss–Newton runs −40%).
    const TriangleShape shape = triangle_shape(t);
    bool excluded = excludes_roots(t, q, SubTriangle{}, shape);
    if (!excluded) {
        SubTriangle children[4];
        split4(SubTriangle{}, children);
        const glm::dvec2 seed = clamp_into(SubTriangle{}, straight_line_seed(t, q));
        int first = 3;
        for (int i = 0; i < 3; ++i)
            if (inside_sub(children[i], seed)) first = i;
        excluded = excludes_roots(t, q, children[first], shape);
        for (int i = 0; i < 4 && excluded; ++i)
            if (i != first) excluded = excludes_roots(t, q, children[i], shape);
    }
    if (excluded) {
        ++stats.triangles_excluded;
        return;
    }
    thread_local std::vector<Root> local;  // per-thread scratch: no allocation per solved triangle
    local.clear();
    if (o.oracle == Oracle::guaranteed) {
        solve_triangle_krawczyk(t, q, o.guaranteed_depth, local, stats, &shape);
    } else {
        const glm::dvec2 seed = straight_line_seed(t, q);
        const int cap = std::clamp(o.heuristic_depth, 0, 8);  // the stack below holds 3·cap + 1 entries
        SubTriangle stack[3 * 8 + 1];
        int sp = 0;
        stack[sp++] = SubTriangle{};
        while (sp > 0) {
            SubTriangle s = stack[--sp];
            const HeuristicVerdict verdict = heuristic_verdict(t, q, s, o.heuristic_kappa, cap);
            if (verdict == HeuristicVerdict::split) {
                ++stats.subdivisions;
                SubTriangle children[4];
                split4(s, children);
                for (const SubTriangle& c : children) stack[sp++] = c;
                continue;
            }
            double size = std::ldexp(1.0, -s.depth);
            // Two seeds per accepted sub-triangle: the clamped straight-line seed (§4.3) and the sub-triangle's
            // centroid. On 24 000 random strongly-curved configurations (tests/solver/shading_solver_test.cpp) the
            // straight-line seed alone with κ_H = 0.5 missed 13 of 4 174 roots (second roots of two-root triangles,
            // mostly η < 1); both seeds with κ_H = 0.25 missed none.
            // A sub-triangle without a fold holds at most one root: once the first seed has found it inside, the
            // second seed could only find it again (this halves the Gauss–Newton runs on smooth meshes).
            glm::dvec2 seeds[2] = {clamp_into(s, seed), (s.a + s.b + s.c) / 3.0};
            for (int k = 0; k < 2; ++k) {
                glm::dvec2 uv = seeds[k];
                if (!gauss_newton(t, q, uv, size, stats)) continue;
                if (!accept_root(t, q, uv, stats)) continue;
                glm::dvec3 p = t.p0 + uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
                local.push_back({p, uv, true});
                if (verdict == HeuristicVerdict::at_most_one && inside_sub(s, uv)) break;
                // The whole triangle holds one root at most (root_exclusion.h) and the first seed found one inside it:
                // the centroid seed could only find it again, or a root outside that the inside test rejects
                // (Pool: 63% of the receivers skip that second run).
                if (k == 0 && s.depth == 0 && inside_sub(s, uv) && at_most_one_root(t, q, s, shape)) break;
            }
        }
    }
    for (const Root& r : local) {
        double beta = band_width(q, r.p);
        if (inside_owned(t, r.uv, beta)) push_unique(roots, r, beta, stats);
    }
}

}  // namespace snell::solver
