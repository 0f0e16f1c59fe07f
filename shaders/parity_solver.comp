// Parity harness for the GLSL solver twins (lib/solver/*.glsl, lib/optics, phase, rng): one invocation per test case,
// the push constant's mode picks the function family; tests/parity/solver_parity_test.cpp runs the C++ twins on the
// same inputs and compares. Inputs are 8 uvec4 per case (floats as bits; slot 7.x flags a light at infinity), outputs
// out_stride uvec4 per case.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/layouts.h"

// 64 invocations per workgroup, or 1: lavapipe runs 8 invocations per SIMD group and its loop limit counts the GROUP's
// loop iterations, so a workgroup of one is the only layout whose limit is the invocation's own g_loop
// (tests/parity/connect_parity_test.cpp compares both).
layout(local_size_x_id = 100) in;

layout(std430, binding = 0) readonly buffer Cases { uvec4 cases[]; };
layout(std430, binding = 1) writeonly buffer Results { uvec4 results[]; };
layout(std430, binding = SNELL_BINDING_MEDIA) readonly buffer MediumBuffer { GpuMedium media[]; };
layout(std430, binding = SNELL_BINDING_PN_NODES) readonly buffer PnNodeBuffer { GpuPnNode pn_nodes[]; };
layout(std430, binding = SNELL_BINDING_SOLVER_TRIANGLES) readonly buffer SolverTriangleBuffer { GpuSolverTriangle solver_tris[]; };
layout(std430, binding = SNELL_BINDING_COUNTERS) buffer CounterBuffer { uint counters[]; };
/// x: mode (+ k_probe_flag), y: cases, z: out_stride, w: first case
layout(push_constant) uniform Push { uvec4 mode_count_stride; } push;

/// Loop iterations of this invocation, shared by every loop (lavapipe's budget, docs/platform.md).
uint g_loop = 0u;
bool loop_budget_left() { return g_loop < SNELL_LOOP_BUDGET; }
void loop_count(uint n) { g_loop += n; }

const uint k_sampler = 0u;  // rng_make's default here; the sampler parity cases set Rng.sampler themselves
#include "lib/rng.glsl"
#include "lib/phase.glsl"
#include "lib/solver/connect.glsl"
#include "lib/tonemap.glsl"

// Modes (the test's enum Mode).
const uint k_mode_cull = 0u, k_mode_flat = 1u, k_mode_residual = 2u, k_mode_gauss_newton = 3u;
const uint k_mode_solve_triangle = 4u, k_mode_effective_distance = 5u, k_mode_optics = 6u, k_mode_rng = 7u;
const uint k_mode_sampling = 9u;
const uint k_mode_connect = 8u;
/// With this bit in the mode, a probe loop runs after the case until lavapipe's limit ends it, and the last result
/// slot receives (g_loop, the limit consumed before the probe): the test of solver_types.glsl's accounting.
const uint k_probe_flag = 0x100u;

uint g_case = 0u;
vec4 in_f(uint k) { return uintBitsToFloat(cases[8u * g_case + k]); }
uvec4 in_u(uint k) { return cases[8u * g_case + k]; }
void out_f(uint k, vec4 v) { results[push.mode_count_stride.z * g_case + k] = floatBitsToUint(v); }
void out_u(uint k, uvec4 v) { results[push.mode_count_stride.z * g_case + k] = v; }

SolverTriangle case_triangle(uint index) { return solver_triangle_from_gpu(solver_tris[index]); }
/// Slot 7.x = 1: the case's light is at infinity (a directional light) and slot 1's xyz is the unit ω_L towards it.
bool case_at_infinity() { return in_u(7u).x == 1u; }
TriangleQuery case_query() {
    vec4 a = in_f(0u), b = in_f(1u);
    return TriangleQuery(a.xyz, b.xyz, a.w, a.w > 1.0 ? 1.0 : -1.0, b.w, case_at_infinity());
}

