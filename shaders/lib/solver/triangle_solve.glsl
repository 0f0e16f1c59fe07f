// Solving one triangle for refraction points in f32, GLSL twin of renderer/solver/triangle_solve.cpp: 1-D bracketed
// Newton on flat triangles (method.md §3), damped Gauss–Newton on shading-normal triangles (§4) under the heuristic
// subdivision oracle (§5.2) with an explicit bounded stack, and acceptance with the half-open ownership test (§4.7).
// No Krawczyk oracle on the GPU (no directed rounding in GLSL, §5.1).
//
// f32 differences from the C++ twin, each because of single precision, never in the formulas:
//  * Points are formed relative to the triangle's P0: V − P0 and L − P0 once, then minus u e1 + v e2. The residual
//    is then a smooth function of (u, v) whose rounding noise scales with the triangle's size, not with |P| (at
//    |P| = 10, world-space P = P0 + u e1 + v e2 alone carries 6e-7 of noise, which turns w_v by 6e-6 at d_V = 0.1,
//    already over τ_F).
//  * residual_tolerance's floor therefore uses |P − P0| and adds the rounding of the normalisations themselves
//    (≈ ε_32(η + 1)/|h̃|, negligible in f64 but close to τ_F in f32).
//  * solve_flat_plane carries the distance to L's foot as its own variable and falls back to an Illinois secant
//    instead of bisection (its comment says why); the root is the same one.
// Loop structure differences, for lavapipe's loop limit (solver_types.glsl), with the C++ decisions and order kept:
//  * gauss_newton is one loop whose every pass is one trial point (the C++ nests the halvings in each step);
//  * solve_triangle walks the oracle's sub-triangle tree first and solves the accepted sub-triangles after.
#ifndef SNELL_SOLVER_TRIANGLE_SOLVE_GLSL
#define SNELL_SOLVER_TRIANGLE_SOLVE_GLSL

#include "lib/solver/features.glsl"
#include "lib/solver/solver_types.glsl"
#include "lib/solver/boundary_mesh.glsl"

/// A candidate root before effective distance and Fresnel: the point, its barycentrics and its triangle.
struct Root {
    vec3 p;
    vec2 uv;
    uint triangle;  ///< global index into solver_tris[]
};

/// Per-query context for one triangle solve.
struct TriangleQuery {
    vec3 v;
    vec3 l;              ///< the light point L, or the unit direction ω_L towards a light at infinity
    float eta;
    float sigma;
    float eps_len;       ///< ε_len = 1e-5·S
    bool l_at_infinity;  ///< directional light: every w_L is the fixed l, d_L is infinite (method.md §8.4)
};

/// d_L of a light at infinity (the C++ twin's ∞): 1/it is 0 to f32, and no product with it is formed.
const float k_infinite_distance = 3.0e38;

/// The light leg from P, relative to P0 (f32: the offset P − P0 = `offset`): L − P, or the fixed ω_L of a light at
/// infinity. Its sign against a normal says on which side of that normal's plane through P the light lies.
vec3 light_offset(TriangleQuery q, SolverTriangle t, vec3 offset) {
    return q.l_at_infinity ? q.l : (q.l - t.p0) - offset;
}

/// Residual F(u, v) = H(P) + σN_s(u, v) and what it is made of, at barycentrics (u, v).
struct Residual {
    vec3 f;
    vec3 p, w_v, w_l, h_tilde, n_tilde, n_s;
    vec3 offset;     ///< P − P0 = u e1 + v e2 (f32 twin only: the floor of residual_tolerance)
    float d_v, d_l, h_len, n_len;
    bool valid;      ///< false when |V − P|, |L − P|, |h̃| or |Ñ| vanishes
};

/// A sub-triangle in the parent's barycentric coordinates.
struct SubTriangle {
    vec2 a, b, c;
    int depth;
};

/// heuristic_verdict's outcomes (the C++ enum HeuristicVerdict).
const uint k_verdict_split = 0u;        ///< subdivide into 4
const uint k_verdict_accept = 1u;       ///< solve here, possibly several roots: both seeds run
const uint k_verdict_at_most_one = 2u;  ///< solve here; no fold inside, so at most one root

// Loop sites (solver_types.glsl's accounting) of the functions below, after inlining.
const uint k_loop_sites_solve_flat_plane = 1u;   ///< the 1-D Newton loop
const uint k_loop_sites_gauss_newton = 1u;      ///< one loop: every pass one trial point
const uint k_loop_sites_push_unique = 1u;
const uint k_loop_sites_seed_body = k_loop_sites_gauss_newton + k_loop_sites_push_unique;
const uint k_loop_sites_accepted_body = 1u + k_loop_sites_seed_body;  ///< the seed loop and what it holds
/// Every loop site of solve_triangle: 1-D Newton, the flat push_unique, the oracle's walk, the accepted loop and its
/// body.
const uint k_loop_sites_solve_triangle =
    k_loop_sites_solve_flat_plane + k_loop_sites_push_unique + 1u + 1u + k_loop_sites_accepted_body;

/// The query's root list (the C++ std::vector<Root>), filled by solve_triangle and connect.glsl's solve.
Root g_roots[SNELL_MAX_CONNECTIONS];
uint g_root_count = 0u;

