// Flattening the solver's boundary meshes for the GPU (solver_data.h).
//
// Everything the culling tests bound is rounded to f32 here, so each bound is widened by the rounding it suffers:
// a sphere centre rounded to f32 moves by at most 2^-24 of its largest coordinate per component, so the radius
// grows by 1e-6·(max|c| + r), about 10× that motion; cone cosines and sines are taken in f64 before rounding
// (their f32 error, ~6e-8, is far inside the shader's ε_ang = 1e-5 slack).
#include "gpu/solver_data.h"

#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace snell::gpu {

using namespace gpu_layout;

namespace {

glm::vec4 v4(const glm::dvec3& v, double w = 0.0) { return glm::vec4(float(v.x), float(v.y), float(v.z), float(w)); }

/// A bounding-sphere radius that still bounds after the centre is rounded to f32.
float widened_radius(const glm::dvec3& c, double r) {
    double m = std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)});
    float out = float(r + 1e-6 * (m + r));
    return std::nextafter(out, std::numeric_limits<float>::infinity());
}

bool f32_sliver(const solver::SolverTriangle& t) {
    glm::dvec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0;
    return glm::length(glm::cross(e1, e2)) < 1e-7 * (glm::dot(e1, e1) + glm::dot(e2, e2));
}

}  // namespace

GpuSolverTriangle to_gpu_triangle(const solver::SolverTriangle& t) {
    GpuSolverTriangle g{};
    g.p0 = v4(t.p0), g.p1 = v4(t.p1), g.p2 = v4(t.p2);
    g.n0 = v4(t.n0), g.n1 = v4(t.n1), g.n2 = v4(t.n2);
    g.ng = v4(t.ng);
    g.center_radius = glm::vec4(glm::vec3(t.center), widened_radius(t.center, t.radius));
    g.cone = v4(t.cone.axis, t.cone.angle);
    uint32_t flags = (t.flat ? SNELL_TRI_FLAT : 0u) | (t.sliver ? SNELL_TRI_SLIVER : 0u);
    g.info = glm::uvec4(flags, t.owns_edge, t.owns_vertex, t.scene_triangle);
    g.cone_cs = glm::vec4(float(t.cone.cos_angle), float(t.cone.sin_angle), 0.0f, 0.0f);
    g.neighbor = glm::uvec4(SNELL_NO_TRIANGLE);  // made global by build_solver_data
    return g;
}

GpuPnNode to_gpu_node(const solver::PnNode& n, uint32_t node_offset, uint32_t triangle_offset) {
    GpuPnNode g{};
    g.lo_radius = v4(n.lo, 0.0);
    g.lo_radius.w = widened_radius(n.center, n.radius);
    g.hi_angle = v4(n.hi, n.cone.angle);
    g.center_cos = v4(n.center, n.cone.cos_angle);
    g.axis_sin = v4(n.cone.axis, n.cone.sin_angle);
    if (n.leaf()) g.link = glm::uvec4(n.first + triangle_offset, n.count, 1u, 0u);
    else g.link = glm::uvec4(n.left + node_offset, n.right + node_offset, 0u, 0u);
    return g;
}

void build_solver_data(const Scene& scene, const SceneAnalysis& analysis,
                       const std::vector<solver::BoundaryMesh>& meshes, std::vector<GpuPnNode>& nodes,
                       std::vector<GpuSolverTriangle>& triangles, std::vector<GpuMedium>& media) {
    nodes.clear();
    triangles.clear();
    if (media.size() < scene.media.size()) media.resize(scene.media.size());
    for (size_t i = 0; i < scene.media.size(); ++i) {
        const Medium& m = scene.media[i];
        media[i].sigma_s_g = v4(m.sigma_s, m.g);
        media[i].sigma_a_eta = v4(m.sigma_a, m.eta());
        media[i].range = glm::uvec4(0u);
        media[i].bound = glm::vec4(0.0f);
        media[i].scale = glm::vec4(1.0f, float(solver::tol::length_rel), 0.0f, 0.0f);
    }
    for (const solver::BoundaryMesh& mesh : meshes) {
        const uint32_t medium = scene.boundaries[mesh.boundary].medium;
        const uint32_t node_offset = uint32_t(nodes.size()), triangle_offset = uint32_t(triangles.size());
        bool any_shading = false, any_flat = false;
        for (const solver::SolverTriangle& t : mesh.triangles) {
            triangles.push_back(to_gpu_triangle(t));
            for (int e = 0; e < 3; ++e)
                if (t.neighbor[e] != UINT32_MAX) triangles.back().neighbor[e] = t.neighbor[e] + triangle_offset;
            any_shading |= !t.flat;
            any_flat |= t.flat;
        }
        for (const solver::PnNode& n : mesh.nodes) nodes.push_back(to_gpu_node(n, node_offset, triangle_offset));
        uint32_t flags = 0;
        if (mesh.boundary < analysis.boundaries.size()) {
            const BoundaryAnalysis& ba = analysis.boundaries[mesh.boundary];
            if (!ba.convex || ba.occluder_triangles > 0) flags |= SNELL_MEDIUM_INNER_VISIBILITY;
        } else {
            flags |= SNELL_MEDIUM_INNER_VISIBILITY;  // unknown: the safe choice
        }
        if (std::abs(mesh.eta - 1.0) < k_gpu_index_matched) flags |= SNELL_MEDIUM_INDEX_MATCHED;
        if (any_shading) flags |= SNELL_MEDIUM_HAS_SHADING;
        if (any_flat) flags |= SNELL_MEDIUM_HAS_FLAT;
        GpuMedium& g = media[medium];
        g.sigma_a_eta.w = float(mesh.eta);
        g.bound = glm::vec4(glm::vec3(mesh.bound_center), widened_radius(mesh.bound_center, mesh.bound_radius));
        g.range = glm::uvec4(node_offset, triangle_offset, uint32_t(mesh.triangles.size()), flags);
        // ε_len of the f32 column: 1e-5·S (method.md §1.6).
        g.scale = glm::vec4(float(mesh.scale), float(1e-5 * mesh.scale), float(mesh.nodes.size()), 0.0f);
    }
}

SolverData build_solver_data(const Scene& scene, const std::vector<solver::BoundaryMesh>& meshes) {
    SolverData d;
    d.media.resize(scene.media.size());
    build_solver_data(scene, analyze_scene(scene), meshes, d.nodes, d.triangles, d.media);
    for (const GpuMedium& m : d.media) {
        d.any_shading |= (m.range.w & SNELL_MEDIUM_HAS_SHADING) != 0;
        d.any_flat |= (m.range.w & SNELL_MEDIUM_HAS_FLAT) != 0;
        d.any_index_matched |= (m.range.w & SNELL_MEDIUM_INDEX_MATCHED) != 0;
    }
    for (const solver::BoundaryMesh& mesh : meshes)
        for (const solver::SolverTriangle& t : mesh.triangles) d.f32_slivers += !t.sliver && f32_sliver(t);
    return d;
}

std::vector<SpecConstant> solver_spec_constants(const SolverData& data) {
    return {{SNELL_SPEC_SHADING, data.any_shading ? 1u : 0u},
            {SNELL_SPEC_FLAT, data.any_flat ? 1u : 0u},
            {SNELL_SPEC_INDEX_MATCHED, data.any_index_matched ? 1u : 0u}};
}

}  // namespace snell::gpu
