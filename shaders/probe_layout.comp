// Layout probe: reads every member of element 1 of each shared struct (shared/layouts.h) as the device lays it out
// and writes the raw words it found, so tests/parity/layout_probe_test.cpp can check std430 offsets and strides
// against the C++ sizeof/offsetof (the host fills word k of every buffer with 0x3f800000 + k, a normal float).
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/layouts.h"

layout(local_size_x = 1) in;

layout(std430, binding = 0) readonly buffer B0 { GpuBvhNode bvh_nodes[]; };
layout(std430, binding = 1) readonly buffer B1 { GpuTriangle tris[]; };
layout(std430, binding = 2) readonly buffer B2 { GpuTriangleNormals normals[]; };
layout(std430, binding = 3) readonly buffer B3 { GpuPnNode pn_nodes[]; };
layout(std430, binding = 4) readonly buffer B4 { GpuSolverTriangle solver_tris[]; };
layout(std430, binding = 5) readonly buffer B5 { GpuMedium media[]; };
layout(std430, binding = 6) readonly buffer B6 { GpuMaterial materials[]; };
layout(std430, binding = 7) readonly buffer B7 { GpuLight lights[]; };
layout(std430, binding = 8) readonly buffer B8 { GpuFrame frames[]; };
layout(std430, binding = 9) readonly buffer B9 { GpuDispatch dispatches[]; };
layout(std430, binding = 10) writeonly buffer Out { uint out_words[]; };
layout(push_constant) uniform Push { GpuDispatch push_dispatch; };

uint n = 0u;
// Two words per member, its .x and its .w: together they pin the member's offset and its 16-byte extent.
#define PROBE_F(arr, member) out_words[n++] = floatBitsToUint(arr[1].member.x); out_words[n++] = floatBitsToUint(arr[1].member.w);
#define PROBE_U(arr, member) out_words[n++] = arr[1].member.x; out_words[n++] = arr[1].member.w;

void main() {
    PROBE_F(bvh_nodes, lo) PROBE_F(bvh_nodes, hi) PROBE_U(bvh_nodes, link)
    PROBE_F(tris, p0) PROBE_F(tris, e1) PROBE_F(tris, e2) PROBE_U(tris, info)
    PROBE_F(normals, n0) PROBE_F(normals, n1) PROBE_F(normals, n2)
    PROBE_F(pn_nodes, lo_radius) PROBE_F(pn_nodes, hi_angle) PROBE_F(pn_nodes, center_cos) PROBE_F(pn_nodes, axis_sin)
    PROBE_U(pn_nodes, link)
    PROBE_F(solver_tris, p0) PROBE_F(solver_tris, p1) PROBE_F(solver_tris, p2) PROBE_F(solver_tris, n0)
    PROBE_F(solver_tris, n1) PROBE_F(solver_tris, n2) PROBE_F(solver_tris, ng) PROBE_F(solver_tris, center_radius)
    PROBE_F(solver_tris, cone) PROBE_U(solver_tris, info) PROBE_F(solver_tris, cone_cs)
    PROBE_U(solver_tris, neighbor)
    PROBE_F(media, sigma_s_g) PROBE_F(media, sigma_a_eta) PROBE_F(media, bound) PROBE_U(media, range)
    PROBE_F(media, scale)
    PROBE_F(materials, albedo_kind) PROBE_F(materials, pane)
    PROBE_F(lights, position_radius) PROBE_F(lights, intensity) PROBE_F(lights, direction_kind) PROBE_F(lights, spot_cone)
    PROBE_F(frames, camera_position) PROBE_F(frames, camera_forward) PROBE_F(frames, camera_right)
    PROBE_F(frames, camera_up) PROBE_U(frames, size) PROBE_U(frames, params) PROBE_F(frames, solver)
    PROBE_F(frames, scales)
    PROBE_U(dispatches, work) PROBE_U(dispatches, strata)
    // The push-constant block, filled by the host the same way (word k = 0x3f800000 + k).
    out_words[n++] = push_dispatch.work.x; out_words[n++] = push_dispatch.work.w;
    out_words[n++] = push_dispatch.strata.x; out_words[n++] = push_dispatch.strata.w;
    out_words[n++] = 0xffffffffu;  // end marker: the host checks the member count matches
}
