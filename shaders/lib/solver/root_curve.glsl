// Following one refraction root along an eye segment V(t) = o + t·d in f32, and the end-matched quadrature over
// its half piece: GLSL twin of renderer/solver/root_curve.cpp (read that file's header for what a piece is).
//
// Differences from the C++ twin, each for lavapipe's loop budget (solver_types.glsl) or for f32:
//  * trace_half_piece is one loop whose every pass makes exactly one probe (a predicted step, the re-probe after a
//    Gauss–Newton run landed in a neighbour, or one regula-falsi step towards an edge), so the solver's loop sites
//    are inlined once, not three times;
//  * the flat plane solve starts from the straight-line seed (the C++ warm-starts it at the prediction: the same
//    root, a few iterations more);
//  * a half piece holds at most SNELL_TRACE_MAX_NODES_GPU nodes (it is integrated once complete, so they are kept):
//    one cut there ends as a segment end at its last node and is counted in SNELL_COUNTER_PIECE_CUT;
//  * a half piece going down from anchor k stops as soon as it passes the previous anchor (trace_half_piece's
//    `stop_below`): that piece belongs to an earlier anchor (the estimator's rule, transport.glsl).
//
// The including file defines, before including this one, `vec3 piece_node_value(float t, Connection c)`: the
// integrand at a node (transport.glsl), and the loop-site count k_loop_sites_piece_node_value of its body.
#ifndef SNELL_SOLVER_ROOT_CURVE_GLSL
#define SNELL_SOLVER_ROOT_CURVE_GLSL

#include "lib/solver/connect.glsl"

/// Why a traced half piece ended (solver::PieceEnd).
const uint k_end_segment = 0u;
const uint k_end_edge = 1u;
const uint k_end_vanished = 2u;
const uint k_end_budget = 3u;

/// The receiver line t ∈ [t_lo, t_hi] with a unit direction, and the light point and medium of the query.
struct TraceLine {
    vec3 origin, dir;
    float t_lo, t_hi;
    vec3 l;              ///< the light point, or the unit ω_L towards a light at infinity
    bool l_at_infinity;
    float eta, eps_len;
    bool index_matched;
    float d_eff_min;
};

vec3 line_at(TraceLine line, float t) { return line.origin + t * line.dir; }

/// The root of one triangle near a prediction, for one receiver (root_curve.cpp's Probe).
struct Probe {
    bool converged;  ///< a root of the (extended) triangle's system was found near the prediction
    bool inside;     ///< and it lies in the triangle (half-open ownership)
    vec2 uv;
    vec3 p;
    int sign;        ///< sign of det(BᵀJ) (shading normals), 0 for flat and index-matched triangles
};

TriangleQuery trace_query(SolverTriangle t, TraceLine line, vec3 v) {
    // As solve_triangle sees the receiver (§10).
    return TriangleQuery(effective_receiver(t, v, line.eps_len), line.l, line.eta, line.eta > 1.0 ? 1.0 : -1.0,
                         line.eps_len, line.l_at_infinity);
}

int det_sign(SolverTriangle t, TriangleQuery q, vec2 uv) {
    vec3 t1 = normalize(t.p1 - t.p0), t2 = cross(t.ng, t1);  // the facet basis of jacobian_keeps_sign
    float det;
    if (!projected_jacobian_det(t, q, uv, t1, t2, det)) return 0;
    return det > 0.0 ? 1 : det < 0.0 ? -1 : 0;
}

/// The branch of a root (solver::branch_sign): the sign of det(BᵀJ) for shading-normal triangles, else 0.
int branch_sign(TraceLine line, Connection c, vec3 v) {
    if (c.is_flat || line.index_matched || !k_shading) return 0;
    SolverTriangle t = solver_triangle_from_gpu(solver_tris[c.triangle]);
    return det_sign(t, trace_query(t, line, v), barycentrics(t, c.p));
}