void run_cull() {
    vec4 a = in_f(0u), b = in_f(1u), sphere = in_f(2u), axis = in_f(3u), cs = in_f(4u);
    CullFrame f = make_cull_frame(a.xyz, b.xyz, a.w, case_at_infinity());
    SphereView s = view_sphere(f, sphere.xyz, sphere.w);
    NormalCone cone = NormalCone(axis.xyz, axis.w, cs.x, cs.y);
    uint bits = 0u;
    if (cull_cone_sidedness(s, cone)) bits |= 1u;
    if (cull_critical_angle(f, s, cone)) bits |= 2u;
    if (cull_spindle_node(f, s, sphere.xyz, sphere.w)) bits |= 4u;
    if (cull_spindle_exact(f, sphere.xyz, sphere.w)) bits |= 8u;
    if (cull_half_vector_cone(f, s, cone)) bits |= 16u;
    if (cull_plane_sidedness(f, case_triangle(floatBitsToUint(cs.z)))) bits |= 32u;
    if (s.contains) bits |= 64u;
    out_u(0u, uvec4(bits, 0u, 0u, 0u));
    out_f(1u, vec4(s.sin_v, s.cos_v, s.sin_l, s.cos_l));
    out_f(2u, vec4(f.rho_max, f.spindle_r, f.spindle_c, f.ell));
}

void run_flat() {
    solver_loop_sites(k_loop_sites_solve_flat_plane);
    SolverTriangle t = case_triangle(in_u(2u).x);
    vec3 p;
    uint iterations;
    bool ok = solve_flat_plane(t, case_query(), p, iterations);
    out_f(0u, vec4(p, ok ? 1.0 : 0.0));
    out_u(1u, uvec4(iterations, 0u, 0u, 0u));
}

void run_residual() {
    SolverTriangle t = case_triangle(floatBitsToUint(in_f(2u).z));
    TriangleQuery q = case_query();
    Residual r = evaluate_residual(t, q, in_f(2u).xy);
    vec3 du = vec3(0.0), dv = vec3(0.0);
    if (r.valid) residual_jacobian(t, q, r, du, dv);
    out_f(0u, vec4(r.f, r.valid ? 1.0 : 0.0));
    out_f(1u, vec4(du, r.d_v));
    out_f(2u, vec4(dv, r.d_l));
    out_f(3u, vec4(r.p, r.h_len));
    out_f(4u, vec4(r.valid ? residual_tolerance(q, r) : 0.0, 0.0, 0.0, 0.0));
}

void run_gauss_newton() {
    vec4 c = in_f(2u);
    SolverTriangle t = case_triangle(floatBitsToUint(c.z));
    TriangleQuery q = case_query();
    vec2 uv = c.xy;
    solver_loop_sites(k_loop_sites_gauss_newton);
    bool ok = gauss_newton(t, q, uv, c.w);
    bool accepted = ok && accept_root(t, q, uv);
    Residual r = evaluate_residual(t, q, uv);
    out_f(0u, vec4(uv, ok ? 1.0 : 0.0, accepted ? 1.0 : 0.0));
    out_f(1u, vec4(r.valid ? length(r.f) : -1.0, straight_line_seed(t, q), 0.0));
    SubTriangle whole = SubTriangle(vec2(0.0), vec2(1.0, 0.0), vec2(0.0, 1.0), 0);
    uint gn_iterations = g_solver_newton;  // the run's Gauss–Newton iterations (heuristic_verdict adds none)
    out_u(2u, uvec4(heuristic_verdict(t, q, whole, float(SNELL_HEURISTIC_KAPPA), SNELL_HEURISTIC_DEPTH), gn_iterations, 0u, 0u));
}

void run_solve_triangle() {
    uint index = in_u(2u).x;
    g_root_count = 0u;
    solver_loop_sites(k_loop_sites_solve_triangle);
    solve_triangle(case_triangle(index), index, case_query());
    out_u(0u, uvec4(g_root_count, g_loop, 0u, 0u));
    solver_loop_sites(1u);
    for (uint k = 0u; k < 6u; ++k) {
        if (!solver_loop_tick(0u)) break;
        out_f(1u + k, k < g_root_count ? vec4(g_roots[k].p, 1.0) : vec4(0.0));
    }
}

void run_effective_distance() {
    vec4 a = in_f(0u), b = in_f(1u);
    float flat_d = effective_distance_flat(a.x, a.y, a.z, a.w, b.x);
    SolverTriangle t = case_triangle(floatBitsToUint(b.y));
    float ray_d = effective_distance_ray_differential(t, in_f(2u).xyz, in_f(3u).xyz, in_f(4u).xyz, b.z, b.w, b.x);
    out_f(0u, vec4(flat_d, ray_d, 0.0, 0.0));
}