/// Edge-band half-width and dedupe radius β = max(ε_len, 10·τ_F·d_V) (§1.6).
float band_width(TriangleQuery q, vec3 p) { return max(q.eps_len, 10.0 * tol_gauss_newton * length(q.v - p)); }

/// |F| below which (u, v) counts as a root: τ_F, or F's f32 rounding floor where a leg is short or |h̃| small.
float residual_tolerance(TriangleQuery q, Residual r) {
    // Moving P by one rounding unit ε|P − P0| turns w_V by that over d_V (w_L over d_L), and H by that over |h̃|;
    // the normalisations add ~ε(η + 1)/|h̃|. 16 ulps cover the handful of roundings, as on the CPU.
    vec3 a = abs(r.offset);
    float m = max(a.x, max(a.y, a.z));
    float floor_f = 16.0 * k_float_epsilon * (m * (q.eta / r.d_v + 1.0 / r.d_l) + q.eta + 1.0) / r.h_len;
    return max(tol_gauss_newton, floor_f);
}

/// The receiver as the solver uses it for triangle t: within ε_len of the plane it is pushed to depth 2ε_len along
/// −N_g (method.md §10: error O(ε_len)); any other V is returned unchanged.
vec3 effective_receiver(SolverTriangle t, vec3 v, float eps_len) {
    float h_v = -dot(v - t.p0, t.ng);
    if (abs(h_v) >= eps_len) return v;
    return v - (2.0 * eps_len - h_v) * t.ng;
}

/// Barycentrics (u, v) of the in-plane offset d = P − P0.
vec2 barycentrics_of_offset(SolverTriangle t, vec3 d) {
    vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    float a = dot(e1, e1), b = dot(e1, e2), c = dot(e2, e2);
    float r1 = dot(d, e1), r2 = dot(d, e2);
    float det = a * c - b * b;
    if (!(abs(det) > 0.0)) return vec2(3.0e38);
    return vec2((c * r1 - b * r2) / det, (a * r2 - b * r1) / det);
}

/// Barycentrics (u, v) of a point in the triangle's plane.
vec2 barycentrics(SolverTriangle t, vec3 p) { return barycentrics_of_offset(t, p - t.p0); }

/// The straight-line seed (§4.3): where the segment V–L crosses the triangle plane, in barycentrics.
vec2 straight_line_seed(SolverTriangle t, TriangleQuery q) {
    vec3 to_l = q.l_at_infinity ? q.l : q.l - q.v;  // the line from V towards the light
    float denom = dot(to_l, t.ng);  // h_V + h_L (or ω_L·N_g) > 0 after the plane sidedness test
    float s = denom != 0.0 ? dot(t.p0 - q.v, t.ng) / denom : 0.5;
    return barycentrics_of_offset(t, (q.v - t.p0) + s * to_l);
}

/// The half-open inside test (§4.7 item 4): interior, or in the band of an edge/vertex this triangle owns.
bool inside_owned(SolverTriangle t, vec2 uv, float beta) {
    vec3 w = vec3(1.0 - uv.x - uv.y, uv.x, uv.y);
    float twice_area = length(cross(t.p1 - t.p0, t.p2 - t.p0));
    vec3 edge_len = vec3(length(t.p2 - t.p1), length(t.p2 - t.p0), length(t.p1 - t.p0));
    vec3 dist = w * twice_area / edge_len;  // signed distances to the lines of edges 0, 1, 2
    if (any(lessThan(dist, vec3(-beta)))) return false;
    bvec3 band = lessThanEqual(dist, vec3(beta));
    uint n_band = uint(band.x) + uint(band.y) + uint(band.z);
    if (n_band == 0u) return true;
    if (n_band == 1u) return ((t.owns_edge >> (band.x ? 0u : band.y ? 1u : 2u)) & 1u) != 0u;
    if (n_band == 2u) {
        uint vertex = !band.x ? 0u : !band.y ? 1u : 2u;  // the two band edges meet at the remaining vertex
        return ((t.owns_vertex >> vertex) & 1u) != 0u;
    }
    return t.owns_vertex != 0u;  // a triangle smaller than the band: any owned vertex claims it
}

Residual evaluate_residual(SolverTriangle t, TriangleQuery q, vec2 uv) {
    Residual r;
    r.f = vec3(0.0), r.w_v = vec3(0.0), r.w_l = vec3(0.0), r.h_tilde = vec3(0.0), r.n_tilde = vec3(0.0), r.n_s = vec3(0.0);
    r.h_len = 0.0, r.n_len = 0.0, r.valid = false;
    r.offset = uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0);
    r.p = t.p0 + r.offset;
    vec3 to_v = (q.v - t.p0) - r.offset, to_l = light_offset(q, t, r.offset);
    r.d_v = length(to_v);
    r.d_l = q.l_at_infinity ? k_infinite_distance : length(to_l);
    if (!(r.d_v > q.eps_len) || !(r.d_l > q.eps_len)) return r;
    r.w_v = to_v / r.d_v;
    r.w_l = q.l_at_infinity ? q.l : to_l / r.d_l;
    r.h_tilde = q.eta * r.w_v + r.w_l;
    r.h_len = length(r.h_tilde);
    r.n_tilde = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
    r.n_len = length(r.n_tilde);
    if (!(r.h_len > tol_small_vector) || !(r.n_len > tol_small_vector)) return r;
    r.n_s = r.n_tilde / r.n_len;
    r.f = r.h_tilde / r.h_len + q.sigma * r.n_s;
    r.valid = true;
    return r;
}

