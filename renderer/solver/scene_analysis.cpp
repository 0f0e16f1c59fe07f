// Scene analysis: per-boundary flatness, convexity and occluders, and the scene-wide feature switches.
#include "solver/scene_analysis.h"

#include "solver/solver_types.h"

#include <algorithm>
#include <cmath>

namespace snell {

glm::dvec3 triangle_geometric_normal(const Scene& scene, uint32_t t) {
    const glm::uvec3& tri = scene.triangles[t];
    glm::dvec3 p0(scene.positions[tri.x]), p1(scene.positions[tri.y]), p2(scene.positions[tri.z]);
    return glm::normalize(glm::cross(p1 - p0, p2 - p0));
}

bool triangle_is_flat(const Scene& scene, uint32_t t) {
    glm::dvec3 ng = triangle_geometric_normal(scene, t);
    // cos(1e-6 rad) = 1 − 5e-13: a vertex normal within 1e-6 rad of N_g.
    const double cos_limit = std::cos(solver::tol::flat_normal_angle);
    for (int k = 0; k < 3; ++k) {
        glm::dvec3 n = glm::normalize(glm::dvec3(scene.normals[scene.triangles[t][k]]));
        if (glm::dot(n, ng) < cos_limit) return false;
    }
    return true;
}

namespace {

/// Convex when every vertex of the boundary lies behind (or on) every face plane. O(faces × vertices), so only
/// attempted below a work cap; larger boundaries are treated as non-convex (the visibility test then runs).
bool boundary_is_convex(const Scene& s, const Boundary& b) {
    uint32_t lo = UINT32_MAX, hi = 0;
    for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count; ++t)
        for (int k = 0; k < 3; ++k) lo = std::min(lo, s.triangles[t][k]), hi = std::max(hi, s.triangles[t][k]);
    if (double(b.triangle_count) * double(hi - lo + 1) > 2e7) return false;
    Bounds3 bounds = triangle_bounds(s, b.first_triangle, b.triangle_count);
    const double eps = 1e-7 * bounds.diagonal();  // float coordinates: relative rounding ~6e-8
    for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count; ++t) {
        glm::dvec3 n = triangle_geometric_normal(s, t);
        glm::dvec3 p0(s.positions[s.triangles[t].x]);
        for (uint32_t v = lo; v <= hi; ++v)
            if (glm::dot(glm::dvec3(s.positions[v]) - p0, n) > eps) return false;
    }
    return b.components == 1;
}

}  // namespace

SceneAnalysis analyze_scene(const Scene& s) {
    SceneAnalysis a;
    a.triangles = uint32_t(s.triangles.size());
    a.boundaries.resize(s.boundaries.size());
    for (size_t i = 0; i < s.boundaries.size(); ++i) {
        const Boundary& b = s.boundaries[i];
        BoundaryAnalysis& ba = a.boundaries[i];
        ba.triangles = b.triangle_count;
        ba.eta = s.media[b.medium].eta();
        ba.index_matched = std::abs(ba.eta - 1.0) < solver::tol::index_matched;  // ε_η (f64), method.md §1.6
        for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count; ++t)
            if (!triangle_is_flat(s, t)) ++ba.shading_triangles;
        ba.convex = boundary_is_convex(s, b);
        a.boundary_triangles += b.triangle_count;
        if (ba.shading_triangles) a.shading_normals = true;
        if (ba.shading_triangles < ba.triangles) a.flat_boundaries = true;
    }
    for (uint32_t t = 0; t < s.triangles.size(); ++t) {
        if (s.is_boundary(t)) continue;
        if (s.is_pane(t)) ++a.pane_triangles;
        else if (s.triangle_medium[t] == k_no_medium) ++a.opaque_outside;
        else {
            ++a.opaque_inside;
            ++a.boundaries[s.triangle_medium[t]].occluder_triangles;
        }
    }
    a.occluders_in_media = a.opaque_inside > 0;
    for (const BoundaryAnalysis& ba : a.boundaries)
        if (!ba.convex || ba.occluder_triangles) a.needs_inner_visibility = true;
    for (const Light& l : s.lights)
        if (l.radius > 0) a.sphere_lights = true;
    for (const Light& l : s.lights) {
        a.directional_lights = a.directional_lights || l.type == LightType::directional;
        a.spot_lights = a.spot_lights || l.type == LightType::spot;
    }
    return a;
}

std::vector<std::string> SceneAnalysis::machinery() const {
    std::vector<std::string> m;
    if (boundaries.empty()) m.push_back("no medium boundaries: only direct lighting of opaque surfaces");
    if (flat_boundaries) m.push_back("1-D bracketed Newton on flat boundary triangles");
    if (shading_normals)
        m.push_back("2-D damped Gauss-Newton with subdivision oracle on shading-normal triangles, ray-differential D");
    for (const BoundaryAnalysis& b : boundaries)
        if (b.index_matched) {
            m.push_back("straight-line connections for index-matched boundaries (|eta - 1| < 1e-6)");
            break;
        }
    if (!boundaries.empty())
        m.push_back(needs_inner_visibility ? "visibility V->P inside media (non-convex boundary or occluders)"
                                           : "no visibility test V->P (convex boundaries without occluders)");
    if (occluders_in_media) m.push_back("surface receivers on opaque surfaces inside media");
    if (opaque_outside) m.push_back("direct lighting with shadow rays on opaque surfaces outside media");
    if (pane_triangles)
        m.push_back("thin panes: Fresnel mirror and straight pass-through for eye rays, t(1 - F) per pane on shadow "
                    "and connection rays, (1 - t)(1 - F) diffuse");
    if (directional_lights)
        m.push_back("directional lights: connections to a light at infinity (fixed w_L, collimated D)");
    if (spot_lights) m.push_back("spot lights: the glTF cone falloff on the direction leaving the light, per root");
    if (directional_lights || spot_lights) m.push_back(sphere_lights ? "spherical-light sampling" : "no sphere lights");
    else m.push_back(sphere_lights ? "spherical-light sampling" : "point lights only");
    return m;
}

std::string pathtrace_directional_problem(const Scene& scene) {
    for (const Light& l : scene.lights)
        if (l.at_infinity())
            return scene.source + ": method pathtrace cannot reach the directional light '" + l.name +
                   "': it reaches lights by hitting them, and a light at infinity without angular size is hit by no "
                   "sampled ray (use walter or naive)";
    return "";
}

}  // namespace snell
