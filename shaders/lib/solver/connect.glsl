// The per-receiver query (method.md §9.1) in f32, GLSL twin of renderer/solver/connect.cpp: position–normal tree
// traversal with a fixed 64-entry stack and culling in the measured order (§6.6, §7.5), one-triangle solves,
// de-duplication, then effective distance and Fresnel transmittance for each accepted root. Visibility is the
// caller's job.
//
// Needs, declared by the including shader before this file: pn_nodes[] (GpuPnNode), solver_tris[]
// (GpuSolverTriangle), media[] (GpuMedium), counters[] (uint), `uint g_loop` and `bool loop_budget_left()`.
//
//   uint n = find_connections(medium, v, l);          // results in g_connections[0 .. n-1]
//   uint n = find_connections(medium, v, l, d_eff_min);  // with the effective-distance clamp of §8.6 (counted)
//   uint n = find_connections(medium, v, w_l, d_eff_min, true);  // a light at infinity in the unit direction w_l
//   uint n = find_connections(medium, v, l, d_eff_min, false, spot);  // culling what a spot's cone cannot reach
//
// Every loop here stops when loop_budget_left() turns false (counted once per invocation in
// counters[SNELL_COUNTER_BUDGET_HITS]); g_loop then bounds lavapipe's count for the invocation when the caller's
// loops follow solver_types.glsl's accounting: a caller loop whose body calls find_connections adds
// k_loop_sites_find_connections at each of its iterations. Solver counters go to counters[] once per call.
#ifndef SNELL_SOLVER_CONNECT_GLSL
#define SNELL_SOLVER_CONNECT_GLSL

#include "lib/optics.glsl"
#include "lib/solver/features.glsl"
#include "lib/solver/solver_types.glsl"
#include "lib/solver/boundary_mesh.glsl"
#include "lib/solver/cull.glsl"
#include "lib/solver/effective_distance.glsl"
#include "lib/solver/triangle_solve.glsl"

/// The last query's connections (the caller reads entries 0 .. find_connections() − 1).
Connection g_connections[SNELL_MAX_CONNECTIONS];

/// Depth of the traversal stack (method.md §7.5); the measured maximum tree depth is 13.
const int k_pn_stack_size = 64;

/// Segment V–L against a triangle's plane (Möller–Trumbore): the straight connection of an index-matched boundary;
/// for a light at infinity (`l` = ω_L) the ray V + s·ω_L, s > 0. Whether the point lies inside is left to the
/// half-open ownership test (the CPU's shared-edge fix).
bool segment_hits_plane(SolverTriangle t, vec3 v, vec3 l, bool l_at_infinity, out vec3 p) {
    p = vec3(0.0);
    vec3 d = l_at_infinity ? l : l - v, e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    vec3 pv = cross(d, e2);
    float det = dot(e1, pv);
    if (abs(det) < 1e-30) return false;
    vec3 tv = v - t.p0;
    vec3 qv = cross(tv, e1);
    float s = dot(e2, qv) / det;
    if (!(s > 0.0 && (s < 1.0 || l_at_infinity))) return false;
    p = v + s * d;
    return true;
}

/// Per-triangle culls in the order of §6.6: plane sidedness, H-cone, exact spindle, critical-angle cone; then a spot
/// light's cone.
bool triangle_survives(CullFrame frame, SolverTriangle t, bool index_matched) {
    ++g_solver_triangles;
    if (t.sliver) return false;
    if (cull_plane_sidedness(frame, t)) return false;
    if (index_matched) return !cull_spot_cone(frame, t.center, t.radius);
    SphereView sv = view_sphere(frame, t.center, t.radius);
    if (cull_half_vector_cone(frame, sv, t.cone)) return false;
    if (cull_spindle_exact(frame, t.center, t.radius)) return false;
    if (cull_critical_angle(frame, sv, t.cone)) return false;
    return !cull_spot_cone(frame, t.center, t.radius);
}