Probe probe(SolverTriangle t, TraceLine line, vec3 v, vec2 predicted) {
    Probe pr = Probe(false, false, vec2(0.0), vec3(0.0), 0);
    pr.converged = false, pr.inside = false, pr.uv = predicted, pr.p = vec3(0.0), pr.sign = 0;
    TriangleQuery q = trace_query(t, line, v);
    if (k_index_matched && line.index_matched) {
        if (!segment_hits_plane(t, v, line.l, line.l_at_infinity, pr.p)) return pr;
        pr.uv = barycentrics(t, pr.p);
    } else if (t.is_flat) {
        if (!k_flat) return pr;
        uint iterations;
        if (!solve_flat_plane(t, q, pr.p, iterations)) return pr;
        g_solver_newton += iterations;
        pr.uv = barycentrics(t, pr.p);
    } else {
        if (!k_shading) return pr;
        // Gauss–Newton from the prediction with the step clamp of a quarter triangle: it should find the root the
        // prediction is near, not wander to another (the caller checks the distance and the sign as well).
        if (!gauss_newton(t, q, pr.uv, 0.25) || !confirm_root(t, q, pr.uv) || !accept_root(t, q, pr.uv)) return pr;
        pr.p = t.p0 + point_offset_at(t, pr.uv);
        pr.sign = det_sign(t, q, pr.uv);
    }
    pr.converged = true;
    pr.inside = inside_owned(t, pr.uv, band_width(q, pr.p));
    return pr;
}

/// Which barycentric (0: 1 − u − v, 1: u, 2: v) crosses 0 first on the straight step from `a` (inside) to `b`.
int crossed_barycentric(vec2 a, vec2 b) {
    vec3 w_in = vec3(1.0 - a.x - a.y, a.x, a.y), w_out = vec3(1.0 - b.x - b.y, b.x, b.y);
    int edge = 0;
    float s = 2.0;
    for (int i = 0; i < 3; ++i) {  // unrolled by the compiler: no loop site
        if (!(w_out[i] < 0.0)) continue;
        float x = max(w_in[i], 0.0), si = x / (x - w_out[i]);
        if (si < s) s = si, edge = i;
    }
    return edge;
}

float barycentric_of(int edge, vec2 b) { return edge == 0 ? 1.0 - b.x - b.y : edge == 1 ? b.x : b.y; }

/// Triangles the point location may walk across in one step.
const int k_walk = 32;
const uint k_loop_sites_locate = 1u;

/// The shading-normal triangle near a point of the surface: walk from `from` across the edge of the most negative
/// barycentric until the point is inside, at most k_walk hops (root_curve.cpp's locate).
uint locate(uint from, vec3 p, out vec2 uv) {
    uint cur = from;
    uv = vec2(0.0);
    for (int hop = 0; hop <= k_walk; ++hop) {
        if (!solver_loop_tick(0u)) break;
        GpuSolverTriangle g = solver_tris[cur];
        uv = barycentrics(solver_triangle_from_gpu(g), p);
        vec3 w = vec3(1.0 - uv.x - uv.y, uv.x, uv.y);
        int edge = w.x <= w.y && w.x <= w.z ? 0 : w.y <= w.z ? 1 : 2;
        if (!(w[edge] < 0.0) || hop == k_walk) break;
        uint nb = g.neighbor[edge];
        if (nb == SNELL_NO_TRIANGLE || (solver_tris[nb].info.x & SNELL_TRI_FLAT) != 0u) break;
        cur = nb;
    }
    return cur;
}

/// The nodes of the half piece traced last, anchor first (their t and the integrand there).
float g_piece_t[SNELL_TRACE_MAX_NODES_GPU];
vec3 g_piece_value[SNELL_TRACE_MAX_NODES_GPU];
uint g_piece_nodes = 0u;

/// Per-invocation counters, flushed with the solver's (root_curve's part of SolverStats).
uint g_pieces = 0u, g_piece_node_count = 0u, g_pieces_cut = 0u;

/// A traced half piece: where and why it ended, and whether it passed `stop_below` (then it was abandoned).
struct HalfPiece {
    float t_end;
    uint end;
    bool passed_stop;
};

// Trace modes: a predicted step, the re-probe in the triangle where Gauss–Newton landed, a regula-falsi step.
const uint k_mode_step = 0u;
const uint k_mode_relocate = 1u;
const uint k_mode_edge = 2u;

const uint k_loop_sites_trace_body = 2u * k_loop_sites_locate + k_loop_sites_solve_flat_plane +
                                     k_loop_sites_gauss_newton + k_loop_sites_piece_node_value;

