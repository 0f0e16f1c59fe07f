// Visibility rays through thin panes on the CPU: a walk over the closest hits, one Embree query per pane crossed.
#include "cpu/thin_pane.h"

#include "core/math.h"
#include "core/optics.h"
#include "solver/scene_analysis.h"

namespace snell::cpu {

glm::dvec3 interpolated_normal(const Scene& s, uint32_t tri, double u, double v, const glm::dvec3& fallback) {
    const glm::uvec3& t = s.triangles[tri];
    glm::dvec3 n =
        (1 - u - v) * glm::dvec3(s.normals[t.x]) + u * glm::dvec3(s.normals[t.y]) + v * glm::dvec3(s.normals[t.z]);
    return safe_normalize(n, fallback);
}

double pane_visibility(const EmbreeScene& embree, const Scene& scene, const glm::dvec3& origin, const glm::dvec3& dir,
                       double tnear, double tfar, double eps) {
    double passed = 1.0;
    for (uint32_t crossing = 0; crossing <= k_max_pane_crossings; ++crossing) {
        if (!(tfar > tnear)) return passed;
        Hit h = embree.intersect(origin, dir, tnear, tfar);
        if (!h.hit) return passed;
        if (!scene.is_pane(h.triangle) || crossing == k_max_pane_crossings) return 0.0;
        const Material& m = scene.materials[scene.triangle_material[h.triangle]];
        const glm::dvec3 ng = triangle_geometric_normal(scene, h.triangle);
        const glm::dvec3 ns = interpolated_normal(scene, h.triangle, h.u, h.v, ng);
        passed *= pane_split(glm::dot(dir, ns), m.ior, m.transmission).pass;
        if (passed == 0.0) return 0.0;
        tnear = h.t + eps;
    }
    return 0.0;
}

}  // namespace snell::cpu
