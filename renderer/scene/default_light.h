// The light a scene gets when its file has none: f3d's key light (VTK's light kit), placed relative to the camera.
//
// Files exported without lights (most of Blender's and Khronos' test files) rendered black. f3d lights such files
// with VTK's light kit, whose key light sits 50° above and 10° to the right of the view direction, seen from the
// focal point, at 0.75 of full white. snell keeps that key light alone (one light, the kind snell connects
// through the boundary), as a small sphere so that every method, pathtrace included, can use it.
#pragma once

#include "scene/scene.h"

namespace snell {

/// The key light's placement in the camera's frame (VTK vtkLightKit defaults, which f3d uses).
inline constexpr double k_default_light_elevation_deg = 50.0;  ///< above the view direction, toward camera.up
inline constexpr double k_default_light_azimuth_deg = 10.0;    ///< toward camera.right
/// Irradiance the light gives at the focal point, facing it, W/m²: 0.75·π, so that a white Lambertian surface
/// facing the light has radiance 0.75 (the light kit's key intensity 0.75 of full white, 1 = display white).
inline constexpr double k_default_light_irradiance = 0.75 * 3.14159265358979323846;
/// Sphere radius as a fraction of the light's distance to the focal point: about 1.1° seen from there, a point
/// for the eye and for shadows, but a sphere for the pathtrace method (which needs one).
inline constexpr double k_default_light_radius_fraction = 0.02;

/// The default light for `scene`'s camera and geometry (not added): white, on the ray from the focal point (the
/// point of the view axis nearest the centre of the bounds, as the viewer orbits around) in the key direction,
/// at the camera's distance from the focal point or farther, so that its sphere stays outside 1.5× the bounding
/// sphere (outside every medium and every object). Marked Light::is_default.
Light default_light(const Scene& scene);

/// The one-call hook of the loader: when `scene` has geometry and no light, adds default_light(scene) with a line
/// in Scene::warnings saying so and returns true; otherwise leaves the scene unchanged and returns false.
bool add_default_light(Scene& scene);

}  // namespace snell
