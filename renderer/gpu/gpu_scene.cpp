// Building the GPU arrays of a scene: BVH nodes and triangles in leaf order, normals, materials, media, lights,
// and the solver's trees (solver_data.h).
#include "gpu/gpu_scene.h"

#include "gpu/solver_data.h"

#include <cmath>

namespace snell::gpu {

namespace {

glm::vec4 v4(const glm::dvec3& v, double w = 0.0) { return glm::vec4(float(v.x), float(v.y), float(v.z), float(w)); }

}  // namespace

void update_gpu_lights_and_media(const Scene& scene, GpuSceneData& d) {
    d.lights.clear();
    for (const Light& l : scene.lights) {
        GpuLight g{v4(l.position, l.radius), v4(l.intensity), v4(glm::dvec3(0.0), double(uint32_t(l.type))),
                   v4(glm::dvec3(0.0))};
        if (l.type != LightType::point) g.direction_kind = v4(l.direction, double(uint32_t(l.type)));
        if (l.at_infinity()) g.position_radius = v4(-l.direction, 0.0);  // ω_L, towards the light
        if (l.type == LightType::spot) {
            const glm::dvec2 so = spot_scale_offset(l);
            // zw: the spot-cone cull's limit θ_outer + slack as cosine and sine, in f64 (lib/solver/cull.glsl).
            const double limit = std::min(l.outer_cone + double(gpu_layout::SNELL_SPOT_CULL_SLACK), 3.141592653589793);
            g.spot_cone = glm::vec4(float(so.x), float(so.y), float(std::cos(limit)), float(std::sin(limit)));
        }
        d.lights.push_back(g);
    }
    for (size_t i = 0; i < scene.media.size() && i < d.media.size(); ++i) {
        const Medium& m = scene.media[i];
        d.media[i].sigma_s_g = v4(m.sigma_s, m.g);
        d.media[i].sigma_a_eta = v4(m.sigma_a, m.eta());
    }
}

GpuSceneData build_gpu_scene(const Scene& scene, const std::vector<solver::BoundaryMesh>& meshes) {
    GpuSceneData d;
    d.analysis = analyze_scene(scene);
    Bounds3 b = triangle_bounds(scene, 0, uint32_t(scene.triangles.size()));
    d.scale = std::max(b.diagonal(), 1e-12);

    Bvh bvh = build_scene_bvh(scene);
    d.bvh_depth = bvh.depth;
    for (const BvhNode& n : bvh.nodes)
        d.bvh.push_back({glm::vec4(n.lo, 0.0f), glm::vec4(n.hi, 0.0f), glm::uvec4(n.a, n.b, n.leaf ? 1u : 0u, 0u)});
    for (uint32_t t : bvh.triangles) {
        const glm::uvec3& idx = scene.triangles[t];
        glm::vec3 p0 = scene.positions[idx.x], p1 = scene.positions[idx.y], p2 = scene.positions[idx.z];
        const uint32_t surface = uint32_t(scene.materials[scene.triangle_material[t]].kind);  // SNELL_SURFACE_*
        d.triangles.push_back({glm::vec4(p0, 0.0f), glm::vec4(p1 - p0, 0.0f), glm::vec4(p2 - p0, 0.0f),
                               glm::uvec4(scene.triangle_material[t], scene.triangle_medium[t], surface, t)});
        d.normals.push_back({glm::vec4(scene.normals[idx.x], 0.0f), glm::vec4(scene.normals[idx.y], 0.0f),
                             glm::vec4(scene.normals[idx.z], 0.0f)});
    }
    for (const Material& m : scene.materials) {
        const uint32_t surface = uint32_t(m.kind);  // SNELL_SURFACE_* (gpu_layouts.cpp)
        d.materials.push_back(
            {glm::vec4(m.albedo, float(surface)), glm::vec4(float(m.transmission), float(m.ior), 0.0f, 0.0f)});
    }
    d.media.resize(scene.media.size());
    build_solver_data(scene, d.analysis, meshes, d.pn_nodes, d.solver_triangles, d.media);
    update_gpu_lights_and_media(scene, d);
    return d;
}

}  // namespace snell::gpu