/// One column ∂F/∂s of the Jacobian, for the edge e_s and the normal difference n_s (method.md §4.2).
vec3 residual_jacobian_column(TriangleQuery q, Residual r, vec3 h, vec3 e_s, vec3 n_s) {
    // ∂w/∂s = −(I − w wᵀ) e_s / d for both legs; H and N_s differentiate as normalisations.
    vec3 dwv = -(e_s - r.w_v * dot(r.w_v, e_s)) / r.d_v;
    vec3 dwl = q.l_at_infinity ? vec3(0.0) : -(e_s - r.w_l * dot(r.w_l, e_s)) / r.d_l;  // fixed for a light at infinity
    vec3 dht = q.eta * dwv + dwl;
    vec3 dh = (dht - h * dot(h, dht)) / r.h_len;
    vec3 dn = (n_s - r.n_s * dot(r.n_s, n_s)) / r.n_len;
    return dh + q.sigma * dn;
}

/// Analytic 3×2 Jacobian [∂F/∂u, ∂F/∂v] at a valid residual (method.md §4.2).
void residual_jacobian(SolverTriangle t, TriangleQuery q, Residual r, out vec3 du, out vec3 dv) {
    vec3 h = r.h_tilde / r.h_len;
    du = residual_jacobian_column(q, r, h, t.p1 - t.p0, t.n1 - t.n0);
    dv = residual_jacobian_column(q, r, h, t.p2 - t.p0, t.n2 - t.n0);
}

/// §3: the unique root of a flat triangle's plane (may be outside the triangle). False when the light is on or
/// below the plane or the receiver above it; a receiver on the plane is pushed under it (effective_receiver).
/// §3 with the light at infinity, the closed form x = h_V sin θ_L/sqrt(η² − sin² θ_L) (twin of the C++
/// solve_flat_plane_at_infinity, which derives it). f32: sin θ_L is sqrt((1 − cos θ_L)(1 + cos θ_L)), whose factors
/// are exact, not the length of ω_L − (ω_L·N_g)N_g, which cancels; that difference gives only the direction (at small
/// θ_L a noisy one, but then x ∝ sin θ_L is as small), and η² − sin² θ_L is formed as (η − s)(η + s).
bool solve_flat_plane_at_infinity(SolverTriangle t, TriangleQuery q, out vec3 p) {
    p = vec3(0.0);
    float cos_l = dot(q.l, t.ng);
    if (!(cos_l > tol_grazing)) return false;  // light below or grazing the plane: T → 0 (§8.5)
    float h_v = -dot(q.v - t.p0, t.ng);
    if (!(h_v > -q.eps_len)) return false;     // V above the plane: wrong side (S4)
    vec3 v_rel = effective_receiver(t, q.v, q.eps_len) - t.p0;
    h_v = -dot(v_rel, t.ng);
    vec3 v_foot = v_rel + h_v * t.ng;
    vec3 tangential = q.l - cos_l * t.ng;
    float t_len = length(tangential);
    float sin_l = sqrt(max(0.0, (1.0 - cos_l) * (1.0 + cos_l)));
    if (!(t_len > 0.0) || !(sin_l > 0.0)) {  // normal incidence
        p = t.p0 + v_foot;
        return true;
    }
    float rest = (q.eta - sin_l) * (q.eta + sin_l);
    if (!(rest > 0.0)) return false;  // η < 1 past the light side's critical angle: no root
    p = t.p0 + v_foot + (h_v * sin_l / sqrt(rest)) * (tangential / t_len);
    return true;
}

