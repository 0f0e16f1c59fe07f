// Validated scene edits.
#include "scene/scene_edit.h"

#include "core/error.h"
#include "scene/mesh_topology.h"

#include <algorithm>
#include <cmath>

namespace snell {

namespace {

/// Empty string when valid, else the reason.
std::string light_problem(const Scene& s, size_t index, const glm::dvec3& p) {
    if (index >= s.lights.size()) return "the scene has no light " + std::to_string(index);
    if (s.lights[index].at_infinity())
        return "light '" + s.lights[index].name + "' is directional: it has a direction, not a position";
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) return "the light position is not finite";
    const double radius = s.lights[index].radius;
    for (const Boundary& b : s.boundaries) {
        std::vector<glm::dvec3> pos;
        std::vector<glm::uvec3> tri;
        Bounds3 box = triangle_bounds(s, b.first_triangle, b.triangle_count);
        bool near =
            glm::all(glm::greaterThanEqual(p, box.lo - radius)) && glm::all(glm::lessThanEqual(p, box.hi + radius));
        if (!near) continue;
        for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count; ++t) {
            glm::uvec3 base(uint32_t(pos.size()));
            for (int k = 0; k < 3; ++k) pos.emplace_back(s.positions[s.triangles[t][k]]);
            tri.push_back(base + glm::uvec3(0, 1, 2));
        }
        if (point_inside_mesh(p, pos, tri)) return "the light would be inside the medium boundary " + b.name;
        if (radius > 0) {
            double d = 1e300;
            for (const glm::uvec3& t : tri) d = std::min(d, point_triangle_distance(p, pos[t.x], pos[t.y], pos[t.z]));
            if (d <= radius) return "the light's sphere would intersect the medium boundary " + b.name;
        }
    }
    return "";
}

}  // namespace

bool light_position_valid(const Scene& scene, size_t index, const glm::dvec3& position) {
    return light_problem(scene, index, position).empty();
}

void set_light_position(Scene& scene, size_t index, const glm::dvec3& position) {
    std::string problem = light_problem(scene, index, position);
    if (!problem.empty()) throw Error(scene.source + ": " + problem);
    scene.lights[index].position = position;
}

}  // namespace snell
