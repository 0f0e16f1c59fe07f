// `snell info SCENE`: the scene summary and the analysis that decides which machinery renderers build.
#include "app/cli.h"
#include "app/commands.h"
#include "app/render_options.h"
#include "scene/gltf_loader.h"
#include "solver/scene_analysis.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace snell::app {

namespace {

std::string v3(const glm::dvec3& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
    return buf;
}

}  // namespace

int run_info(int argc, char** argv, int first) {
    Command cmd("info", "SCENE",
                "Loads SCENE with every validation rule and prints its summary: geometry, media, materials,\n"
                "lights and camera, and the analysis that decides what the renderers will run (1-D Newton for flat\n"
                "boundaries, 2-D Gauss-Newton for shading normals, inner visibility only with occluders, ...).",
                {default_light_option()}, {"SCENE"}, 1, 1);
    if (!cmd.parse(argc, argv, first)) return k_exit_ok;
    const Scene s = load_scene(cmd.positionals()[0], LoadLimits{}, parse_load_options(cmd));
    const SceneAnalysis a = analyze_scene(s);

    std::printf("scene: %s\n", s.source.c_str());
    std::printf("triangles: %u (boundary %u; opaque %u inside media, %u outside; thin pane %u)\n", a.triangles,
                a.boundary_triangles, a.opaque_inside, a.opaque_outside, a.pane_triangles);
    std::printf("vertices: %zu\n", s.positions.size());
    Bounds3 b = triangle_bounds(s, 0, uint32_t(s.triangles.size()));
    if (!b.empty()) std::printf("bounds: %s .. %s (diagonal %.6g)\n", v3(b.lo).c_str(), v3(b.hi).c_str(), b.diagonal());
    std::printf("media: %zu\n", s.media.size());
    for (size_t i = 0; i < s.boundaries.size(); ++i) {
        const Boundary& bd = s.boundaries[i];
        const Medium& m = s.media[bd.medium];
        const BoundaryAnalysis& ba = a.boundaries[i];
        std::printf("  [%zu] '%s' %s: %u triangles (%u flat, %u with shading normals), %u shell%s, %s\n", i,
                    m.name.c_str(), bd.name.c_str(), ba.triangles, ba.triangles - ba.shading_triangles,
                    ba.shading_triangles, bd.components, bd.components == 1 ? "" : "s",
                    ba.convex ? "convex" : "non-convex");
        std::printf(
            "      eta %.6g (int_ior %.6g / ext_ior %.6g), sigma_s %s, sigma_a %s /unit, g %.3g, occluders inside %u\n",
            m.eta(), m.int_ior, m.ext_ior, v3(m.sigma_s).c_str(), v3(m.sigma_a).c_str(), m.g, ba.occluder_triangles);
    }
    size_t opaque = 0;
    for (const Material& mat : s.materials) opaque += mat.kind == SurfaceKind::opaque;
    std::printf("opaque materials: %zu\n", opaque);
    for (const Material& mat : s.materials)
        if (mat.kind == SurfaceKind::opaque)
            std::printf("  '%s' albedo %s\n", mat.name.c_str(), v3(glm::dvec3(mat.albedo)).c_str());
    size_t panes = 0;
    for (const Material& mat : s.materials) panes += mat.kind == SurfaceKind::pane;
    std::printf("thin panes (transmission without a volume): %zu\n", panes);
    for (const Material& mat : s.materials)
        if (mat.kind == SurfaceKind::pane)
            std::printf("  '%s' thin pane: transmission %.6g, ior %.6g, albedo %s (mirror F, pass-through t(1 - F), "
                        "diffuse (1 - t)(1 - F))\n",
                        mat.name.c_str(), mat.transmission, mat.ior, v3(glm::dvec3(mat.albedo)).c_str());
    std::printf("lights: %zu\n", s.lights.size());
    for (const Light& l : s.lights) {
        if (l.type == LightType::directional)
            std::printf("  '%s' %s along %s, irradiance %s W/m^2\n", l.name.c_str(), light_kind(l).c_str(),
                        v3(l.direction).c_str(), v3(l.intensity).c_str());
        else if (l.type == LightType::spot)
            std::printf("  '%s' %s at %s along %s, cone %.4g..%.4g deg, intensity %s W/sr\n", l.name.c_str(),
                        light_kind(l).c_str(), v3(l.position).c_str(), v3(l.direction).c_str(),
                        l.inner_cone * 180.0 / 3.14159265358979, l.outer_cone * 180.0 / 3.14159265358979,
                        v3(l.intensity).c_str());
        else if (l.radius > 0)
            std::printf("  '%s' %s at %s, radius %.6g, intensity %s W/sr (radiance I/(pi r^2))\n", l.name.c_str(),
                        light_kind(l).c_str(), v3(l.position).c_str(), l.radius, v3(l.intensity).c_str());
        else
            std::printf("  '%s' %s at %s, intensity %s W/sr\n", l.name.c_str(), light_kind(l).c_str(),
                        v3(l.position).c_str(), v3(l.intensity).c_str());
        if (l.is_default)
            std::printf(
                "      the file has no light: placed relative to the camera (f3d's key light); --no-default-light removes it\n");
    }
    const Camera& c = s.camera;
    std::printf("camera: %s, position %s, forward %s, up %s, yfov %.4g deg, aspect %.4g\n",
                s.camera_from_file ? "from file" : "framed (no camera in file)", v3(c.position).c_str(),
                v3(c.forward).c_str(), v3(c.up).c_str(), c.yfov * 180.0 / 3.14159265358979, c.aspect);
    std::printf("renderers will run:\n");
    for (const std::string& m : a.machinery()) std::printf("  - %s\n", m.c_str());
    if (!s.warnings.empty()) {
        std::printf("warnings:\n");
        for (const std::string& w : s.warnings) std::printf("  - %s\n", w.c_str());
    }
    return k_exit_ok;
}

}  // namespace snell::app