bool solve_flat_plane(SolverTriangle t, TriangleQuery q, out vec3 p, out uint iterations) {
    iterations = 0u;
    p = vec3(0.0);
    if (q.l_at_infinity) return solve_flat_plane_at_infinity(t, q, p);
    float h_v = -dot(q.v - t.p0, t.ng);
    float h_l = dot(q.l - t.p0, t.ng);
    if (!(h_l > q.eps_len)) return false;   // the light touches the plane (warned at load)
    if (!(h_v > -q.eps_len)) return false;  // V above the plane: wrong side (S4), not "on the boundary"
    vec3 v_rel = effective_receiver(t, q.v, q.eps_len) - t.p0;
    h_v = -dot(v_rel, t.ng);
    vec3 v_foot = v_rel + h_v * t.ng, l_foot = (q.l - t.p0) - h_l * t.ng;  // relative to P0
    float d = length(l_foot - v_foot);
    if (d < q.eps_len) {  // normal incidence
        p = t.p0 + v_foot;
        return true;
    }
    vec3 dir = (l_foot - v_foot) / d;
    float eta = q.eta;
    // f(0) < 0 < f(d) and f' > 0: one root in (0, d); Newton from the straight-line seed, kept in the bracket.
    // Two f32 measures, neither needed in f64 (the C++ twin bisects and forms d − x):
    //  * The distance to L's foot is its own variable w = d − x, updated by the same steps: d − x cancels where the
    //    root lies near L's foot (η < 1, θ_L small, V far), and its 1e-6 absolute error made f noisy at 5e-6.
    //  * A Newton step that leaves the bracket falls back to the Illinois secant of the bracket (regula falsi whose
    //    retained end's f is halved when it is retained twice), not the midpoint. Where the straight-line seed is far
    //    from the root (grazing exit, d/h ~ 1e3; the bubble with V far) bisection took up to 27 steps on random
    //    f32 configurations and ran into K_1D short of the root; Illinois takes at most 21, and 99.9% within 16.
    //    The loop also stops once the bracket is two ulps wide (|f| < τ_1D is out of f32's reach where
    //    f'·ulp(x) > τ_1D).
    float lo = 0.0, hi = d;
    float f_lo = -d / sqrt(d * d + h_l * h_l), f_hi = eta * d / sqrt(d * d + h_v * h_v);
    int side = 0;  // which end the last iterate replaced: −1 lo, +1 hi (Illinois)
    float x = d * h_v / (h_v + h_l), w = d * h_l / (h_v + h_l);
    float scale = max(d, max(h_v, h_l));
    for (int k = 0; k < tol_newton_1d_iterations; ++k) {
        if (!solver_loop_tick(0u)) break;
        float a = x * x + h_v * h_v, b = w * w + h_l * h_l;
        float fx = eta * x / sqrt(a) - w / sqrt(b);
        ++iterations;
        if (abs(fx) < tol_newton_1d) break;
        if (fx > 0.0) {
            hi = x, f_hi = fx;
            if (side == 1) f_lo *= 0.5;
            side = 1;
        } else {
            lo = x, f_lo = fx;
            if (side == -1) f_hi *= 0.5;
            side = -1;
        }
        if (hi - lo <= 2.0 * k_float_epsilon * scale) break;
        float fp = eta * h_v * h_v / (a * sqrt(a)) + h_l * h_l / (b * sqrt(b));
        float xn = x - fx / fp;
        if (!(xn > lo && xn < hi)) xn = lo - f_lo * (hi - lo) / (f_hi - f_lo);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        float step_x = xn - x;
        x = xn;
        w -= step_x;
        // The CPU stops at 1e-15·scale (f64 resolution); here at two f32 ulps of the scale.
        if (abs(step_x) <= 2.0 * k_float_epsilon * scale) break;
    }
    p = t.p0 + (x <= w ? v_foot + x * dir : l_foot - w * dir);
    return true;
}

/// The Gauss–Newton direction Δ = −(JᵀJ)⁻¹ JᵀF at a valid residual (§4.4); false when JᵀJ is singular.
bool gauss_newton_direction(SolverTriangle t, TriangleQuery q, Residual r, out vec2 delta) {
    delta = vec2(0.0);
    vec3 ju, jv;
    residual_jacobian(t, q, r, ju, jv);
    float a = dot(ju, ju), b = dot(ju, jv), c = dot(jv, jv);
    float det = a * c - b * b, trace = a + c;
    if (!(det > tol_singular * trace * trace)) return false;  // singular JᵀJ
    float g1 = dot(ju, r.f), g2 = dot(jv, r.f);
    delta = vec2(-(c * g1 - b * g2) / det, -(a * g2 - b * g1) / det);
    return true;
}

/// §4.4 damped Gauss–Newton from `uv` with the step clamp scaled to `scale` (sub-triangle size in barycentric
/// units). True on convergence to |F| < residual_tolerance, after which up to three more steps polish the root.
///
/// The C++ twin's steps (gauss_newton_step: clamp, then up to K_bt halvings until |F| drops) and its two loops
/// (iterations, then polish) are one loop here whose every pass is one trial point: a loop nested in each
/// iteration would cost lavapipe's limit a masked pass per iteration (solver_types.glsl), doubling the count.
/// The decisions and their order are the C++ ones.
bool gauss_newton(SolverTriangle t, TriangleQuery q, inout vec2 uv, float scale) {
    Residual r = evaluate_residual(t, q, uv);
    if (!r.valid) return false;
    float res = length(r.f);
    float before_last = 3.0e38, last = 3.0e38;  // |F| one and two iterations ago
    bool polishing = false;  // phase 2: converged; up to 3 more steps of at most 2 trials (the CPU's fold fix)
    int k = 0, polish_steps = 0, trials = 0;
    bool stepping = false;   // a direction is being tried
    vec2 delta = vec2(0.0);
    float step_len = 0.0;
    for (int it = 0; it < tol_gauss_newton_iterations * tol_backtracking + 3 * 2; ++it) {
        if (!solver_loop_tick(0u)) break;
        if (!stepping) {
            if (!polishing && (k >= tol_gauss_newton_iterations || res < residual_tolerance(q, r))) {
                if (!(res < residual_tolerance(q, r))) return false;  // iteration cap
                polishing = true;
            }
            // Polish: |F| below 64 ulps of a unit vector is rounding noise; further steps cannot move P.
            if (polishing && (polish_steps >= 3 || !(res > 64.0 * k_float_epsilon))) break;
            if (!gauss_newton_direction(t, q, r, delta)) {
                if (!polishing) return false;  // singular
                break;
            }
            ++g_solver_newton;
            step_len = min(1.0, tol_step_clamp * scale / max(length(delta), 1e-30));
            trials = 0;
            stepping = true;
        }
        vec2 trial = uv + step_len * delta;
        Residual rt = evaluate_residual(t, q, trial);
        if (rt.valid && length(rt.f) < res) {
            uv = trial, r = rt, res = length(rt.f);
            stepping = false;
            if (polishing) {
                ++polish_steps;
                continue;
            }
            // Far outside after a few steps: the root belongs to a neighbour (§4.4). Stagnation (the CPU's rule):
            // |F| not even halving over two steps after the fourth means a local minimum with |F| > 0, or a root
            // more than a few clamped steps away, which the sub-triangles there find. In f32 this matters twice: a
            // clamped march towards a distant root lowers |F| a little at every step, so without it such runs used
            // all K_GN iterations (13 000 of one bumpy-sphere receiver's 30 000 loop iterations).
            bool end = (k >= 3 && (uv.x < -0.5 || uv.y < -0.5 || uv.x + uv.y > 1.5)) ||
                       (k >= 4 && res > 0.5 * before_last);
            before_last = last;
            last = res;
            ++k;
            if (end) {
                if (!(res < residual_tolerance(q, r))) return false;
                polishing = true;
            }
            continue;
        }
        if (++trials >= (polishing ? 2 : tol_backtracking)) {
            if (!polishing) return false;  // no trial lowered |F|: stagnation
            break;
        }
        step_len *= 0.5;
    }
    return polishing || res < residual_tolerance(q, r);
}

