// The geometric rules of scene-format.md on the converted scene: every medium boundary closed and outward,
// no nested media, lights, camera and thin panes outside every medium; also records which medium holds each opaque
// triangle and frames a default camera when the file has none.
#include "core/math.h"
#include "scene/gltf_internal.h"
#include "scene/mesh_topology.h"

#include <algorithm>
#include <cmath>

namespace snell::gltf_detail {

namespace {

struct BoundaryGeometry {
    std::vector<glm::dvec3> positions;
    std::vector<glm::uvec3> triangles;
    Bounds3 bounds;
};

BoundaryGeometry boundary_geometry(const Scene& s, const Boundary& b) {
    BoundaryGeometry g;
    uint32_t lo = UINT32_MAX, hi = 0;
    for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count; ++t)
        for (int k = 0; k < 3; ++k) lo = std::min(lo, s.triangles[t][k]), hi = std::max(hi, s.triangles[t][k]);
    for (uint32_t v = lo; v <= hi; ++v) {
        g.positions.emplace_back(s.positions[v]);
        g.bounds.grow(g.positions.back());
    }
    for (uint32_t t = b.first_triangle; t < b.first_triangle + b.triangle_count; ++t)
        g.triangles.push_back(s.triangles[t] - glm::uvec3(lo));
    return g;
}

bool inside_bounds(const Bounds3& b, const glm::dvec3& p, double margin) {
    return glm::all(glm::greaterThanEqual(p, b.lo - margin)) && glm::all(glm::lessThanEqual(p, b.hi + margin));
}

double distance_to_mesh(const BoundaryGeometry& g, const glm::dvec3& p) {
    double d = 1e300;
    for (const glm::uvec3& t : g.triangles)
        d = std::min(d, point_triangle_distance(p, g.positions[t.x], g.positions[t.y], g.positions[t.z]));
    return d;
}

}  // namespace

void validate_scene(Context& ctx) {
    Scene& s = *ctx.scene;
    std::vector<BoundaryGeometry> geo;
    Bounds3 all;
    for (const glm::vec3& p : s.positions) all.grow(glm::dvec3(p));
    const double scene_scale = std::max(all.diagonal(), 1e-30);

    for (Boundary& b : s.boundaries) {
        geo.push_back(boundary_geometry(s, b));
        const BoundaryGeometry& g = geo.back();
        // Weld tolerance: 1e-6 of the boundary's size, far below any real feature and above float rounding of
        // transformed coordinates (relative 6e-8).
        ShellReport r = check_shell(g.positions, g.triangles, 1e-6 * g.bounds.diagonal());
        std::string who = b.name + " (medium '" + s.media[b.medium].name + "')";
        if (r.open_edges)
            ctx.error(who, "medium boundary is open: " + std::to_string(r.open_edges) +
                               " edges belong to only one triangle (a medium must be a closed mesh)");
        if (r.nonmanifold_edges)
            ctx.error(who, "medium boundary is not a 2-manifold: " + std::to_string(r.nonmanifold_edges) +
                               " edges are shared by more than two triangles");
        if (r.misoriented_edges)
            ctx.error(who, "medium boundary is not consistently oriented: " + std::to_string(r.misoriented_edges) +
                               " edges are traversed the same way by both triangles");
        if (!(r.signed_volume > 0))
            ctx.error(who, "medium boundary is inside-out (signed volume " + std::to_string(r.signed_volume) +
                               " <= 0): its triangles must wind counter-clockwise seen from outside");
        b.components = r.components;
    }

    // No nested or overlapping media: no vertex of one boundary inside another.
    for (size_t a = 0; a < geo.size(); ++a)
        for (size_t b = 0; b < geo.size(); ++b) {
            if (a == b || !inside_bounds(geo[b].bounds, geo[a].positions[0], 0.0)) continue;
            if (point_inside_mesh(geo[a].positions[0], geo[b].positions, geo[b].triangles))
                ctx.error(s.boundaries[a].name, "lies inside the medium boundary " + s.boundaries[b].name +
                                                    ": nested media are not supported");
        }

    // Which medium holds each opaque or pane triangle (by its centroid). A pane inside a medium would put a second
    // surface on the inner leg of every connection and a pane event inside the eye's medium segments: refused.
    for (uint32_t t = 0; t < s.triangles.size(); ++t) {
        if (s.is_boundary(t)) continue;
        glm::dvec3 c = (glm::dvec3(s.positions[s.triangles[t].x]) + glm::dvec3(s.positions[s.triangles[t].y]) +
                        glm::dvec3(s.positions[s.triangles[t].z])) /
                       3.0;
        s.triangle_medium[t] = k_no_medium;
        for (size_t b = 0; b < geo.size(); ++b)
            if (inside_bounds(geo[b].bounds, c, 0.0) && point_inside_mesh(c, geo[b].positions, geo[b].triangles)) {
                s.triangle_medium[t] = uint32_t(b);
                if (s.is_pane(t))
                    ctx.error(
                        "material '" + s.materials[s.triangle_material[t]].name + "'",
                        "a thin pane (transmission without KHR_materials_volume) lies inside the medium boundary " +
                            s.boundaries[b].name + ": panes inside media are not supported");
                break;
            }
    }

    // Lights outside every medium (method.md connects exactly one boundary crossing).
    const double touch = 1e-6 * scene_scale;  // 10^3·ε_len with ε_len = 1e-9·S (method.md §1.6, §10)
    for (const Light& l : s.lights)
        for (size_t b = 0; b < geo.size() && !l.at_infinity(); ++b) {  // a light at infinity is outside everything
            std::string who = "light '" + l.name + "'";
            bool near = inside_bounds(geo[b].bounds, l.position, l.radius + touch);
            if (near && point_inside_mesh(l.position, geo[b].positions, geo[b].triangles))
                ctx.error(who, "lies inside the medium boundary " + s.boundaries[b].name +
                                   " (lights must be outside every medium)");
            if (!near) continue;
            double d = distance_to_mesh(geo[b], l.position);
            if (l.radius > 0 && d <= l.radius)
                ctx.error(who, "sphere of radius " + std::to_string(l.radius) + " intersects the medium boundary " +
                                   s.boundaries[b].name);
            if (d - l.radius < touch)
                ctx.warn(who + " almost touches the medium boundary " + s.boundaries[b].name +
                         "; its connections are rejected");
        }

    // Camera: framed from the bounding box when the file has none, then checked.
    if (!s.camera_from_file) {
        Camera& cam = s.camera;
        glm::dvec3 c = all.empty() ? glm::dvec3(0.0) : all.center();
        double radius = all.empty() ? 1.0 : 0.5 * all.diagonal();
        cam.yfov = 0.8;
        cam.aspect = 1.0;
        cam.forward = {0, 0, -1};
        cam.up = {0, 1, 0};
        cam.position = c + glm::dvec3(0, 0, radius + 1.1 * radius / std::tan(0.5 * cam.yfov));
        cam.znear = 1e-4 * radius;
        if (!s.triangles.empty()) ctx.warn("no perspective camera: framing the bounding box from +Z");
    }
    for (size_t b = 0; b < geo.size(); ++b)
        if (inside_bounds(geo[b].bounds, s.camera.position, 0.0) &&
            point_inside_mesh(s.camera.position, geo[b].positions, geo[b].triangles))
            ctx.error("camera", "lies inside the medium boundary " + s.boundaries[b].name +
                                    " (the camera must be outside every medium)");
    if (s.triangles.empty()) ctx.warn("the scene has no triangles");
}

}  // namespace snell::gltf_detail
