// The default key light: where it goes relative to the camera and the geometry, and how bright it is.
#include "scene/default_light.h"

#include "core/error.h"
#include "core/math.h"
#include "scene/scene_edit.h"

#include <algorithm>
#include <cmath>

namespace snell {

Light default_light(const Scene& scene) {
    const Camera& cam = scene.camera;
    const Bounds3 bounds = triangle_bounds(scene, 0, uint32_t(scene.triangles.size()));
    const glm::dvec3 centre = bounds.empty() ? cam.position + cam.forward : bounds.center();
    const double radius = 0.5 * bounds.diagonal();  // every vertex lies within it of the centre
    const glm::dvec3 f = glm::normalize(cam.forward), u = glm::normalize(cam.up), r = cam.right();

    // The focal point the viewer orbits around: the point of the view axis nearest the centre (a centre behind
    // the camera puts it just in front of it).
    const double scale = std::max(radius, 1e-12);
    const glm::dvec3 focal = cam.position + f * std::max(glm::dot(centre - cam.position, f), 1e-3 * scale);

    // VTK's SetDirectionAngle(elevation, azimuth) in the camera's frame: from the focal point, toward the camera
    // (−forward), turned up by the elevation and right by the azimuth.
    const double el = k_default_light_elevation_deg * k_pi / 180.0, az = k_default_light_azimuth_deg * k_pi / 180.0;
    const glm::dvec3 dir = std::cos(el) * std::sin(az) * r + std::sin(el) * u + std::cos(el) * std::cos(az) * (-f);

    // As far as the camera (the light kit's lights travel with the camera), but never closer to the centre than
    // 1.6 bounding radii: the far root of |focal + D·dir − centre| = 1.6·radius when the line meets that sphere.
    double distance = glm::length(cam.position - focal);
    const glm::dvec3 v = focal - centre;
    const double b = glm::dot(v, dir), disc = b * b - glm::dot(v, v) + (1.6 * radius) * (1.6 * radius);
    if (disc > 0) distance = std::max(distance, -b + std::sqrt(disc));
    distance = std::max(distance, 1e-3 * scale);

    Light light;
    light.name = "default light";
    light.position = focal + distance * dir;
    // At most 0.1 bounding radii: the sphere then stays 1.5 radii from the centre, clear of every triangle.
    light.radius = k_default_light_radius_fraction * distance;
    if (radius > 0) light.radius = std::min(light.radius, 0.1 * radius);
    // A sphere of the same power as the point light gives the same irradiance I/D² outside it (scene-format.md).
    light.intensity = glm::dvec3(k_default_light_irradiance * distance * distance);
    light.is_default = true;
    return light;
}

bool add_default_light(Scene& scene) {
    if (!scene.lights.empty() || scene.triangles.empty()) return false;
    Light light = default_light(scene);
    scene.lights.push_back(light);
    // By construction outside every medium and clear of every boundary; checked with the loader's own rule anyway,
    // so that a change to the placement cannot put a light where the method may not connect it.
    if (!light_position_valid(scene, scene.lights.size() - 1, light.position)) {
        scene.lights.pop_back();
        throw Error(scene.source +
                    ": default light: no valid place found next to the camera (add a light to the file)");
    }
    scene.warnings.push_back("the file has no light: added the default light (f3d's key light, " +
                             std::to_string(int(k_default_light_elevation_deg)) + " deg above and " +
                             std::to_string(int(k_default_light_azimuth_deg)) +
                             " deg right of the view from the focal point; --no-default-light turns it off)");
    return true;
}

}  // namespace snell