#if SNELL_F64
// f64 root confirmation (the render_f64 pipeline; devices with shaderFloat64). f32 Gauss–Newton accepts |F| < τ_F =
// 1e-5, the f32 noise floor, and near a fold the system has near-zero minima of |F| that are not roots: past the
// fold a minimum of |F| ≈ 4e-6 (sphere_1280, docs/benchmarks.md §5.1 "ghost roots") passes that test, and a ghost
// connection there carries the |t − t_f|^(−1/2) of the fold it is near, the Vulkan twin's spikes. The same residual
// in f64, polished by up to four Gauss–Newton steps from the f32 root, separates them: a root converges
// quadratically to the CPU's τ_F = 1e-10, a ghost stays at its minimum. The inputs are the f32 triangle and
// receiver, converted exactly; only the arithmetic is f64, so no loop and no new data.

/// The residual of evaluate_residual in f64 (no offset: its floor is the f64 one of residual_tolerance_f64).
struct Residual64 {
    dvec3 f, w_v, w_l, h, n_s;
    double d_v, d_l, h_len, n_len, offset_max;
    bool valid;
};

/// τ_F of the C++ twin (solver_types.h's tol::gauss_newton): the f64 residual of a root is below it.
const double tol_gauss_newton_f64 = 1e-10lf;

Residual64 evaluate_residual_f64(SolverTriangle t, TriangleQuery q, dvec2 uv) {
    Residual64 r;
    r.f = dvec3(0.0lf), r.w_v = dvec3(0.0lf), r.w_l = dvec3(0.0lf), r.h = dvec3(0.0lf), r.n_s = dvec3(0.0lf);
    r.d_v = 0.0lf, r.d_l = 0.0lf, r.h_len = 0.0lf, r.n_len = 0.0lf, r.valid = false;
    dvec3 p0 = dvec3(t.p0), e1 = dvec3(t.p1) - p0, e2 = dvec3(t.p2) - p0;
    dvec3 offset = uv.x * e1 + uv.y * e2;
    dvec3 a = abs(offset);
    r.offset_max = max(a.x, max(a.y, a.z));
    dvec3 to_v = (dvec3(q.v) - p0) - offset;
    r.d_v = length(to_v);
    if (!(r.d_v > double(q.eps_len))) return r;
    r.w_v = to_v / r.d_v;
    if (q.l_at_infinity) {
        r.d_l = double(k_infinite_distance);
        r.w_l = normalize(dvec3(q.l));
    } else {
        dvec3 to_l = (dvec3(q.l) - p0) - offset;
        r.d_l = length(to_l);
        if (!(r.d_l > double(q.eps_len))) return r;
        r.w_l = to_l / r.d_l;
    }
    dvec3 h_tilde = double(q.eta) * r.w_v + r.w_l;
    r.h_len = length(h_tilde);
    dvec3 n_tilde = (1.0lf - uv.x - uv.y) * dvec3(t.n0) + uv.x * dvec3(t.n1) + uv.y * dvec3(t.n2);
    r.n_len = length(n_tilde);
    if (!(r.h_len > double(tol_small_vector)) || !(r.n_len > double(tol_small_vector))) return r;
    r.h = h_tilde / r.h_len;
    r.n_s = n_tilde / r.n_len;
    r.f = r.h + double(q.sigma) * r.n_s;
    r.valid = true;
    return r;
}

/// residual_jacobian_column in f64.
dvec3 residual_jacobian_column_f64(TriangleQuery q, Residual64 r, dvec3 e_s, dvec3 n_s) {
    dvec3 dwv = -(e_s - r.w_v * dot(r.w_v, e_s)) / r.d_v;
    dvec3 dwl = q.l_at_infinity ? dvec3(0.0lf) : -(e_s - r.w_l * dot(r.w_l, e_s)) / r.d_l;
    dvec3 dht = double(q.eta) * dwv + dwl;
    dvec3 dh = (dht - r.h * dot(r.h, dht)) / r.h_len;
    dvec3 dn = (n_s - r.n_s * dot(r.n_s, n_s)) / r.n_len;
    return dh + double(q.sigma) * dn;
}

