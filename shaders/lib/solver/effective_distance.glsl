// The effective-distance term D of a refraction connection (method.md §8), GLSL twin of
// renderer/solver/effective_distance.cpp: irradiance at V from a point light of intensity I is E = T·η²·I / D.
// Flat triangles have a closed form; shading normals need ray differentials with the normal's derivatives.
#ifndef SNELL_SOLVER_EFFECTIVE_DISTANCE_GLSL
#define SNELL_SOLVER_EFFECTIVE_DISTANCE_GLSL

#include "lib/sampling.glsl"
#include "lib/solver/boundary_mesh.glsl"

/// §8.2: D = (d_V + η d_L)·((cos θ_L / cos θ_V)·d_V + (cos θ_V / cos θ_L)·η d_L), unsigned cosines.
float effective_distance_flat(float d_v, float d_l, float cos_l, float cos_v, float eta) {
    // Sagittal width per unit angle times tangential width.
    return (d_v + eta * d_l) * ((cos_l / cos_v) * d_v + (cos_v / cos_l) * eta * d_l);
}

/// Steps 1–6 of §8.3 for one direction u ⊥ w_v: the boundary point's change dP and the outgoing direction's dω_L.
void ray_differential_steps(SolverTriangle t, vec3 u, vec3 n_s, float n_len, float mu, float c_l, float wv_ng,
                            vec3 w_v, float d_v, float eta, float g11, float g12, float g22, float gdet,
                            out vec3 dp, out vec3 dwl) {
    vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    // 1. the backward ray (direction −w_v perturbed by u) cut with the triangle plane
    dp = d_v * (u - (dot(u, t.ng) / wv_ng) * w_v);
    // 2. barycentric change, 3.–4. normal change projected off N_s
    float r1 = dot(dp, e1), r2 = dot(dp, e2);
    float du = (g22 * r1 - g12 * r2) / gdet, dv = (g11 * r2 - g12 * r1) / gdet;
    vec3 dn_tilde = du * (t.n1 - t.n0) + dv * (t.n2 - t.n0);
    vec3 dn = (dn_tilde - n_s * dot(n_s, dn_tilde)) / n_len;
    // 5.–6. differentiate w_l = −η w_v + μ N_s with μ fixed by |w_l| = 1 (dw_v = −u)
    float dmu = eta * (mu / c_l) * (-dot(u, n_s) + dot(w_v, dn));
    dwl = eta * u + dmu * n_s + mu * dn;
}

/// The outgoing ray's displacement Δ(u) of §8.3 for one direction u ⊥ w_v (steps 1–7).
vec3 ray_differential_delta(SolverTriangle t, vec3 u, vec3 n_s, float n_len, float mu, float c_l, float wv_ng,
                            vec3 w_v, vec3 w_l, float d_v, float d_l, float eta, float g11, float g12, float g22,
                            float gdet) {
    vec3 dp, dwl;
    ray_differential_steps(t, u, n_s, n_len, mu, c_l, wv_ng, w_v, d_v, eta, g11, g12, g22, gdet, dp, dwl);
    // 7. the outgoing ray's displacement perpendicular to w_l at distance d_L beyond P
    return dp - dot(dp, w_l) * w_l + d_l * dwl;
}

/// §8.3: backward ray differential through the interpolated normals of `t` at the root P (unit w_v, w_l from P);
/// `at_infinity`: the light is at infinity and the result is D∞ = |dω_L(u_1) × dω_L(u_2)| (§8.4, derived in the C++
/// twin), `d_l` unused.
float effective_distance_ray_differential(SolverTriangle t, vec3 p, vec3 w_v, vec3 w_l, float d_v, float d_l, float eta,
                                          bool at_infinity) {
    vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    float g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2);
    float gdet = g11 * g22 - g12 * g12;
    vec3 d = p - t.p0;
    float r1 = dot(d, e1), r2 = dot(d, e2);
    vec2 uv = vec2((g22 * r1 - g12 * r2) / gdet, (g11 * r2 - g12 * r1) / gdet);
    vec3 n_tilde = (1.0 - uv.x - uv.y) * t.n0 + uv.x * t.n1 + uv.y * t.n2;
    float n_len = length(n_tilde);
    vec3 n_s = n_tilde / n_len;
    float c_l = dot(w_l, n_s);
    float c_v = dot(w_v, n_s);  // signed: < 0
    float mu = c_l + eta * c_v;  // h̃·N_s
    float wv_ng = dot(w_v, t.ng);
    // Any orthonormal pair perpendicular to w_v gives the same D (a general basis, valid at normal incidence).
    vec3 u1, u2;
    orthonormal_basis(w_v, u1, u2);
    if (at_infinity) {
        vec3 dp1, dwl1, dp2, dwl2;
        ray_differential_steps(t, u1, n_s, n_len, mu, c_l, wv_ng, w_v, d_v, eta, g11, g12, g22, gdet, dp1, dwl1);
        ray_differential_steps(t, u2, n_s, n_len, mu, c_l, wv_ng, w_v, d_v, eta, g11, g12, g22, gdet, dp2, dwl2);
        return length(cross(dwl1, dwl2));
    }
    vec3 delta1 = ray_differential_delta(t, u1, n_s, n_len, mu, c_l, wv_ng, w_v, w_l, d_v, d_l, eta, g11, g12, g22, gdet);
    vec3 delta2 = ray_differential_delta(t, u2, n_s, n_len, mu, c_l, wv_ng, w_v, w_l, d_v, d_l, eta, g11, g12, g22, gdet);
    return length(cross(delta1, delta2));
}

float effective_distance_ray_differential(SolverTriangle t, vec3 p, vec3 w_v, vec3 w_l, float d_v, float d_l, float eta) {
    return effective_distance_ray_differential(t, p, w_v, w_l, d_v, d_l, eta, false);
}

/// §8.4, flat: D∞ = η²·cos θ_V/cos θ_L (twin of effective_distance_flat_at_infinity).
float effective_distance_flat_at_infinity(float cos_l, float cos_v, float eta) { return eta * eta * cos_v / cos_l; }

#endif
