// Small queries on the flat scene.
#include "scene/scene.h"

#include <algorithm>
#include <cmath>

namespace snell {

Bounds3 triangle_bounds(const Scene& scene, uint32_t first, uint32_t count) {
    Bounds3 b;
    for (uint32_t t = first; t < first + count && t < scene.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) b.grow(glm::dvec3(scene.positions[scene.triangles[t][k]]));
    return b;
}

glm::dvec2 spot_scale_offset(const Light& light) {
    // KHR_lights_punctual's recommended implementation: the 0.001 floor keeps the scale finite for a hard cone
    // (inner = outer), where the falloff is then a step over a thousandth of a cosine.
    const double cos_outer = std::cos(light.outer_cone);
    const double scale = 1.0 / std::max(0.001, std::cos(light.inner_cone) - cos_outer);
    return {scale, -cos_outer * scale};
}

double spot_falloff(const Light& light, const glm::dvec3& w) {
    if (light.type != LightType::spot) return 1.0;
    const glm::dvec2 so = spot_scale_offset(light);
    const double a = std::clamp(glm::dot(light.direction, w) * so.x + so.y, 0.0, 1.0);
    return a * a;
}

std::string light_kind(const Light& light) {
    const char* kind = light.type == LightType::directional ? "directional"
                       : light.type == LightType::spot      ? "spot"
                       : light.radius > 0                   ? "sphere"
                                                            : "point";
    return std::string(light.is_default ? "default " : "") + kind;
}

}  // namespace snell