/// Node culls in the order of §6.6: cone sidedness, critical angle, spindle, H-cone; then a spot light's cone.
bool node_survives(CullFrame frame, GpuPnNode n, bool index_matched) {
    ++g_solver_nodes;
    vec3 center = pn_node_center(n);
    float radius = pn_node_radius(n);
    NormalCone cone = pn_node_cone(n);
    SphereView sv = view_sphere(frame, center, radius);
    if (cull_cone_sidedness(sv, cone)) return false;
    if (index_matched) {
        // Zero-width spindle: the straight segment itself (slack: the f32 rounding of the distance); for a light at
        // infinity the segment to V + 2(|C − V| + r)ω_L, which holds every point of the ray within r of C.
        float reach = 2.0 * (length(center - frame.v) + radius);
        vec3 far_end = frame.l_at_infinity ? frame.v + reach * frame.l : frame.l;
        float slack = tol_angle * (frame.l_at_infinity ? reach : frame.ell);
        if (point_segment_distance(center, frame.v, far_end) > radius * (1.0 + 1e-5) + slack) return false;
        return !cull_spot_cone(frame, center, radius);
    }
    if (cull_critical_angle(frame, sv, cone)) return false;
    if (cull_spindle_node(frame, sv, center, radius)) return false;
    if (cull_half_vector_cone(frame, sv, cone)) return false;
    return !cull_spot_cone(frame, center, radius);
}

/// Solves triangle `index` (global into solver_tris[]), appending to g_roots. The C++ solve() also runs the culls;
/// here the traversal runs them while it collects the candidates (find_connections).
void solve(uint index, TriangleQuery tq, bool index_matched) {
    SolverTriangle t = solver_triangle_from_gpu(solver_tris[index]);
    if (k_index_matched && index_matched) {
        vec3 p;
        if (!segment_hits_plane(t, tq.v, tq.l, tq.l_at_infinity, p)) return;
        vec2 uv = barycentrics(t, p);
        float beta = band_width(tq, p);
        if (!inside_owned(t, uv, beta)) return;
        push_unique(Root(p, uv, index), beta);
        return;
    }
    solve_triangle(t, index, tq);
}

// Loop sites (solver_types.glsl's accounting).
const uint k_loop_sites_solve = k_loop_sites_push_unique + k_loop_sites_solve_triangle;
const uint k_loop_sites_traversal_body = 1u;  ///< a leaf's triangle loop
const uint k_loop_sites_batch_body = 1u + k_loop_sites_traversal_body + 1u + k_loop_sites_solve;
/// Every loop site of find_connections (it pays them itself when called; a caller's loop whose body calls it adds them
/// to its ticks, for the iterations where it is not called).
const uint k_loop_sites_find_connections = 1u + k_loop_sites_batch_body + 1u;

/// Surviving triangles collected by the traversal before they are solved (one batch; more batches if it fills).
const uint k_candidate_capacity = 128u;

/// Adds this query's counters to counters[] (one atomic per non-zero counter) and clears them.
void flush_solver_counters(uint roots) {
    if (g_solver_nodes > 0u) atomicAdd(counters[SNELL_COUNTER_NODES], g_solver_nodes);
    if (g_solver_triangles > 0u) atomicAdd(counters[SNELL_COUNTER_TRIANGLES], g_solver_triangles);
    if (roots > 0u) atomicAdd(counters[SNELL_COUNTER_ROOTS], roots);
    if (g_solver_newton > 0u) atomicAdd(counters[SNELL_COUNTER_NEWTON], g_solver_newton);
    if (g_solver_stack_overflows > 0u) atomicAdd(counters[SNELL_COUNTER_STACK_OVERFLOW], g_solver_stack_overflows);
    if (g_solver_root_overflows > 0u) atomicAdd(counters[SNELL_COUNTER_ROOT_OVERFLOW], g_solver_root_overflows);
    if (g_solver_clamped > 0u) atomicAdd(counters[SNELL_COUNTER_CLAMPED], g_solver_clamped);
    g_solver_nodes = g_solver_triangles = g_solver_newton = 0u;
    g_solver_stack_overflows = g_solver_root_overflows = g_solver_clamped = 0u;
}

