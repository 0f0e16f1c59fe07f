// Parity harness of the scene BVH traversal (lib/bvh.glsl): one ray per invocation through bvh_trace, closest hit or
// any hit, so tests/parity/bvh_parity_test.cpp can compare hit, scene primitive id and hit distance with Embree's
// rtcIntersect1/rtcOccluded1 on the same f32 rays. Inputs are 2 vec4 per ray, outputs 2 uvec4 per ray.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/layouts.h"

// 64 invocations per workgroup (lavapipe counts a SIMD group of 8 against one loop limit: the test checks that 8 times
// the largest g_loop stays below it, so no traversal can have been cut short).
layout(local_size_x = 64) in;

// The rays and results take the slots of two buffers traversal does not read (the frame and the accumulated mean):
// bvh.glsl's buffers keep their own binding numbers (SNELL_BINDING_BVH is 1, so parity_solver.comp's 0 and 1 would
// alias it).
const uint k_binding_rays = SNELL_BINDING_FRAME, k_binding_results = SNELL_BINDING_ACCUM_MEAN;
/// Ray i: rays[2i] = (origin, t_min), rays[2i + 1] = (unit direction, t_max), in scene units.
layout(std430, binding = k_binding_rays) readonly buffer Rays { vec4 rays[]; };
/// Ray i: results[2i] = (hit, bits of t, scene triangle index or SNELL_NO_TRIANGLE, g_loop),
/// results[2i + 1] = (bits of u, bits of v, BVH leaf-order index, 0).
layout(std430, binding = k_binding_results) writeonly buffer Results { uvec4 results[]; };
layout(std430, binding = SNELL_BINDING_BVH) readonly buffer BvhBuffer { GpuBvhNode bvh_nodes[]; };
layout(std430, binding = SNELL_BINDING_TRIANGLES) readonly buffer TriangleBuffer { GpuTriangle scene_tris[]; };
layout(std430, binding = SNELL_BINDING_COUNTERS) buffer CounterBuffer { uint counters[]; };
/// x: mode (0 closest hit, 1 any hit), y: ray count, z: first ray of this dispatch
layout(push_constant) uniform Push { uvec4 mode_count_first; } push;

/// Loop iterations of this invocation, shared by every loop (lavapipe's budget, docs/platform.md).
uint g_loop = 0u;
bool loop_budget_left() { return g_loop < SNELL_LOOP_BUDGET; }
void loop_count(uint n) { g_loop += n; }

#include "lib/bvh.glsl"

const uint k_mode_closest = 0u, k_mode_any = 1u;

void main() {
    uint i = push.mode_count_first.z + gl_GlobalInvocationID.x;
    if (i >= push.mode_count_first.y) return;
    vec4 a = rays[2u * i], b = rays[2u * i + 1u];
    bool any_hit = push.mode_count_first.x == k_mode_any;
    Hit h = bvh_trace(a.xyz, b.xyz, a.w, b.w, any_hit);
    atomicMax(counters[SNELL_COUNTER_MAX_LOOP], g_loop);
    if (!loop_budget_left()) atomicAdd(counters[SNELL_COUNTER_BUDGET_HITS], 1u);
    uint scene_id = h.hit ? scene_tris[h.tri].info.w : SNELL_NO_TRIANGLE;
    results[2u * i] = uvec4(h.hit ? 1u : 0u, floatBitsToUint(h.t), scene_id, g_loop);
    results[2u * i + 1u] = uvec4(floatBitsToUint(h.u), floatBitsToUint(h.v), h.hit ? h.tri : SNELL_NO_TRIANGLE, 0u);
}