/// Follows root `start` (found for the receiver at t0, where the integrand is value0) in direction ±1 until its
/// piece ends, filling g_piece_t and g_piece_value (root_curve.cpp's trace_half_piece). Going down (direction −1), a node at or below `stop_below`
/// ends it with passed_stop = true: the piece reaches an earlier anchor.
HalfPiece trace_half_piece(TraceLine line, float t0, Connection start, vec3 value0, int direction, float stop_below) {
    HalfPiece res;
    res.t_end = t0, res.end = k_end_segment, res.passed_stop = false;
    uint tri = start.triangle;
    SolverTriangle t_start = solver_triangle_from_gpu(solver_tris[tri]);
    bool shading = !t_start.is_flat && !line.index_matched;
    float len = max(line.t_hi - line.t_lo, 0.0);
    float bound = direction > 0 ? line.t_hi : line.t_lo;
    float dir = float(direction);
    ++g_pieces;
    g_piece_nodes = 1u;
    g_piece_t[0] = t0;
    g_piece_value[0] = value0;
    vec2 uv = barycentrics(t_start, start.p);
    int sign0 = shading ? det_sign(t_start, trace_query(t_start, line, line_at(line, t0)), uv) : 0;

    float t = t0, t_prev = t0, h = (shading ? SNELL_TRACE_FIRST_STEP : SNELL_TRACE_FIRST_STEP_FLAT) * len;
    vec3 p = start.p, p_prev = start.p;
    float D = start.D;
    bool have_prev = false;
    uint mode = k_mode_step;
    // The step being tried, and the re-probe's triangle and prediction.
    float t_try = t0, step = 0.0;
    vec3 p_pred = p;
    uint cand = tri, reloc = tri;
    vec2 uv_reloc = uv;
    Probe pr = Probe(false, false, vec2(0.0), vec3(0.0), 0);
    // The regula-falsi bracket of an edge crossing: [ta, tb] with the crossing barycentric wa ≥ 0 > wb.
    int edge = 0, kept = 0, edge_it = 0;
    float ta = 0.0, tb = 0.0, wa = 0.0, wb = 0.0;
    vec3 pe = p;
    vec2 uve = uv;
    for (;;) {
        if (!solver_loop_tick(k_loop_sites_trace_body)) {
            res.end = k_end_budget, res.t_end = t;
            break;
        }
        if (mode == k_mode_step) {
            if (dir * (bound - t) <= 0.0) {
                res.end = k_end_segment, res.t_end = bound;
                break;
            }
            if (g_piece_nodes >= SNELL_TRACE_MAX_NODES_GPU) {
                res.end = k_end_budget, res.t_end = t;
                break;
            }
            t_try = t + dir * h;
            if (dir * (t_try - bound) >= 0.0) t_try = bound;
            step = abs(t_try - t);
            // Predict P linearly in t (world space), find the triangle holding the prediction, solve there; the
            // first step in the start's own triangle (the CPU twin says why).
            p_pred = have_prev ? p + (p - p_prev) * ((t_try - t) / (t - t_prev)) : p;
            cand = tri;
            vec2 uv_pred = uv;
            if (shading && have_prev) cand = locate(tri, p_pred, uv_pred);
            pr = probe(solver_triangle_from_gpu(solver_tris[cand]), line, line_at(line, t_try), uv_pred);
            // Gauss–Newton may land just outside the predicted triangle: re-probe once where it landed.
            if (shading && pr.converged && !pr.inside) {
                reloc = locate(cand, pr.p, uv_reloc);
                if (reloc != cand) {
                    mode = k_mode_relocate;
                    continue;
                }
            }
        } else if (mode == k_mode_relocate) {
            Probe p2 = probe(solver_triangle_from_gpu(solver_tris[reloc]), line, line_at(line, t_try), uv_reloc);
            if (p2.converged) pr = p2, cand = reloc;
            mode = k_mode_step;
        } else {
            // k_mode_edge: one Illinois step on the crossing barycentric, while the bracket is wide.
            bool done = !(edge_it < 8 && abs(tb - ta) > 1e-6 * len);
            if (!done) {
                ++edge_it;
                float tm = tb - wb * (tb - ta) / (wb - wa);
                // Inside the bracket, or its middle: where the root left by the ownership band of an edge, not by a
                // barycentric turning negative, wb ≥ 0 and the secant points outside.
                if (!(tm > min(ta, tb) && tm < max(ta, tb))) tm = 0.5 * (ta + tb);
                Probe pm = probe(solver_triangle_from_gpu(solver_tris[tri]), line, line_at(line, tm), uv);
                if (!pm.converged) {
                    done = true;
                } else {
                    float wm = barycentric_of(edge, pm.uv);
                    pe = pm.p, uve = pm.uv;
                    if (wm >= 0.0) {
                        ta = tm, wa = wm;
                        if (kept == -1) wb *= 0.5;  // Illinois: halve the end that stayed
                        kept = -1;
                    } else {
                        tb = tm, wb = wm;
                        if (kept == 1) wa *= 0.5;
                        kept = 1;
                    }
                }
            }
            if (!done) continue;
            res.end = k_end_edge;
            res.t_end = 0.5 * (ta + tb);
            Connection c;
            SolverTriangle te = solver_triangle_from_gpu(solver_tris[tri]);
            if (build_connection(te, Root(pe, uve, tri), line_at(line, res.t_end), line.l, line.l_at_infinity, line.eta, line.eps_len,
                                 line.index_matched, line.d_eff_min, c)) {
                g_piece_t[g_piece_nodes] = res.t_end;
                g_piece_value[g_piece_nodes] = piece_node_value(res.t_end, c);
                ++g_piece_nodes;
                ++g_piece_node_count;
            }
            break;
        }
        // The same root: near the prediction (relative to its last move) and on the same side of any fold.
        SolverTriangle tc = solver_triangle_from_gpu(solver_tris[cand]);
        bool same = pr.converged &&
                    (!shading || (pr.sign == sign0 && length(pr.p - p_pred) <= max(0.2 * tc.radius, 2.0 * length(p - p_prev))));
        if (same && pr.inside) {
            Connection c;
            if (build_connection(tc, Root(pr.p, pr.uv, cand), line_at(line, t_try), line.l, line.l_at_infinity, line.eta, line.eps_len,
                                 line.index_matched, line.d_eff_min, c)) {
                g_piece_t[g_piece_nodes] = t_try;
                g_piece_value[g_piece_nodes] = piece_node_value(t_try, c);
                ++g_piece_nodes;
                ++g_piece_node_count;
                if (direction < 0 && t_try <= stop_below) {
                    res.passed_stop = true, res.end = k_end_segment, res.t_end = t_try;
                    break;
                }
                // Step control on the irradiance (1/D) and, for flat triangles, on the distance to the edges.
                float change = abs(c.D / D - 1.0) / (shading ? SNELL_TRACE_TARGET_CHANGE : SNELL_TRACE_TARGET_CHANGE_FLAT);
                if (!shading) change = max(change, length(pr.uv - uv) / SNELL_TRACE_TARGET_MOVE);
                t_prev = t, p_prev = p;
                t = t_try, p = pr.p, uv = pr.uv, D = c.D, tri = cand;
                have_prev = true;
                h = min((shading ? SNELL_TRACE_MAX_STEP : SNELL_TRACE_MAX_STEP_FLAT) * len,
                        step * clamp(1.0 / max(change, 1e-12), 0.5, 2.0));
                continue;
            }
        } else if (same && !shading) {
            // A flat triangle's root left it across an edge between t and t_try: regula falsi (Illinois) on the
            // barycentric that crossed finds the crossing, and a last node there closes the trapezoids.
            edge = crossed_barycentric(uv, pr.uv);
            ta = t, tb = t_try, wa = max(barycentric_of(edge, uv), 0.0), wb = barycentric_of(edge, pr.uv);
            pe = pr.p, uve = pr.uv;
            kept = 0, edge_it = 0;
            mode = k_mode_edge;
            continue;
        }
        // No root of this piece at t_try: halve towards the last node until the bracket is fine enough.
        h = 0.5 * step;
        if (h < SNELL_TRACE_VANISH_RESOLUTION * len) {
            res.end = k_end_vanished;
            res.t_end = t + dir * h;  // the middle of the bracket [t, t + 2h]
            break;
        }
    }
    if (res.end == k_end_budget) {
        // Cut: integrated to its last node as if the segment ended there (a small loss, counted).
        ++g_pieces_cut;
        res.end = k_end_segment;
    }
    return res;
}

