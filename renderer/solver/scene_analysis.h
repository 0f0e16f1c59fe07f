// What a scene needs: the analysis that lets each renderer build and run only the machinery the scene uses
// (no 2-D Newton for flat meshes, no occlusion pass without occluders, no sphere-light sampling for point lights).
// With the solver, whose rules it applies (flatness and ε_η: solver_types.h tol), not with the scene it reads.
#pragma once

#include "scene/scene.h"

#include <string>
#include <vector>

namespace snell {

/// A triangle is flat when all three vertex normals lie within tol::flat_normal_angle (1e-6 rad) of its geometric
/// normal (method.md §7.1).
bool triangle_is_flat(const Scene& scene, uint32_t triangle);

/// The geometric normal (unit, from the winding) of a triangle.
glm::dvec3 triangle_geometric_normal(const Scene& scene, uint32_t triangle);

struct BoundaryAnalysis {
    uint32_t triangles = 0;
    uint32_t shading_triangles = 0;   ///< triangles whose vertex normals differ from the facet normal
    uint32_t occluder_triangles = 0;  ///< opaque triangles inside this medium
    bool convex = false;              ///< every vertex behind every face plane (V→P visibility can be skipped
                                      ///< when there are also no occluders inside)
    bool index_matched = false;       ///< |η − 1| < 1e-6: straight-line connections (method.md §10)
    double eta = 1.0;
};

struct SceneAnalysis {
    uint32_t triangles = 0;
    uint32_t boundary_triangles = 0;
    uint32_t opaque_inside = 0;    ///< opaque triangles inside some medium (surface receivers / occluders)
    uint32_t opaque_outside = 0;   ///< opaque triangles outside every medium (ordinary direct lighting)
    uint32_t pane_triangles = 0;   ///< thin-pane triangles (always outside media): mirror, pass-through, diffuse base
    bool shading_normals = false;  ///< some boundary needs the 2-D Gauss–Newton solver
    bool flat_boundaries = false;  ///< some boundary triangle uses the 1-D Newton solver
    bool occluders_in_media = false;      ///< V→P visibility needed
    bool sphere_lights = false;           ///< some light has radius > 0
    bool directional_lights = false;      ///< some light is directional (at infinity)
    bool spot_lights = false;             ///< some light is a spot light
    bool needs_inner_visibility = false;  ///< some boundary is non-convex or holds occluders
    std::vector<BoundaryAnalysis> boundaries;

    /// One line per piece of machinery the renderers will run, for `snell info` and logs.
    std::vector<std::string> machinery() const;
};

SceneAnalysis analyze_scene(const Scene& scene);

/// Why method pathtrace cannot render the scene's directional lights ("" when there are none): it reaches lights by
/// hitting them, and a light at infinity without angular size is hit by no sampled ray.
std::string pathtrace_directional_problem(const Scene& scene);

}  // namespace snell
