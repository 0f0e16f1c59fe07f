// Scene BVH traversal for eye rays and visibility (closest hit and any hit), explicit bounded stack, every loop
// counted against the invocation's loop budget. Needs `bvh_nodes[]`, `scene_tris[]`, `g_loop` and
// loop_budget_left() from the including shader.
#ifndef SNELL_BVH_GLSL
#define SNELL_BVH_GLSL

struct Hit {
    bool hit;
    float t;
    uint tri;   ///< index into scene_tris (BVH leaf order)
    float u, v; ///< barycentrics: P = (1 − u − v)·p0 + u·p1 + v·p2
};

/// Möller–Trumbore against one triangle; updates t_max and the barycentrics on a closer hit.
bool intersect_triangle(vec3 o, vec3 d, GpuTriangle tr, float t_min, inout float t_max, out float bu, out float bv) {
    vec3 e1 = tr.e1.xyz, e2 = tr.e2.xyz;
    vec3 pv = cross(d, e2);
    float det = dot(e1, pv);
    bu = 0.0;
    bv = 0.0;
    if (abs(det) < 1e-20) return false;
    float inv = 1.0 / det;
    vec3 tv = o - tr.p0.xyz;
    float u = dot(tv, pv) * inv;
    if (u < 0.0 || u > 1.0) return false;
    vec3 qv = cross(tv, e1);
    float v = dot(d, qv) * inv;
    if (v < 0.0 || u + v > 1.0) return false;
    float t = dot(e2, qv) * inv;
    if (t <= t_min || t >= t_max) return false;
    t_max = t;
    bu = u;
    bv = v;
    return true;
}

bool ray_box(vec3 o, vec3 inv_d, vec3 lo, vec3 hi, float t_min, float t_max) {
    vec3 a = (lo - o) * inv_d, b = (hi - o) * inv_d;
    vec3 near = min(a, b), far = max(a, b);
    float t0 = max(max(near.x, near.y), max(near.z, t_min));
    float t1 = min(min(far.x, far.y), min(far.z, t_max));
    return t0 <= t1;
}

/// Closest hit in (t_min, t_max), or any hit when `any_hit` (then only .hit is meaningful).
Hit bvh_trace(vec3 o, vec3 d, float t_min, float t_max, bool any_hit) {
    Hit h;
    h.hit = false;
    h.t = t_max;
    h.tri = 0u;
    h.u = 0.0;
    h.v = 0.0;
    vec3 inv_d = 1.0 / max(abs(d), vec3(1e-30)) * sign(d + vec3(1e-38));
    uint stack[64];
    int sp = 0;
    stack[sp++] = 0u;
    while (sp > 0) {
        if (!loop_budget_left()) break;
        g_loop++;
        GpuBvhNode n = bvh_nodes[stack[--sp]];
        if (!ray_box(o, inv_d, n.lo.xyz, n.hi.xyz, t_min, h.t)) continue;
        if (n.link.z == 1u) {
            for (uint i = 0u; i < n.link.y; ++i) {
                g_loop++;
                float bu, bv;
                if (intersect_triangle(o, d, scene_tris[n.link.x + i], t_min, h.t, bu, bv)) {
                    h.hit = true;
                    h.tri = n.link.x + i;
                    h.u = bu;
                    h.v = bv;
                    if (any_hit) return h;
                }
            }
            continue;
        }
        if (sp + 2 > 64) {
            atomicAdd(counters[SNELL_COUNTER_STACK_OVERFLOW], 1u);
            continue;
        }
        stack[sp++] = n.link.y;
        stack[sp++] = n.link.x;
    }
    return h;
}

/// The segment from a to b, shortened by eps at both ends, hits nothing.
bool segment_clear(vec3 a, vec3 b, float eps) {
    vec3 d = b - a;
    float len = length(d);
    if (len <= 2.0 * eps) return true;
    return !bvh_trace(a, d / len, eps, len - eps, true).hit;
}

#endif