const uint k_loop_sites_integrate_half_piece = 2u;

/// root_curve.cpp's fitted_panel_weight per channel: B(x) = (eˣ − 1 − x)/x² (A(x) = B(−x)), the series
/// Σ xⁿ/(n + 2)!, n = 0…8, below |x| = 0.5 so f32 keeps its digits (Horner, no loop: lavapipe counts loop
/// iterations against its budget), |x| clamped at 40.
vec3 fitted_panel_weight(vec3 x) {
    x = clamp(x, vec3(-40.0), vec3(40.0));
    vec3 series = 1.0 / 2.0 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0 + x * (1.0 / 720.0 + x * (1.0 / 5040.0 +
                  x * (1.0 / 40320.0 + x * (1.0 / 362880.0 + x * (1.0 / 3628800.0))))))));
    vec3 closed = (exp(x) - 1.0 - x) / (x * x);
    return mix(closed, series, lessThan(abs(x), vec3(0.5)));  // a selection: closed's 0/0 at x = 0 is not used
}

/// One exponentially fitted trapezoid of length h from fa to fb, transmittance rate σ over the signed t-extent dt.
vec3 fitted_panel(float h, vec3 fa, vec3 fb, vec3 sigma, float dt) {
    vec3 x = sigma * dt;
    return h * (fa * fitted_panel_weight(-x) + fb * fitted_panel_weight(x));
}

