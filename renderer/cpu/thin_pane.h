// Thin panes on the CPU reference (thin-walled KHR_materials_transmission, docs/scene_format.md): the light a
// visibility ray carries through the panes it crosses, t·(1 − F) per pane, and the shading normal F is taken on.
#pragma once

#include "cpu/embree_scene.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

namespace snell::cpu {

/// The unit shading normal of triangle `tri` at barycentrics (u, v) (Hit's convention): its vertex normals
/// interpolated, `fallback` where they cancel.
glm::dvec3 interpolated_normal(const Scene& s, uint32_t tri, double u, double v, const glm::dvec3& fallback);

/// The fraction of light that arrives along the ray origin + t·dir (unit dir) over t in (tnear, tfar): the product of
/// pane_split(cos, ior, t).pass over the panes it crosses (cos to each pane's shading normal), and 0 when an opaque
/// surface, a medium boundary or more than k_max_pane_crossings panes lie on it. After a pane the walk goes on from
/// `eps` past it, so the pane's neighbouring triangle at a shared edge is not crossed twice.
double pane_visibility(const EmbreeScene& embree, const Scene& scene, const glm::dvec3& origin, const glm::dvec3& dir,
                       double tnear, double tfar, double eps);

}  // namespace snell::cpu
