// Edits of a loaded scene that keep it valid (the viewer's light drag, `snell render --light`).
#pragma once

#include "scene/scene.h"

namespace snell {

/// Moves light `index` to `position`. Throws snell::Error (scene left unchanged) when the light would be inside a
/// medium or its sphere would touch a boundary (the method connects exactly one boundary crossing), or when it is a
/// directional light, which has no position.
void set_light_position(Scene& scene, size_t index, const glm::dvec3& position);

/// True when `position` is a valid place for light `index` (same rules, no throw).
bool light_position_valid(const Scene& scene, size_t index, const glm::dvec3& position);

}  // namespace snell