/// ∫₀^Δ f·e^{−σ s} ds: the value held over an edge's partial panel (root_curve.cpp's held_panel), the series
/// Σ (−x)ⁿ/(n + 1)! below 0.5.
vec3 held_panel(float delta, vec3 f, vec3 sigma) {
    vec3 x = min(sigma * delta, vec3(40.0)), y = -x;
    vec3 series = 1.0 + y * (1.0 / 2.0 + y * (1.0 / 6.0 + y * (1.0 / 24.0 + y * (1.0 / 120.0 + y * (1.0 / 720.0 +
                  y * (1.0 / 5040.0 + y * (1.0 / 40320.0 + y * (1.0 / 362880.0))))))));
    vec3 closed = (1.0 - exp(-x)) / x;
    return delta * f * mix(closed, series, lessThan(x, vec3(0.5)));
}

/// ∫ value dt over g_piece_* from the anchor to t_end by the rule matching the end, on every `stride`-th node (the
/// first and last kept), each panel exponentially fitted to the transmittance e^{−σ t} inside the values:
/// root_curve.cpp's integrate_half_piece.
vec3 integrate_half_piece(float t_end, uint end, uint stride, vec3 sigma) {
    uint n = g_piece_nodes;
    if (n == 0u) return vec3(0.0);
    vec3 sum = vec3(0.0);
    // Node k of the rule is node min(k·stride, n − 1) of the piece; m + 1 nodes in all.
    uint m = (n - 1u + stride - 1u) / stride;
    if (end != k_end_vanished) {
        for (uint k = 1u; k <= m; ++k) {
            if (!solver_loop_tick(0u)) break;
            uint i = min(k * stride, n - 1u), j = (k - 1u) * stride;
            float dt = g_piece_t[i] - g_piece_t[j];
            sum += fitted_panel(abs(dt), g_piece_value[j], g_piece_value[i], sigma, dt);
        }
        // To an edge: the last value held over the last, partial panel (the contribution jumps there).
        if (end == k_end_edge) sum += held_panel(abs(t_end - g_piece_t[n - 1u]), g_piece_value[n - 1u], sigma);
        return sum;
    }
    // To a vanished end (a fold: value ∝ |t − t_f|^(−1/2)): t = t_end ∓ u², dt = 2u du, g = 2u·value is finite.
    float u_prev = sqrt(abs(t_end - g_piece_t[0])), t_prev = g_piece_t[0];
    vec3 g_prev = 2.0 * u_prev * g_piece_value[0];
    float u_last = u_prev, u_before = u_prev;
    vec3 g_last = g_prev, g_before = g_prev;
    for (uint k = 1u; k <= m; ++k) {
        if (!solver_loop_tick(0u)) break;
        uint i = min(k * stride, n - 1u);
        float u = sqrt(abs(t_end - g_piece_t[i]));
        vec3 g = 2.0 * u * g_piece_value[i];
        sum += fitted_panel(abs(u_prev - u), g_prev, g, sigma, g_piece_t[i] - t_prev);
        u_before = u_prev, g_before = g_prev;
        u_prev = u, g_prev = g, t_prev = g_piece_t[i];
        u_last = u, g_last = g;
    }
    vec3 g0 = g_last;
    if (m >= 1u && u_before > u_last) g0 = g_last + (g_last - g_before) * (u_last / (u_before - u_last));
    g0 = clamp(g0, vec3(0.0), 2.0 * g_last);  // a fold's g is nearly constant near u = 0
    sum += 0.5 * u_last * (g_last + g0);
    return sum;
}

/// The renderer's rule: Richardson's correction I + (I − I₂)/3 of the trapezoids (I₂ on every other node), clamped
/// at 0 (root_curve.cpp's integrate_half_piece_corrected).
vec3 integrate_half_piece_corrected(float t_end, uint end, vec3 sigma) {
    vec3 fine = integrate_half_piece(t_end, end, 1u, sigma);
    vec3 coarse = integrate_half_piece(t_end, end, 2u, sigma);
    return max(fine + (fine - coarse) / 3.0, vec3(0.0));
}

#endif