void run_optics() {
    vec4 a = in_f(0u), b = in_f(1u);
    float cos_t;
    float fr = fresnel_dielectric(b.x, b.y, b.z, cos_t);
    out_f(0u, vec4(fresnel_transmittance_connection(a.x, a.y, a.z), fr, cos_t, hg_phase(b.w, a.w)));
    // Slot 2: a thin pane's (signed cos_i, ior, transmission); out 1: its split (mirror, pass, diffuse).
    vec4 p = in_f(2u);
    out_f(1u, vec4(pane_split(p.x, p.y, p.z), 0.0));
}

void run_rng() {
    uvec4 v = in_u(0u);
    out_u(0u, pcg4d(v));
    out_u(1u, uvec4(floatBitsToUint(u32_to_unit_float(v.x)), 0u, 0u, 0u));
    // Slot 1: (pixel, sample, seed, dimension) of a Sobol stream; out 2: its 32 bits at that dimension.
    uvec4 k = in_u(1u);
    Rng r = Rng(k.x, k.y, k.z, k.w, 1u);
    out_u(2u, uvec4(rng_next_u32(r), 0u, 0u, 0u));
}

// Slot 0: a unit normal n; slot 1: (cos_max, u0, u1); slot 2: (linear rgb, exposure), slot 3.x: the tone mapper.
// Out 0, 1: orthonormal_basis(n); out 2: sample_uniform_cap(n, ...); out 3: tone_map.
void run_sampling() {
    vec3 n = in_f(0u).xyz, t, b;
    orthonormal_basis(n, t, b);
    out_f(0u, vec4(t, 0.0));
    out_f(1u, vec4(b, 0.0));
    vec4 c = in_f(1u);
    out_f(2u, vec4(sample_uniform_cap(n, c.x, c.y, c.z), 0.0));
    vec4 m = in_f(2u);
    out_f(3u, vec4(tone_map(m.xyz, in_u(3u).x, m.w), 0.0));
}

void run_connect() {
    vec4 a = in_f(0u), b = in_f(1u);
    uint n = find_connections(floatBitsToUint(a.w), a.xyz, b.xyz, b.w, case_at_infinity());
    out_u(0u, uvec4(n, g_loop, g_solver_budget_hit ? 1u : 0u, g_root_count));  // w: roots before finalising
    // (The results buffer is zeroed by the host, so only the n connections are written.)
    solver_loop_sites(1u);
    for (uint k = 0u; k < n; ++k) {
        if (!solver_loop_tick(0u)) break;
        Connection c = g_connections[k];
        out_f(1u + 4u * k, vec4(c.p, c.D));
        out_f(2u + 4u * k, vec4(c.n_s, c.transmittance));
        out_f(3u + 4u * k, vec4(c.d_v, c.d_l, c.cos_l, c.cos_v));
        out_u(4u + 4u * k, uvec4(c.is_flat ? 1u : 0u, c.triangle, c.scene_triangle, 0u));
    }
}

void main() {
    g_case = push.mode_count_stride.w + gl_GlobalInvocationID.x;
    if (g_case >= push.mode_count_stride.y) return;
    uint mode = push.mode_count_stride.x & 0xffu;
    if (mode == k_mode_cull) run_cull();
    else if (mode == k_mode_flat) run_flat();
    else if (mode == k_mode_residual) run_residual();
    else if (mode == k_mode_gauss_newton) run_gauss_newton();
    else if (mode == k_mode_solve_triangle) run_solve_triangle();
    else if (mode == k_mode_effective_distance) run_effective_distance();
    else if (mode == k_mode_optics) run_optics();
    else if (mode == k_mode_rng) run_rng();
    else if (mode == k_mode_connect) run_connect();
    else if (mode == k_mode_sampling) run_sampling();
    atomicMax(counters[SNELL_COUNTER_MAX_LOOP], g_loop);
    if ((push.mode_count_stride.x & k_probe_flag) != 0u) {
        uint probe = 0u;
        for (uint k = 0u; k < 70000u + push.mode_count_stride.y; ++k) probe++;  // (no tick: it measures the limit)
        out_u(push.mode_count_stride.z - 1u, uvec4(g_loop, 65535u - probe, 0u, 0u));
    }
}
