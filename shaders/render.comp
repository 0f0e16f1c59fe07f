// The progressive renderer's entry point: one eye sample (a chunk of its volume strata) per pixel per dispatch,
// folded into per-pixel Welford mean and M2 buffers. Features absent from the scene are switched off by
// specialization constants, so their code is not in the pipeline.
#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#include "shared/layouts.h"

layout(local_size_x = 64) in;

layout(constant_id = SNELL_SPEC_METHOD) const uint k_method = 0u;
layout(constant_id = SNELL_SPEC_SAMPLER) const uint k_sampler = 0u;
layout(constant_id = SNELL_SPEC_SPLIT_DEPTH) const uint k_split_depth = 0u;
layout(constant_id = SNELL_SPEC_VOLUME_ESTIMATOR) const uint k_volume_estimator = 0u;
layout(constant_id = SNELL_SPEC_INNER_VISIBILITY) const bool k_inner_visibility = true;
layout(constant_id = SNELL_SPEC_SPHERE_LIGHTS) const bool k_sphere_lights = true;
layout(constant_id = SNELL_SPEC_OPAQUE_OUTSIDE) const bool k_opaque_outside = true;
layout(constant_id = SNELL_SPEC_OPAQUE_INSIDE) const bool k_opaque_inside = true;
layout(constant_id = SNELL_SPEC_THIN_PANES) const bool k_thin_panes = true;
layout(constant_id = SNELL_SPEC_GROUP_LOOP_BUDGET) const bool k_group_loop_budget = false;
layout(constant_id = SNELL_SPEC_LOOP_AUDIT) const bool k_loop_audit = false;

layout(std430, binding = SNELL_BINDING_FRAME) readonly buffer FrameBuffer { GpuFrame frame; };
layout(std430, binding = SNELL_BINDING_BVH) readonly buffer BvhBuffer { GpuBvhNode bvh_nodes[]; };
layout(std430, binding = SNELL_BINDING_TRIANGLES) readonly buffer TriangleBuffer { GpuTriangle scene_tris[]; };
layout(std430, binding = SNELL_BINDING_NORMALS) readonly buffer NormalBuffer { GpuTriangleNormals scene_normals[]; };
layout(std430, binding = SNELL_BINDING_MATERIALS) readonly buffer MaterialBuffer { GpuMaterial materials[]; };
layout(std430, binding = SNELL_BINDING_MEDIA) readonly buffer MediumBuffer { GpuMedium media[]; };
layout(std430, binding = SNELL_BINDING_LIGHTS) readonly buffer LightBuffer { GpuLight lights[]; };
layout(std430, binding = SNELL_BINDING_PN_NODES) readonly buffer PnNodeBuffer { GpuPnNode pn_nodes[]; };
layout(std430, binding = SNELL_BINDING_SOLVER_TRIANGLES) readonly buffer SolverTriangleBuffer { GpuSolverTriangle solver_tris[]; };
layout(std430, binding = SNELL_BINDING_ACCUM_MEAN) buffer MeanBuffer { vec4 accum_mean[]; };
layout(std430, binding = SNELL_BINDING_ACCUM_M2) buffer M2Buffer { vec4 accum_m2[]; };
layout(std430, binding = SNELL_BINDING_PARTIAL) buffer PartialBuffer { vec4 partial[]; };
layout(std430, binding = SNELL_BINDING_COUNTERS) buffer CounterBuffer { uint counters[]; };

layout(push_constant) uniform PushConstants { GpuDispatch dispatch; };

/// Loop iterations of this invocation, shared by every loop (docs/platform.md), and of its SIMD group: lavapipe's
/// limit counts the group's instruction stream, one per loop pass in which any of its lanes is active, so the group's
/// count is kept in shared memory by one elected lane per counted pass and the budget is checked against it
/// (k_group_loop_budget, set on lavapipe). Every lane of a group then stops its loops together, before the driver
/// would end them silently; elsewhere the budget is the invocation's own (no driver limit to respect).
uint g_loop = 0u;
shared uint s_group_loop[64];  // indexed by gl_SubgroupID: at most 64 subgroups in a workgroup of 64
uint group_loop() { return s_group_loop[gl_SubgroupID]; }
void loop_count(uint n) {
    g_loop += n;
    if (k_group_loop_budget && subgroupElect()) s_group_loop[gl_SubgroupID] += n;
    if (k_group_loop_budget) subgroupMemoryBarrierShared();
}
bool loop_budget_left() { return (k_group_loop_budget ? group_loop() : g_loop) < SNELL_LOOP_BUDGET; }

