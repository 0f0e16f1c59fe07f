// The lines of the viewer overlay that describe the scene's lights: which kind each is and where it comes from.
#pragma once

#include "scene/scene.h"

#include <string>
#include <vector>

namespace snell::app {

/// One line per light, "light I 'NAME': KIND ..." with the kind of light_kind() (point, sphere, directional, spot,
/// default sphere), its radius for a sphere, its cone in degrees for a spot and its direction of travel for a spot
/// or a directional light; the default light's line says that the file has none. Light 0 is the one the viewer
/// moves, and its line says so when there are several, or that Ctrl-drag turns it when it is directional.
std::vector<std::string> light_overlay_lines(const Scene& scene);

}  // namespace snell::app
