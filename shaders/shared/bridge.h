// The one C++/GLSL bridge: the only place that branches on __cplusplus, so shared layouts read the same on both sides.
#ifndef SNELL_SHARED_BRIDGE_H
#define SNELL_SHARED_BRIDGE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace snell::gpu_layout {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec2 = glm::uvec2;
using uvec4 = glm::uvec4;
using ivec4 = glm::ivec4;
using uint = uint32_t;
}  // namespace snell::gpu_layout
#define SNELL_LAYOUT_BEGIN namespace snell::gpu_layout {
#define SNELL_LAYOUT_END }
#define SNELL_CONST(type, name, value) inline constexpr type name = value;
#else
#define SNELL_LAYOUT_BEGIN
#define SNELL_LAYOUT_END
#define SNELL_CONST(type, name, value) const type name = value;
#endif

#endif  // SNELL_SHARED_BRIDGE_H