/// |F| below which an f64 residual is a root: τ_F of the CPU, or the f64 rounding floor (residual_tolerance's
/// formula with ε_64) where a leg is short.
double residual_tolerance_f64(TriangleQuery q, Residual64 r) {
    const double eps = 2.220446049250313e-16lf;
    double floor_f = 16.0lf * eps * (r.offset_max * (double(q.eta) / r.d_v + 1.0lf / r.d_l) + double(q.eta) + 1.0lf) / r.h_len;
    return max(tol_gauss_newton_f64, floor_f);
}

/// One f64 Gauss–Newton step from x (residual r): the full step, else its half, kept only when |F| drops.
void gauss_newton_step_f64(SolverTriangle t, TriangleQuery q, inout dvec2 x, inout Residual64 r) {
    if (!r.valid) return;
    dvec3 p0 = dvec3(t.p0);
    dvec3 ju = residual_jacobian_column_f64(q, r, dvec3(t.p1) - p0, dvec3(t.n1) - dvec3(t.n0));
    dvec3 jv = residual_jacobian_column_f64(q, r, dvec3(t.p2) - p0, dvec3(t.n2) - dvec3(t.n0));
    double a = dot(ju, ju), b = dot(ju, jv), c = dot(jv, jv);
    double det = a * c - b * b;
    if (!(det > 1e-24lf * (a + c) * (a + c))) return;  // singular to f64 (ε_det of the C++ twin)
    double g1 = dot(ju, r.f), g2 = dot(jv, r.f);
    dvec2 delta = dvec2(-(c * g1 - b * g2) / det, -(a * g2 - b * g1) / det);
    double res = length(r.f);
    Residual64 full = evaluate_residual_f64(t, q, x + delta);
    if (full.valid && length(full.f) < res) {
        x += delta, r = full;
        return;
    }
    Residual64 halved = evaluate_residual_f64(t, q, x + 0.5lf * delta);
    if (halved.valid && length(halved.f) < res) x += 0.5lf * delta, r = halved;
}

/// True when the f32 root `uv` is a root of the f64 residual, which it is then polished to; false for a ghost.
/// Four steps written out: lavapipe counts every loop against its budget (solver_types.glsl).
bool confirm_root(SolverTriangle t, TriangleQuery q, inout vec2 uv) {
    dvec2 x = dvec2(uv);
    Residual64 r = evaluate_residual_f64(t, q, x);
    if (!r.valid) return false;
    gauss_newton_step_f64(t, q, x, r);
    gauss_newton_step_f64(t, q, x, r);
    gauss_newton_step_f64(t, q, x, r);
    gauss_newton_step_f64(t, q, x, r);
    if (!(length(r.f) < residual_tolerance_f64(q, r))) {
        ++g_solver_ghosts;
        return false;
    }
    uv = vec2(x);
    return true;
}
#else
/// Without shaderFloat64 (the render pipeline): every f32 root is kept, ghosts included (README limits).
bool confirm_root(SolverTriangle t, TriangleQuery q, inout vec2 uv) { return true; }
#endif

/// The §4.7 acceptance tests 1–3 (residual, mirror root, S1–S5) at a converged (u, v).
bool accept_root(SolverTriangle t, TriangleQuery q, vec2 uv) {
    Residual r = evaluate_residual(t, q, uv);
    if (!r.valid || !(length(r.f) < residual_tolerance(q, r))) return false;
    // Mirror roots of the projected system have h̃ on the wrong side of the facet (§2.3).
    bool ok = q.sigma * dot(r.h_tilde, t.ng) < 0.0;
    // S1–S5 (§2.2): transmission for N_s and N_g, and N_s not flipped against the facet. The legs are the
    // residual's P0-relative ones (V − P = d_V w_V).
    ok = ok && dot(r.w_l, r.n_s) > 0.0 && dot(r.w_v, r.n_s) < 0.0;
    ok = ok && dot(r.w_l, t.ng) > 0.0 && dot(r.w_v, t.ng) < 0.0;
    ok = ok && dot(r.n_tilde, t.ng) > 0.0;
    return ok;
}

/// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983).
float solid_angle(vec3 a, vec3 b, vec3 c) {
    float la = length(a), lb = length(b), lc = length(c);
    float num = abs(dot(a, cross(b, c)));
    float den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    return 2.0 * atan(num, den);
}

vec3 point_offset_at(SolverTriangle t, vec2 uv) { return uv.x * (t.p1 - t.p0) + uv.y * (t.p2 - t.p0); }

vec3 normal_at(SolverTriangle t, vec2 uv) {
    vec3 n = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
    float len = length(n);
    return len > 0.0 ? n / len : t.ng;
}

/// det(Bᵀ J) of the projected residual at (u, v), B = [t1 t2] the facet basis; false when the residual is invalid.
bool projected_jacobian_det(SolverTriangle t, TriangleQuery q, vec2 uv, vec3 t1, vec3 t2, out float det) {
    det = 0.0;
    Residual r = evaluate_residual(t, q, uv);
    if (!r.valid) return false;
    vec3 ju, jv;
    residual_jacobian(t, q, r, ju, jv);
    det = dot(t1, ju) * dot(t2, jv) - dot(t1, jv) * dot(t2, ju);
    return true;
}

