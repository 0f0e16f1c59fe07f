// Visibility through thin panes on the GPU: GLSL twin of renderer/cpu/thin_pane.cpp (pane_visibility) and of the
// visibility helpers of renderer/cpu/light_paths.cpp, in float32. A ray carries t·(1 − F) per thin pane it crosses
// (F on the pane's shading normal) and nothing past an opaque surface, a medium boundary or more than
// SNELL_MAX_PANE_CROSSINGS panes. Without panes in the scene (k_thin_panes false) it is the single any-hit query it
// always was: the walk is compiled out. The walk is one loop around bvh_trace, counted into g_loop with bvh_trace's
// two loop sites per pass (lib/solver/solver_types.glsl: a pass costs 1 + its nested sites).
// The including file provides geometric_normal() and interpolated_normal() (lib/transport.glsl), the buffers,
// g_loop, loop_budget_left() and k_thin_panes.
#ifndef SNELL_THIN_PANE_GLSL
#define SNELL_THIN_PANE_GLSL

/// Loop sites of one visibility query: bvh_trace's two, and with panes the walk around them.
const uint k_loop_sites_visibility = 2u + (k_thin_panes ? 1u : 0u);

/// The fraction t·(1 − F) of light crossing the pane triangle `tri` along unit `dir` at barycentrics (u, v).
float pane_pass(uint tri, vec3 dir, float u, float v) {
    GpuMaterial m = materials[scene_tris[tri].info.x];
    vec3 ng = geometric_normal(tri);
    return pane_split(dot(dir, interpolated_normal(tri, u, v, ng)), m.pane.y, m.pane.x).y;
}

/// The fraction of light that travels the ray o + t·d (unit d), t in (t_min, t_max): 1 or 0 without panes, else the
/// product of pane_pass over the panes crossed, 0 when anything else lies on it. After a pane the walk goes on from
/// ε past it (its neighbouring triangle at a shared edge is not crossed twice).
float ray_visibility(vec3 o, vec3 d, float t_min, float t_max) {
    if (!k_thin_panes) return bvh_trace(o, d, t_min, t_max, true).hit ? 0.0 : 1.0;
    float eps = frame.options.z;
    float passed = 1.0;
    for (uint crossing = 0u; crossing <= SNELL_MAX_PANE_CROSSINGS; ++crossing) {
        if (!loop_budget_left()) return 0.0;
        loop_count(1u + 2u);
        if (!(t_max > t_min)) return passed;
        Hit h = bvh_trace(o, d, t_min, t_max, false);
        if (!h.hit) return passed;
        if (scene_tris[h.tri].info.z != SNELL_SURFACE_PANE || crossing == SNELL_MAX_PANE_CROSSINGS) return 0.0;
        passed *= pane_pass(h.tri, d, h.u, h.v);
        if (passed == 0.0) return 0.0;
        t_min = h.t + eps;
    }
    return 0.0;
}

/// Visibility from a to the light: the segment to the point b shortened by eps at both ends, or with `at_infinity`
/// the ray along the unit b. One ray_visibility call site either way (lavapipe charges every loop site, taken or not).
float visibility_towards(vec3 a, vec3 b, bool at_infinity, float eps) {
    vec3 d = at_infinity ? b : b - a;
    float len = at_infinity ? 1e30 : length(d);
    if (len <= 2.0 * eps) return 1.0;
    return ray_visibility(a, at_infinity ? d : d / len, eps, len - eps);
}

#endif
