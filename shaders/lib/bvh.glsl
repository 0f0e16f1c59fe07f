// Scene BVH traversal for eye rays and visibility (closest hit and any hit), explicit bounded stack, every loop
// counted against the invocation's loop budget (visibility towards lights, through thin panes, is
// lib/thin_pane.glsl). Needs `bvh_nodes[]`, `scene_tris[]`, `g_loop` and loop_budget_left() from the including shader.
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
    // The edges are widened by k_edge_slack (barycentric units): in f32 the two triangles of a shared edge can both
    // round a ray through that edge to outside (a crack: tests/parity/bvh_parity_test.cpp found primary rays
    // through flat_slab's top-quad diagonal reaching the bottom face). A ray on an edge then hits both sides at the
    // same t, which closest-hit and any-hit queries accept alike; 1e-6 is ~10 f32 ulps of a barycentric near 1.
    const float k_edge_slack = 1e-6;
    float u = dot(tv, pv) * inv;
    if (u < -k_edge_slack || u > 1.0 + k_edge_slack) return false;
    vec3 qv = cross(tv, e1);
    float v = dot(d, qv) * inv;
    if (v < -k_edge_slack || u + v > 1.0 + k_edge_slack) return false;
    float t = dot(e2, qv) * inv;
    if (t <= t_min || t >= t_max) return false;
    t_max = t;
    bu = u;
    bv = v;
    return true;
}

const float k_box_miss = 3.0e38;

/// Entry distance of the ray into the box within [t_min, t_max], or k_box_miss when it misses.
float ray_box_entry(vec3 o, vec3 inv_d, vec3 lo, vec3 hi, float t_min, float t_max) {
    vec3 a = (lo - o) * inv_d, b = (hi - o) * inv_d;
    vec3 near = min(a, b), far = max(a, b);
    float t0 = max(max(near.x, near.y), max(near.z, t_min));
    float t1 = min(min(far.x, far.y), min(far.z, t_max));
    return t0 <= t1 ? t0 : k_box_miss;
}

/// Closest hit in (t_min, t_max), or any hit when `any_hit` (then only .hit is meaningful). Front-to-back: both
/// children's boxes are tested before they are pushed, the nearer is visited first, and a popped node whose entry
/// lies beyond the closest hit found since it was pushed is skipped. Against the unordered traversal that tested
/// each box when popped, this cut the Teapot's `naive` render (eye and shadow rays only) by ~30% on lavapipe.
Hit bvh_trace(vec3 o, vec3 d, float t_min, float t_max, bool any_hit) {
    Hit h;
    h.hit = false;
    h.t = t_max;
    h.tri = 0u;
    h.u = 0.0;
    h.v = 0.0;
    vec3 inv_d = 1.0 / max(abs(d), vec3(1e-30)) * sign(d + vec3(1e-38));
    GpuBvhNode root = bvh_nodes[0];
    float t_root = ray_box_entry(o, inv_d, root.lo.xyz, root.hi.xyz, t_min, h.t);
    if (t_root == k_box_miss) return h;
    uint stack[64];
    float entry[64];
    int sp = 0;
    stack[sp] = 0u;
    entry[sp++] = t_root;
    while (sp > 0) {
        if (!loop_budget_left()) break;
        loop_count(2u);  // the pass and the leaf loop's final (or masked) pass: 1 + its one nested site
        --sp;
        if (entry[sp] > h.t) continue;  // a closer hit was found after this node was pushed
        GpuBvhNode n = bvh_nodes[stack[sp]];
        if (n.link.z == 1u) {
            for (uint i = 0u; i < n.link.y; ++i) {
                loop_count(1u);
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
        GpuBvhNode a = bvh_nodes[n.link.x], b = bvh_nodes[n.link.y];
        float ta = ray_box_entry(o, inv_d, a.lo.xyz, a.hi.xyz, t_min, h.t);
        float tb = ray_box_entry(o, inv_d, b.lo.xyz, b.hi.xyz, t_min, h.t);
        if (sp + 2 > 64) {
            atomicAdd(counters[SNELL_COUNTER_STACK_OVERFLOW], 1u);
            continue;
        }
        // Push the farther first so that the nearer is popped next.
        uint near_id = ta <= tb ? n.link.x : n.link.y, far_id = ta <= tb ? n.link.y : n.link.x;
        float t_near = min(ta, tb), t_far = max(ta, tb);
        if (t_far != k_box_miss) {
            stack[sp] = far_id;
            entry[sp++] = t_far;
        }
        if (t_near != k_box_miss) {
            stack[sp] = near_id;
            entry[sp++] = t_near;
        }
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