/// True when det(Bᵀ J) keeps one sign, its smallest magnitude at least `ratio` of its largest, over the
/// sub-triangle's corners and centroid (no fold inside: at most one root). The C++ loop over the four points is
/// written out, so that the oracle holds no loop site (solver_types.glsl's accounting).
bool jacobian_keeps_sign(SolverTriangle t, TriangleQuery q, SubTriangle s, float ratio) {
    vec3 t1 = normalize(t.p1 - t.p0), t2 = cross(t.ng, t1);
    float d0, d1, d2, d3;
    if (!projected_jacobian_det(t, q, s.a, t1, t2, d0)) return false;
    if (!projected_jacobian_det(t, q, s.b, t1, t2, d1)) return false;
    if (!projected_jacobian_det(t, q, s.c, t1, t2, d2)) return false;
    if (!projected_jacobian_det(t, q, (s.a + s.b + s.c) / 3.0, t1, t2, d3)) return false;
    float lo = min(min(d0, d1), min(d2, d3)), hi = max(max(d0, d1), max(d2, d3));
    if (lo > 0.0) return lo >= ratio * hi;
    if (hi < 0.0) return -hi >= ratio * -lo;
    return false;
}

/// The heuristic oracle's decision for a sub-triangle (§5.2 plus the CPU's det(BᵀJ) sign check).
uint heuristic_verdict(SolverTriangle t, TriangleQuery q, SubTriangle s, float kappa, int cap) {
    if (s.depth >= cap) return k_verdict_accept;
    vec3 qa = point_offset_at(t, s.a), qb = point_offset_at(t, s.b), qc = point_offset_at(t, s.c);
    vec3 v_rel = q.v - t.p0, l_rel = q.l - t.p0;
    float omega_v = solid_angle(qa - v_rel, qb - v_rel, qc - v_rel);
    float omega_l = q.l_at_infinity ? 0.0 : solid_angle(qa - l_rel, qb - l_rel, qc - l_rel);  // a point from infinity
    float omega_n = solid_angle(normal_at(t, s.a), normal_at(t, s.b), normal_at(t, s.c));
    vec3 centroid_offset = (qa + qb + qc) / 3.0;
    vec3 to_v = v_rel - centroid_offset, to_l = q.l_at_infinity ? q.l : l_rel - centroid_offset;
    float lv = length(to_v), ll = length(to_l);
    vec3 h = q.eta * (lv > 0.0 ? to_v / lv : t.ng) + (ll > 0.0 ? to_l / ll : t.ng);
    float h_len = max(length(h), 1e-30);
    float alpha_h = (q.eta * sqrt(omega_v) + sqrt(omega_l)) / h_len;
    // Normals turning much more slowly than H: a perturbation of the flat case, which has one root. Deep inside
    // that regime accept at once; nearer its edge only if det(BᵀJ) also keeps its sign (the CPU's rules).
    float ratio = sqrt(omega_n) / max(alpha_h, 1e-30);
    if (ratio <= 0.25 * kappa) return k_verdict_accept;
    if (ratio <= kappa && jacobian_keeps_sign(t, q, s, 0.0)) return k_verdict_accept;
    return jacobian_keeps_sign(t, q, s, SNELL_FOLD_MARGIN) ? k_verdict_at_most_one : k_verdict_split;
}

/// True when the parent-barycentric point lies in the sub-triangle.
bool inside_sub(SubTriangle s, vec2 uv) {
    vec2 e1 = s.b - s.a, e2 = s.c - s.a, d = uv - s.a;
    float det = e1.x * e2.y - e1.y * e2.x;
    float bs = (d.x * e2.y - d.y * e2.x) / det, bt = (e1.x * d.y - e1.y * d.x) / det;
    return bs >= 0.0 && bt >= 0.0 && bs + bt <= 1.0;
}

/// Clamps a parent-barycentric point into the sub-triangle.
vec2 clamp_into(SubTriangle s, vec2 uv) {
    vec2 e1 = s.b - s.a, e2 = s.c - s.a, d = uv - s.a;
    float det = e1.x * e2.y - e1.y * e2.x;
    if (!(abs(det) > 0.0)) return (s.a + s.b + s.c) / 3.0;
    float bs = max((d.x * e2.y - d.y * e2.x) / det, 0.0), bt = max((e1.x * d.y - e1.y * d.x) / det, 0.0);
    if (bs + bt > 1.0) {
        float sum = bs + bt;
        bs /= sum, bt /= sum;
    }
    return s.a + bs * e1 + bt * e2;
}

/// The i-th of the four midpoint children (the C++ split4's out[i]).
SubTriangle split4_child(SubTriangle s, int i) {
    vec2 ab = 0.5 * (s.a + s.b), bc = 0.5 * (s.b + s.c), ca = 0.5 * (s.c + s.a);
    int d = s.depth + 1;
    if (i == 0) return SubTriangle(s.a, ab, ca, d);
    if (i == 1) return SubTriangle(ab, s.b, bc, d);
    if (i == 2) return SubTriangle(ca, bc, s.c, d);
    return SubTriangle(ab, bc, ca, d);
}

