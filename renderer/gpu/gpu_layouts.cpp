// Compile-time proof that the C++ view of every shared struct (shaders/shared/layouts.h) has the std430 layout the
// shaders see: each member is a 16-byte vec4/uvec4, so std430 places member k at byte 16·k and the array stride is
// 16·(member count) with no padding. tests/parity/layout_probe_test.cpp checks the same numbers on the device.
#include "shared/layouts.h"

#include "scene/scene.h"

#include <cstddef>
#include <type_traits>

namespace snell::gpu_layout {

static_assert(sizeof(vec4) == 16 && sizeof(uvec4) == 16, "vec4 and uvec4 must be 16 bytes, as in std430");

#define SNELL_STD430_MEMBER(type, member, index) \
    static_assert(offsetof(type, member) == 16 * (index), #type "::" #member " is not at its std430 offset")
#define SNELL_STD430_SIZE(type, members)                                                           \
    static_assert(std::is_standard_layout_v<type>, #type " must be standard layout (offsetof)");   \
    static_assert(sizeof(type) == 16 * (members), #type " is not the std430 size of its members"); \
    static_assert(alignof(type) <= 16, #type " must not be over-aligned")

SNELL_STD430_SIZE(GpuBvhNode, 3);
SNELL_STD430_MEMBER(GpuBvhNode, lo, 0);
SNELL_STD430_MEMBER(GpuBvhNode, hi, 1);
SNELL_STD430_MEMBER(GpuBvhNode, link, 2);

SNELL_STD430_SIZE(GpuTriangle, 4);
SNELL_STD430_MEMBER(GpuTriangle, p0, 0);
SNELL_STD430_MEMBER(GpuTriangle, e1, 1);
SNELL_STD430_MEMBER(GpuTriangle, e2, 2);
SNELL_STD430_MEMBER(GpuTriangle, info, 3);

SNELL_STD430_SIZE(GpuTriangleNormals, 3);
SNELL_STD430_MEMBER(GpuTriangleNormals, n0, 0);
SNELL_STD430_MEMBER(GpuTriangleNormals, n1, 1);
SNELL_STD430_MEMBER(GpuTriangleNormals, n2, 2);

SNELL_STD430_SIZE(GpuPnNode, 5);
SNELL_STD430_MEMBER(GpuPnNode, lo_radius, 0);
SNELL_STD430_MEMBER(GpuPnNode, hi_angle, 1);
SNELL_STD430_MEMBER(GpuPnNode, center_cos, 2);
SNELL_STD430_MEMBER(GpuPnNode, axis_sin, 3);
SNELL_STD430_MEMBER(GpuPnNode, link, 4);

SNELL_STD430_SIZE(GpuSolverTriangle, 12);
SNELL_STD430_MEMBER(GpuSolverTriangle, p0, 0);
SNELL_STD430_MEMBER(GpuSolverTriangle, p1, 1);
SNELL_STD430_MEMBER(GpuSolverTriangle, p2, 2);
SNELL_STD430_MEMBER(GpuSolverTriangle, n0, 3);
SNELL_STD430_MEMBER(GpuSolverTriangle, n1, 4);
SNELL_STD430_MEMBER(GpuSolverTriangle, n2, 5);
SNELL_STD430_MEMBER(GpuSolverTriangle, ng, 6);
SNELL_STD430_MEMBER(GpuSolverTriangle, center_radius, 7);
SNELL_STD430_MEMBER(GpuSolverTriangle, cone, 8);
SNELL_STD430_MEMBER(GpuSolverTriangle, info, 9);
SNELL_STD430_MEMBER(GpuSolverTriangle, cone_cs, 10);
SNELL_STD430_MEMBER(GpuSolverTriangle, neighbor, 11);

SNELL_STD430_SIZE(GpuMedium, 5);
SNELL_STD430_MEMBER(GpuMedium, sigma_s_g, 0);
SNELL_STD430_MEMBER(GpuMedium, sigma_a_eta, 1);
SNELL_STD430_MEMBER(GpuMedium, bound, 2);
SNELL_STD430_MEMBER(GpuMedium, range, 3);
SNELL_STD430_MEMBER(GpuMedium, scale, 4);

SNELL_STD430_SIZE(GpuMaterial, 2);
SNELL_STD430_MEMBER(GpuMaterial, albedo_kind, 0);
SNELL_STD430_MEMBER(GpuMaterial, pane, 1);
static_assert(gpu_layout::SNELL_MAX_PANE_CROSSINGS == k_max_pane_crossings, "one pane-crossing cap for both renderers");

SNELL_STD430_SIZE(GpuLight, 4);
SNELL_STD430_MEMBER(GpuLight, position_radius, 0);
SNELL_STD430_MEMBER(GpuLight, intensity, 1);
SNELL_STD430_MEMBER(GpuLight, direction_kind, 2);
SNELL_STD430_MEMBER(GpuLight, spot_cone, 3);
static_assert(gpu_layout::SNELL_LIGHT_POINT == uint32_t(LightType::point) &&
                  gpu_layout::SNELL_LIGHT_DIRECTIONAL == uint32_t(LightType::directional) &&
                  gpu_layout::SNELL_LIGHT_SPOT == uint32_t(LightType::spot),
              "GpuLight kinds are snell::LightType's values");

SNELL_STD430_SIZE(GpuFrame, 8);
SNELL_STD430_MEMBER(GpuFrame, camera_position, 0);
SNELL_STD430_MEMBER(GpuFrame, camera_forward, 1);
SNELL_STD430_MEMBER(GpuFrame, camera_right, 2);
SNELL_STD430_MEMBER(GpuFrame, camera_up, 3);
SNELL_STD430_MEMBER(GpuFrame, size, 4);
SNELL_STD430_MEMBER(GpuFrame, params, 5);
SNELL_STD430_MEMBER(GpuFrame, solver, 6);
SNELL_STD430_MEMBER(GpuFrame, scales, 7);

SNELL_STD430_SIZE(GpuDispatch, 2);
SNELL_STD430_MEMBER(GpuDispatch, work, 0);
SNELL_STD430_MEMBER(GpuDispatch, strata, 1);

// Push constants: Vulkan guarantees 128 bytes.
static_assert(sizeof(GpuDispatch) <= 128, "GpuDispatch exceeds the guaranteed push-constant size");

#undef SNELL_STD430_MEMBER
#undef SNELL_STD430_SIZE

}  // namespace snell::gpu_layout
