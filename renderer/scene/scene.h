// The flat, GPU-friendly scene: world-space triangle arrays plus media, materials, lights and the camera.
//
// Produced by the glTF loader (gltf_loader.h) after every validation rule of scene-format.md; renderers read it
// and never the glTF. Boundary triangles of one medium are contiguous (Boundary::first_triangle..+count).
#pragma once

#include "core/camera.h"

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace snell {

inline constexpr uint32_t k_no_medium = 0xffffffffu;

/// A homogeneous medium enclosed by one closed, outward-oriented boundary.
struct Medium {
    std::string name;         ///< the glTF material name (or "material N")
    double int_ior = 1.5;     ///< index of refraction inside the boundary
    double ext_ior = 1.0;     ///< index outside (air)
    glm::dvec3 sigma_s{0.0};  ///< scattering coefficient, 1/scene unit, linear RGB
    glm::dvec3 sigma_a{0.0};  ///< absorption coefficient, 1/scene unit, linear RGB
    double g = 0.0;           ///< Henyey–Greenstein asymmetry, g > 0 forward

    double eta() const { return int_ior / ext_ior; }  ///< relative index n_inside / n_outside
    glm::dvec3 sigma_t() const { return sigma_s + sigma_a; }
};

/// What a triangle is: a medium boundary (a dielectric interface), an opaque Lambertian surface, or a thin pane
/// (KHR_materials_transmission without a volume: thin-walled glass, a window pane).
/// The values are the GPU's SNELL_SURFACE_* (shaders/shared/layouts.h; renderer/gpu/gpu_layouts.cpp checks).
enum class SurfaceKind : uint32_t { opaque = 0, boundary = 1, pane = 2 };

/// The most panes one visibility ray passes (thin_pane.h); a ray that meets more is blocked. Also the GPU's
/// SNELL_MAX_PANE_CROSSINGS (shaders/shared/layouts.h, checked equal in renderer/gpu/gpu_layouts.cpp).
inline constexpr uint32_t k_max_pane_crossings = 8;

/// Per-triangle surface description; triangles index into Scene::materials.
struct Material {
    std::string name;
    SurfaceKind kind = SurfaceKind::opaque;
    uint32_t medium = k_no_medium;  ///< index into Scene::media for boundaries
    glm::vec3 albedo{0.8f};         ///< Lambertian albedo of opaque surfaces and of a pane's untransmitted part
                                    ///< (baseColorFactor × texture mean)
    double transmission = 0.0;      ///< pane: KHR_materials_transmission's transmissionFactor t
    double ior = 1.5;               ///< pane: KHR_materials_ior's ior (the glass's index; air outside is 1)
};

/// KHR_lights_punctual's light types. The values are those of GpuLight's kind (shaders/shared/layouts.h).
enum class LightType : uint32_t {
    point = 0,        ///< a point light, or a sphere light when radius > 0
    directional = 1,  ///< a light at infinity: a collimated beam along `direction`
    spot = 2,         ///< a point light with the glTF cone falloff about `direction`
};

/// A point light, or a uniform sphere of the same total power when radius > 0 (radiance I/(π r²)); a directional
/// light (a beam along `direction`); or a spot light (a point light whose intensity falls off away from `direction`).
struct Light {
    std::string name;
    LightType type = LightType::point;
    glm::dvec3 position{0.0};              ///< point and spot lights (unused for directional lights)
    glm::dvec3 direction{0.0, 0.0, -1.0};  ///< directional and spot: unit world direction the light travels (node −Z)
    glm::dvec3 intensity{1.0};  ///< point, spot: radiant intensity, W/sr; directional: irradiance on a surface facing
                                ///< the beam, W/m²; linear RGB (glTF intensity · color)
    double radius = 0.0;        ///< 0 = point light (point lights only)
    double inner_cone = 0.0;    ///< spot: full intensity within this angle of `direction` (radians)
    double outer_cone = 0.7853981633974483;  ///< spot: no light beyond this angle (radians, glTF default π/4)
    bool is_default = false;  ///< placed by add_default_light (the file has no light), not read from the file

    bool at_infinity() const { return type == LightType::directional; }
};

/// The glTF specification's smooth spot falloff for a spot light's cone, as the pair (scale, offset) of its
/// recommended implementation: the factor is clamp(cos θ·scale + offset, 0, 1)², θ the angle from the axis.
glm::dvec2 spot_scale_offset(const Light& light);

/// The factor of KHR_lights_punctual's spot falloff for the unit direction `w` in which light leaves the light
/// (1 for other light types).
double spot_falloff(const Light& light, const glm::dvec3& w);

/// The kind of a light as `snell info` and the viewer overlay name it: "point", "sphere", "directional" or "spot",
/// with "default " in front for the light add_default_light placed.
std::string light_kind(const Light& light);

/// One medium boundary: a contiguous triangle range, closed and outward oriented (checked at load).
struct Boundary {
    std::string name;  ///< node/mesh name for messages
    uint32_t first_triangle = 0;
    uint32_t triangle_count = 0;
    uint32_t medium = 0;      ///< index into Scene::media
    uint32_t components = 1;  ///< number of disjoint closed shells
};

struct Scene {
    std::string source;  ///< the file it was loaded from

    std::vector<glm::vec3> positions;         ///< world space, scene units
    std::vector<glm::vec3> normals;           ///< world-space unit shading normals, one per position, outward
                                              ///< for boundaries; equal to the facet normal where the file had none
    std::vector<glm::uvec3> triangles;        ///< counter-clockwise seen from the side the normal points to
    std::vector<uint32_t> triangle_material;  ///< index into materials, one per triangle

    std::vector<Material> materials;
    std::vector<Medium> media;
    std::vector<Boundary> boundaries;       ///< boundary triangles first, in Boundary order, then opaque ones
    std::vector<uint32_t> triangle_medium;  ///< medium containing each opaque or pane triangle (k_no_medium: outside;
                                            ///< panes are always outside, scene_validate.cpp);
                                            ///< for boundary triangles, the medium they enclose
    std::vector<Light> lights;
    Camera camera;
    bool camera_from_file = false;  ///< false: framed from the bounding box

    std::vector<std::string> warnings;  ///< one line each, shown by `snell info` and logged by renderers

    size_t triangle_count() const { return triangles.size(); }
    bool is_boundary(uint32_t tri) const { return materials[triangle_material[tri]].kind == SurfaceKind::boundary; }
    bool is_pane(uint32_t tri) const { return materials[triangle_material[tri]].kind == SurfaceKind::pane; }
};

/// Axis-aligned bounds of a point set.
struct Bounds3 {
    glm::dvec3 lo{1e300};
    glm::dvec3 hi{-1e300};
    void grow(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    bool empty() const { return lo.x > hi.x; }
    glm::dvec3 center() const { return 0.5 * (lo + hi); }
    double diagonal() const { return empty() ? 0.0 : glm::length(hi - lo); }
};

/// Bounds of every vertex used by the given triangle range.
Bounds3 triangle_bounds(const Scene& scene, uint32_t first, uint32_t count);

}  // namespace snell
