// Small queries on the flat scene.
#include "scene/scene.h"

namespace snell {

Bounds3 triangle_bounds(const Scene& scene, uint32_t first, uint32_t count) {
    Bounds3 b;
    for (uint32_t t = first; t < first + count && t < scene.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) b.grow(glm::dvec3(scene.positions[scene.triangles[t][k]]));
    return b;
}

std::string light_kind(const Light& light) {
    return std::string(light.is_default ? "default " : "") + (light.radius > 0 ? "sphere" : "point");
}

} // namespace snell