#if SNELL_HEURISTIC_DEPTH > 4
#error "sub_from_path unrolls at most 4 levels"
#endif
/// Sub-triangles named by their path from the whole triangle: bits 0–2 the depth, then 2 bits per level (the child
/// index of split4_child, level 1 lowest); bits 30–31 stay free for a verdict.
const uint k_max_accepted = 1u << (2u * uint(SNELL_HEURISTIC_DEPTH));  ///< 4^D_H: the sub-triangles partition the triangle

uint sub_path_child(uint path, uint child) {
    uint depth = path & 7u;
    return ((path & ~7u) | (child << (3u + 2u * depth))) + depth + 1u;
}

/// The sub-triangle of a path, by up to four splits written out (a loop here would be a loop site).
SubTriangle sub_from_path(uint path) {
    SubTriangle s = SubTriangle(vec2(0.0), vec2(1.0, 0.0), vec2(0.0, 1.0), 0);
    uint depth = path & 7u;
    if (depth > 0u) s = split4_child(s, int((path >> 3u) & 3u));
    if (depth > 1u) s = split4_child(s, int((path >> 5u) & 3u));
    if (depth > 2u) s = split4_child(s, int((path >> 7u) & 3u));
    if (depth > 3u) s = split4_child(s, int((path >> 9u) & 3u));
    return s;
}

/// Appends r to g_roots unless a root lies within 2β (§4.7 item 5); a full list counts an overflow.
void push_unique(Root r, float beta) {
    if (g_root_count > 0u) {
        for (uint i = 0u; i < g_root_count; ++i) {
            if (!solver_loop_tick(0u)) return;
            if (length(g_roots[i].p - r.p) <= 2.0 * beta) return;
        }
    }
    if (g_root_count >= uint(SNELL_MAX_CONNECTIONS)) {
        ++g_solver_root_overflows;
        return;
    }
    g_roots[g_root_count++] = r;
}

/// Appends the roots of triangle `index` (flat or shading) to g_roots, inside-tested and de-duplicated.
void solve_triangle(SolverTriangle t, uint index, TriangleQuery query) {
    // A receiver on the plane is pushed under it (§10); the flat solve, the oracle and the band all see it.
    TriangleQuery q = query;
    q.v = effective_receiver(t, query.v, query.eps_len);
    if (t.is_flat) {
        if (!k_flat) return;
        vec3 p;
        uint iterations;
        bool ok = solve_flat_plane(t, q, p, iterations);
        g_solver_newton += iterations;
        if (!ok) return;
        vec2 uv = barycentrics(t, p);
        float beta = band_width(q, p);
        if (inside_owned(t, uv, beta)) push_unique(Root(p, uv, index), beta);
        return;
    }
    if (!k_shading) return;
    vec2 seed = straight_line_seed(t, q);
    // Two phases, in the C++ order: the oracle walks the sub-triangle tree depth first and lists the sub-triangles it
    // accepts, then each accepted one is solved. The C++ twin solves at acceptance; interleaved here, every split
    // would cost lavapipe's limit a masked pass through the solve's loops (solver_types.glsl). Sub-triangles are
    // named by their path (sub_path), so the list holds one uint each: at most 4^D_H = 256 leaves.
    uint stack[3 * SNELL_HEURISTIC_DEPTH + 1];  // a split pops 1 and pushes 4 below depth cap: 3·cap + 1
    uint accepted[k_max_accepted];
    uint n_accepted = 0u;
    int sp = 0;
    stack[sp++] = 0u;  // the whole triangle
    while (sp > 0) {
        if (!solver_loop_tick(0u)) break;
        uint path = stack[--sp];
        SubTriangle s = sub_from_path(path);
        uint verdict = heuristic_verdict(t, q, s, float(SNELL_HEURISTIC_KAPPA), SNELL_HEURISTIC_DEPTH);
        if (verdict == k_verdict_split) {
            // Pushed in the C++ order (children 0..3), so child 3 is taken first on both back ends.
            stack[sp++] = sub_path_child(path, 0u);
            stack[sp++] = sub_path_child(path, 1u);
            stack[sp++] = sub_path_child(path, 2u);
            stack[sp++] = sub_path_child(path, 3u);
            continue;
        }
        accepted[n_accepted++] = path | (verdict << 30u);
    }
    for (uint i = 0u; i < n_accepted; ++i) {
        if (!solver_loop_tick(k_loop_sites_accepted_body)) break;
        SubTriangle s = sub_from_path(accepted[i] & 0x3fffffffu);
        uint verdict = accepted[i] >> 30u;
        float size = exp2(-float(s.depth));
        // Two seeds per accepted sub-triangle: the clamped straight-line seed (§4.3) and the centroid; the second
        // is skipped once the first found the only root of a fold-free sub-triangle.
        vec2 seeds[2] = vec2[2](clamp_into(s, seed), (s.a + s.b + s.c) / 3.0);
        for (int k = 0; k < 2; ++k) {
            if (!solver_loop_tick(k_loop_sites_seed_body)) break;
            vec2 uv = seeds[k];
            if (!gauss_newton(t, q, uv, size)) continue;
            if (!confirm_root(t, q, uv) || !accept_root(t, q, uv)) continue;
            vec3 p = t.p0 + point_offset_at(t, uv);
            float beta = band_width(q, p);
            if (inside_owned(t, uv, beta)) push_unique(Root(p, uv, index), beta);
            if (verdict == k_verdict_at_most_one && inside_sub(s, uv)) break;
        }
    }
}

#endif