/// The connection of root `r` of triangle `t` for receiver `v` and light point `l`: directions, Fresnel
/// transmittance and effective distance (twin of solver::build_connection). False where a leg is shorter than ε_len,
/// the light leg grazes or D is not finite. D below η²·d_eff_min² is clamped to it and counted (§8.6; 0 = off).
/// `l_at_infinity`: `l` is the unit ω_L towards a directional light, D is D∞ (§8.4) and never clamped.
bool build_connection(SolverTriangle t, Root r, vec3 v, vec3 l, bool l_at_infinity, float eta, float eps_len,
                      bool index_matched, float d_eff_min, out Connection c) {
    c.p = r.p;
    c.triangle = r.triangle;
    c.scene_triangle = t.scene_triangle;
    c.is_flat = t.is_flat;
    c.n_g = t.ng;
    c.n_s = t.is_flat ? t.ng : normalize((1.0 - r.uv.x - r.uv.y) * t.n0 + r.uv.x * t.n1 + r.uv.y * t.n2);
    c.w_v = vec3(0.0), c.w_l = vec3(0.0);
    c.cos_l = 0.0, c.cos_v = 0.0, c.transmittance = 0.0, c.D = 0.0;
    // The receiver the root was solved for: V pushed under this triangle's plane when it lies on it (§10).
    vec3 to_v = effective_receiver(t, v, eps_len) - r.p, to_l = l_at_infinity ? l : l - r.p;
    c.d_v = length(to_v), c.d_l = l_at_infinity ? k_infinite_distance : length(to_l);
    if (!(c.d_v > eps_len) || !(c.d_l > eps_len)) return false;
    c.w_v = to_v / c.d_v, c.w_l = l_at_infinity ? l : to_l / c.d_l;
    c.cos_l = dot(c.w_l, c.n_s);
    c.cos_v = -dot(c.w_v, c.n_s);
    if (!(c.cos_l > tol_grazing) || !(c.cos_v > 0.0)) return false;  // grazing: T → 0 and D → ∞ (§8.5)
    c.transmittance = fresnel_transmittance_connection(c.cos_l, c.cos_v, eta);
    if (l_at_infinity) {
        // D∞ (§8.4); a straight beam keeps its cross-section, D∞ = 1. No clamp: a beam has no distance.
        if (index_matched) c.D = 1.0;
        else if (t.is_flat) c.D = effective_distance_flat_at_infinity(c.cos_l, c.cos_v, eta);
        else if (k_shading) c.D = effective_distance_ray_differential(t, r.p, c.w_v, c.w_l, c.d_v, c.d_l, eta, true);
        else c.D = 0.0;
        return c.D > 0.0 && !isinf(c.D) && !isnan(c.D);
    }
    if (index_matched) c.D = (c.d_v + c.d_l) * (c.d_v + c.d_l);
    else if (t.is_flat) c.D = effective_distance_flat(c.d_v, c.d_l, c.cos_l, c.cos_v, eta);
    else if (k_shading) c.D = effective_distance_ray_differential(t, r.p, c.w_v, c.w_l, c.d_v, c.d_l, eta);
    else c.D = 0.0;
    if (!(c.D > 0.0) || isinf(c.D) || isnan(c.D)) return false;
    float floor_d = eta * eta * d_eff_min * d_eff_min;
    if (d_eff_min > 0.0 && c.D < floor_d) {
        c.D = floor_d;
        ++g_solver_clamped;
    }
    return true;
}

