// The default light (renderer/scene/default_light.h): added exactly when a file has no light and the loader is not
// told otherwise, placed as f3d's key light relative to the camera, outside every medium and object, with the
// irradiance it promises at the focal point.
#include "core/math.h"
#include "scene/default_light.h"
#include "scene/gltf_loader.h"
#include "scene/scene_edit.h"
#include "tests/support/gltf_writer.h"

#include <cmath>
#include <gtest/gtest.h>

namespace snell {

namespace {

/// The glass box scene without its light node and light.
test::TestScene unlit_glass_box() {
    test::TestScene sc = test::glass_box_scene();
    sc.nodes.erase(sc.nodes.begin() + 1);  // nodes: box, light, camera
    sc.lights.clear();
    return sc;
}

Scene load(const test::TestScene& sc, bool default_light) {
    LoadOptions options;
    options.default_light = default_light;
    return load_scene(test::write_gltf(sc, test::make_temp_dir("default-light")), LoadLimits{}, options);
}

bool has_warning(const Scene& s, const std::string& part) {
    for (const std::string& w : s.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

/// The viewer's focal point: the point of the view axis nearest the centre of the bounds.
glm::dvec3 focal_point(const Scene& s) {
    glm::dvec3 c = triangle_bounds(s, 0, uint32_t(s.triangles.size())).center();
    return s.camera.position + s.camera.forward * glm::dot(c - s.camera.position, s.camera.forward);
}

}  // namespace

TEST(DefaultLight, AppearsExactlyWhenTheFileHasNone) {
    // No light in the file: one default light, said in the warnings.
    Scene unlit = load(unlit_glass_box(), true);
    ASSERT_EQ(unlit.lights.size(), 1u);
    EXPECT_TRUE(unlit.lights[0].is_default);
    EXPECT_EQ(light_kind(unlit.lights[0]), "default sphere");
    EXPECT_TRUE(has_warning(unlit, "added the default light"));
    EXPECT_FALSE(has_warning(unlit, "renders will be black"));
    // Turned off: no light, and the warning says the render will be black.
    Scene off = load(unlit_glass_box(), false);
    EXPECT_TRUE(off.lights.empty());
    EXPECT_TRUE(has_warning(off, "renders will be black"));
    EXPECT_FALSE(has_warning(off, "default light"));
    // A file with a light keeps exactly its own, default light or not.
    for (bool option : {true, false}) {
        Scene lit = load(test::glass_box_scene(), option);
        ASSERT_EQ(lit.lights.size(), 1u);
        EXPECT_FALSE(lit.lights[0].is_default);
        EXPECT_DOUBLE_EQ(lit.lights[0].position.z, 4.0);
        EXPECT_FALSE(has_warning(lit, "default light"));
    }
    // A directional or a spot light is a light too: no default light beside it.
    for (const char* type : {"directional", "spot"}) {
        test::TestScene sc = test::glass_box_scene();
        sc.lights[0].type = type;
        Scene s = load(sc, true);
        ASSERT_EQ(s.lights.size(), 1u) << type;
        EXPECT_FALSE(s.lights[0].is_default) << type;
        EXPECT_EQ(light_kind(s.lights[0]), type);
        EXPECT_FALSE(has_warning(s, "default light")) << type;
    }
    // No geometry: nothing to light, no light added.
    Scene empty;
    EXPECT_FALSE(add_default_light(empty));
    EXPECT_TRUE(empty.lights.empty());
}

TEST(DefaultLight, IsTheKeyLightAboveAndRightOfTheViewAtTheCameraDistance) {
    Scene s = load(unlit_glass_box(), true);
    const Light& l = s.lights[0];
    const Camera& cam = s.camera;
    const glm::dvec3 focal = focal_point(s);
    const glm::dvec3 to_light = l.position - focal;
    const double d = glm::length(to_light);
    const glm::dvec3 dir = to_light / d;
    // VTK's light kit angles in the camera's frame, exactly (only rounding: 1e-12).
    const double elevation = std::asin(glm::dot(dir, cam.up)) * 180.0 / k_pi;
    const double azimuth = std::atan2(glm::dot(dir, cam.right()), glm::dot(dir, -cam.forward)) * 180.0 / k_pi;
    EXPECT_NEAR(elevation, k_default_light_elevation_deg, 1e-9);
    EXPECT_NEAR(azimuth, k_default_light_azimuth_deg, 1e-9);
    // The camera (6 from the box centre) is farther than 1.6 bounding radii (1.6·√3 = 2.77): the camera's distance.
    EXPECT_NEAR(d, glm::length(cam.position - focal), 1e-9);
    // Irradiance at the focal point, facing the light: I/d² (a sphere of the same power gives the same outside it).
    EXPECT_NEAR(l.intensity.x / (d * d), k_default_light_irradiance, 1e-12 * k_default_light_irradiance);
    EXPECT_EQ(l.intensity.x, l.intensity.z);  // white
    EXPECT_NEAR(l.radius, k_default_light_radius_fraction * d, 1e-12);
    EXPECT_TRUE(light_position_valid(s, 0, l.position));
}

TEST(DefaultLight, StaysClearOfTheGeometryWhenTheCameraIsClose) {
    // The camera 0.5 above the box's front face (inside its bounding sphere): the light at the camera's distance
    // would sit among the geometry, so it moves out along its direction to 1.6 bounding radii from the centre.
    test::TestScene sc = unlit_glass_box();
    sc.nodes[1].translation = {0, 0, 1.5};
    Scene s = load(sc, true);
    ASSERT_EQ(s.lights.size(), 1u);
    const Light& l = s.lights[0];
    const Bounds3 b = triangle_bounds(s, 0, uint32_t(s.triangles.size()));
    const double radius = 0.5 * b.diagonal();
    EXPECT_NEAR(glm::length(l.position - b.center()), 1.6 * radius, 1e-9 * radius);
    EXPECT_LE(l.radius, 0.1 * radius);
    EXPECT_GT(glm::length(l.position - s.camera.position), 1.5 - 1e-12);  // not at the camera either
    EXPECT_TRUE(light_position_valid(s, 0, l.position));
    // Still the key direction from the focal point.
    const glm::dvec3 dir = glm::normalize(l.position - focal_point(s));
    EXPECT_NEAR(std::asin(glm::dot(dir, s.camera.up)) * 180.0 / k_pi, k_default_light_elevation_deg, 1e-9);
}

TEST(DefaultLight, FollowsAFramedCamera) {
    // Without a camera in the file the loader frames the bounds from +Z; the light follows that camera.
    test::TestScene sc = unlit_glass_box();
    sc.nodes[1].camera = false;
    Scene s = load(sc, true);
    ASSERT_FALSE(s.camera_from_file);
    ASSERT_EQ(s.lights.size(), 1u);
    const glm::dvec3 dir = glm::normalize(s.lights[0].position - focal_point(s));
    EXPECT_GT(glm::dot(dir, s.camera.up), 0.7);        // sin 50° = 0.77: above
    EXPECT_GT(glm::dot(dir, s.camera.right()), 0.1);   // cos 50° sin 10° = 0.11: a little to the right
    EXPECT_GT(glm::dot(dir, -s.camera.forward), 0.6);  // cos 50° cos 10° = 0.63: on the camera's side
}

}  // namespace snell