#include "lib/rng.glsl"
#include "lib/sampling.glsl"
#include "lib/optics.glsl"
#include "lib/phase.glsl"
#include "lib/bvh.glsl"
#include "lib/solver/connect.glsl"
#include "lib/transport.glsl"

void main() {
    if (k_group_loop_budget && subgroupElect()) s_group_loop[gl_SubgroupID] = 0u;
    subgroupMemoryBarrierShared();
    uint i = gl_GlobalInvocationID.x;
    if (i >= dispatch.work.z) return;
    // Pass position → pixel through the row stride (layouts.h): a dispatch covers rows spread over the image, so its
    // cost predicts the next one's and the renderer's dispatch sizing holds a frame budget.
    uint j = dispatch.work.y + i, width = frame.size.x;
    uint pixel = (((j / width) * dispatch.strata.w) % frame.size.y) * width + j % width;
    uint sample_index = dispatch.work.x;
    vec3 value = trace_eye_sample(pixel, sample_index);
    if (any(isnan(value)) || any(isinf(value))) value = vec3(0.0);  // never poison a pixel (the CPU does the same)

    if (dispatch.strata.z == 0u) {
        // Not the last chunk of this eye sample: keep the partial sum.
        partial[pixel] = (first_chunk_of_sample() ? vec4(0.0) : partial[pixel]) + vec4(value, 0.0);
    } else {
        vec3 v = value + (first_chunk_of_sample() ? vec3(0.0) : partial[pixel].xyz);
        // Welford's online mean and M2 (stable in float where Σx² − n·mean² is not).
        bool reset = (dispatch.work.w & SNELL_DISPATCH_RESET) != 0u;
        vec4 mean = reset ? vec4(0.0) : accum_mean[pixel];
        vec4 m2 = reset ? vec4(0.0) : accum_m2[pixel];
        float n = mean.w + 1.0;
        vec3 delta = v - mean.xyz;
        vec3 new_mean = mean.xyz + delta / n;
        accum_mean[pixel] = vec4(new_mean, n);
        accum_m2[pixel] = vec4(m2.xyz + delta * (v - new_mean), 0.0);
    }
    atomicMax(counters[SNELL_COUNTER_MAX_LOOP], g_loop);
    // Two counts. BUDGET_HITS: this invocation stopped itself at SNELL_LOOP_BUDGET (a rare, reported loss of
    // roots on pathological meshes). TRUNCATED, the real detector: lavapipe ends every loop silently once the SIMD
    // group has used its 65 535 iterations (shaders/lib/solver/solver_types.glsl); a 16-iteration loop that does
    // not finish means work was cut short without our knowing. Tests require TRUNCATED = 0 everywhere.
    // The probe's trip count is read from the frame (2 to 16) so that the compiler cannot fold the loop away: once the
    // driver's limit is spent every loop makes one pass, and this one stops at 1.
    // The audit (k_loop_audit, tests only): the probe runs until the driver's limit ends it, so 65 535 − its count is
    // what the group used, and any excess over the group's count is recorded: the accounting must be an upper bound.
    uint trips = k_loop_audit ? 70000u + frame.size.x : clamp(frame.size.x, 2u, 16u), probe = 0u;
    for (uint k = 0u; k < trips; ++k) probe++;
    if (k_loop_audit ? probe <= 1u : probe != trips) atomicAdd(counters[SNELL_COUNTER_TRUNCATED], 1u);
    if (k_loop_audit && subgroupElect() && probe > 1u && 65535u - probe > group_loop())
        atomicMax(counters[SNELL_COUNTER_LOOP_UNDERCOUNT], 65535u - probe - group_loop());
    if (k_group_loop_budget) atomicMax(counters[SNELL_COUNTER_MAX_GROUP_LOOP], group_loop());
    if (g_loop >= SNELL_LOOP_BUDGET) atomicAdd(counters[SNELL_COUNTER_BUDGET_HITS], 1u);
    if (g_receivers > 0u) atomicAdd(counters[SNELL_COUNTER_RECEIVERS], g_receivers);
    if (g_visible > 0u) atomicAdd(counters[SNELL_COUNTER_VISIBLE], g_visible);
    if (g_leaks > 0u) atomicAdd(counters[SNELL_COUNTER_LEAKS], g_leaks);
    if (g_pieces > 0u) atomicAdd(counters[SNELL_COUNTER_PIECES], g_pieces);
    if (g_piece_node_count > 0u) atomicAdd(counters[SNELL_COUNTER_PIECE_NODES], g_piece_node_count);
    if (g_pieces_cut > 0u) atomicAdd(counters[SNELL_COUNTER_PIECE_CUT], g_pieces_cut);
    if (g_solver_ghosts > 0u) atomicAdd(counters[SNELL_COUNTER_GHOSTS], g_solver_ghosts);
}