/// Finds the connections from receiver `v` (inside medium `medium`) to light point `l` (outside), or with
/// `l_at_infinity` to a light at infinity in the unit direction `l`, into g_connections and returns their number.
/// D below η²·d_eff_min² is clamped to it and counted (§8.6; 0 = off; point lights only). An active `spot` (a spot
/// light at l) culls what its cone cannot reach: only roots whose falloff is exactly 0 are left out (not for roots
/// that are followed beyond their receiver: integrate's pieces run on into the cone).
uint find_connections(uint medium, vec3 v, vec3 l, float d_eff_min, bool l_at_infinity, SpotCone spot) {
    solver_loop_sites(k_loop_sites_find_connections);
    g_root_count = 0u;
    GpuMedium m = media[medium];
    if (m.range.z == 0u) return 0u;
    float eta = m.sigma_a_eta.w;
    bool index_matched = k_index_matched && (m.range.w & SNELL_MEDIUM_INDEX_MATCHED) != 0u;
    CullFrame frame = make_cull_frame(v, l, eta, l_at_infinity);
    TriangleQuery tq = TriangleQuery(v, l, eta, eta > 1.0 ? 1.0 : -1.0, m.scale.y, l_at_infinity);
    set_spot_cone(frame, spot, tq.eps_len);
    if (!l_at_infinity && length(l - v) < tq.eps_len) return 0u;

    // Two phases per batch, in the CPU's order: the traversal culls nodes and triangles and collects the survivors,
    // then they are solved. Interleaving the solve into the traversal, as the C++ twin does, makes lavapipe run the
    // solver's ten loop sites (masked) at every node visited, tripling the loop count (solver_types.glsl).
    uint stack[k_pn_stack_size];
    int sp = 0;
    stack[sp++] = m.range.x;
    uint candidates[k_candidate_capacity];
    while (sp > 0) {  // batches: one, unless the candidates overflow the list
        if (!solver_loop_tick(k_loop_sites_batch_body)) break;
        uint n_candidates = 0u;
        while (sp > 0 && n_candidates + 4u <= k_candidate_capacity) {  // leaves hold at most 4 triangles
            if (!solver_loop_tick(k_loop_sites_traversal_body)) break;
            GpuPnNode n = pn_nodes[stack[--sp]];
            if (!node_survives(frame, n, index_matched)) continue;
            if (pn_node_leaf(n)) {
                for (uint i = n.link.x; i < n.link.x + n.link.y; ++i) {
                    if (!solver_loop_tick(0u)) break;
                    if (triangle_survives(frame, solver_triangle_from_gpu(solver_tris[i]), index_matched))
                        candidates[n_candidates++] = i;
                }
                continue;
            }
            if (sp + 2 > k_pn_stack_size) {
                ++g_solver_stack_overflows;  // counted, never silent; trees are ~log2(n/4) deep
                continue;
            }
            stack[sp++] = n.link.y;
            stack[sp++] = n.link.x;
        }
        for (uint c = 0u; c < n_candidates; ++c) {
            if (!solver_loop_tick(k_loop_sites_solve)) break;
            solve(candidates[c], tq, index_matched);
        }
    }

    uint count = 0u;
    for (uint i = 0u; i < g_root_count; ++i) {
        if (!solver_loop_tick(0u)) break;
        Root r = g_roots[i];
        Connection c;
        if (build_connection(solver_triangle_from_gpu(solver_tris[r.triangle]), r, v, l, l_at_infinity, eta, tq.eps_len,
                             index_matched, d_eff_min, c))
            g_connections[count++] = c;
    }
    flush_solver_counters(count);
    return count;
}

uint find_connections(uint medium, vec3 v, vec3 l, float d_eff_min, bool l_at_infinity) {
    return find_connections(medium, v, l, d_eff_min, l_at_infinity, k_no_spot);
}
uint find_connections(uint medium, vec3 v, vec3 l, float d_eff_min) { return find_connections(medium, v, l, d_eff_min, false); }
uint find_connections(uint medium, vec3 v, vec3 l) { return find_connections(medium, v, l, 0.0, false); }

#endif
