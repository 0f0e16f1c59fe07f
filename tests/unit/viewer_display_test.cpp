// What the viewer puts on screen and how it turns a directional light, without a window: the row map that shows only
// rendered rows during a first pass (app/viewer/display_rows.cpp), the overlay's line per light
// (app/viewer/overlay_text.cpp) and Ctrl-drag's turn of a light at infinity with its marker
// (app/viewer/camera_control.cpp).
#include "app/viewer/camera_control.h"
#include "app/viewer/display_rows.h"
#include "app/viewer/overlay_text.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>
#include <numeric>
#include <set>

namespace snell {

TEST(ViewerDisplay, NothingFinishedShowsNothing) {
    EXPECT_TRUE(app::nearest_finished_rows({}, 100).empty());
    EXPECT_TRUE(app::nearest_finished_rows({150, 200}, 100).empty());  // rows past the image are not rows of it
}

TEST(ViewerDisplay, EveryRowFinishedIsTheIdentity) {
    std::vector<uint32_t> all(37);
    std::iota(all.begin(), all.end(), 0u);
    std::reverse(all.begin(), all.end());  // any order
    std::vector<uint32_t> map = app::nearest_finished_rows(all, 37);
    ASSERT_EQ(map.size(), 37u);
    for (uint32_t y = 0; y < 37; ++y) EXPECT_EQ(map[y], y);
}

TEST(ViewerDisplay, EachRowShowsTheNearestFinishedRow) {
    std::vector<uint32_t> map = app::nearest_finished_rows({3, 10}, 16);
    const uint32_t expected[16] = {3, 3, 3, 3, 3, 3, 3, 10, 10, 10, 10, 10, 10, 10, 10, 10};  // 6.5 is the midpoint
    for (uint32_t y = 0; y < 16; ++y) EXPECT_EQ(map[y], expected[y]) << y;
}

TEST(ViewerDisplay, APartialFirstPassIsShownOnlyThroughItsRows) {
    // The GPU pass order (layouts.h): pass row k is image row (k·S) mod H with S coprime to H. After any number
    // of finished rows, every screen row shows one of them and no row is farther from its source than the
    // largest gap between finished rows allows.
    const uint32_t height = 120, stride = 73;  // 73 ≈ 120/φ, coprime to 120
    for (uint32_t done = 1; done <= height; done += 7) {
        std::vector<uint32_t> finished;
        for (uint32_t k = 0; k < done; ++k) finished.push_back(k * stride % height);
        std::set<uint32_t> set(finished.begin(), finished.end());
        std::vector<uint32_t> map = app::nearest_finished_rows(finished, height);
        ASSERT_EQ(map.size(), height);
        for (uint32_t y = 0; y < height; ++y) {
            ASSERT_TRUE(set.count(map[y])) << "row " << y << " shows unrendered row " << map[y] << " after " << done;
            for (uint32_t r : finished) EXPECT_LE(std::abs(int(map[y]) - int(y)), std::abs(int(r) - int(y)));
        }
    }
}

TEST(ViewerDisplay, OverlaySaysWhichKindEachLightIs) {
    Scene s;
    Light point, sphere, fallback;
    point.name = "lamp";
    sphere.name = "bulb";
    sphere.radius = 0.05;
    fallback.name = "default light";
    fallback.radius = 0.1;
    fallback.is_default = true;
    s.lights = {point, sphere};
    std::vector<std::string> lines = app::light_overlay_lines(s);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NE(lines[0].find("light 0 'lamp': point"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("moved by Ctrl-drag"), std::string::npos) << lines[0];
    EXPECT_NE(lines[1].find("light 1 'bulb': sphere, radius 0.05"), std::string::npos) << lines[1];
    s.lights = {fallback};
    lines = app::light_overlay_lines(s);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NE(lines[0].find("default sphere"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find("the file has no light"), std::string::npos) << lines[0];
    EXPECT_EQ(lines[0].find("Ctrl-drag"), std::string::npos) << lines[0];  // the only light: nothing to tell apart
}

TEST(ViewerDisplay, OverlaySaysWhichWayDirectionalAndSpotLightsShine) {
    Scene s;
    Light sun, spot;
    sun.name = "sun", sun.type = LightType::directional, sun.direction = glm::dvec3(0, 0.6, -0.8);
    spot.name = "spot", spot.type = LightType::spot, spot.direction = glm::dvec3(0, 0, -1);
    spot.inner_cone = 0.1, spot.outer_cone = 0.5;
    s.lights = {sun, spot};
    std::vector<std::string> lines = app::light_overlay_lines(s);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NE(lines[0].find("light 0 'sun': directional, along (0.000, 0.600, -0.800) (Ctrl-drag turns it)"),
              std::string::npos)
        << lines[0];
    EXPECT_NE(lines[1].find("light 1 'spot': spot, cone 5.73-28.6 deg, along (0.000, 0.000, -1.000)"),
              std::string::npos)
        << lines[1];
    s.lights = {sun};  // the only light: it still says that Ctrl-drag turns it, not moves it
    EXPECT_NE(app::light_overlay_lines(s)[0].find("Ctrl-drag turns it"), std::string::npos);
}

TEST(ViewerDisplay, CtrlDragTurnsADirectionalLightsMarkerWithTheCursor) {
    // A camera at the origin looking along +y, z up; the focal point 4 ahead.
    Camera cam;
    cam.position = glm::dvec3(0.0), cam.forward = glm::dvec3(0, 1, 0), cam.up = glm::dvec3(0, 0, 1), cam.yfov = 0.8;
    const app::CameraControl control(cam, glm::dvec3(0, 4, 0), glm::dvec3(0, 0, 1), 2.0);
    const int w = 200, h = 200;
    // A sun behind the focal point and above it: travelling towards the camera and down.
    const glm::dvec3 dir0 = glm::normalize(glm::dvec3(0, -1, -0.5));
    glm::dvec2 m0, m1;
    ASSERT_TRUE(control.project(control.light_marker(dir0), w, h, m0));
    // Its marker is a fifth of the focal distance from the focal point, towards the light.
    EXPECT_NEAR(glm::length(control.light_marker(dir0) - glm::dvec3(0, 4, 0)), 0.8, 1e-12);
    // 20 pixels right and 10 up on a 200-pixel viewport: π/10 and π/20 rad of drag at 180° per viewport height.
    const glm::dvec3 dir1 = control.turn_light(dir0, 20, -10, h);
    EXPECT_NEAR(glm::length(dir1), 1.0, 1e-12);
    ASSERT_TRUE(control.project(control.light_marker(dir1), w, h, m1));
    EXPECT_GT(m1.x, m0.x + 1);  // the marker follows the cursor: right...
    EXPECT_LT(m1.y, m0.y - 1);  // ...and up (pixel y grows downwards)
    // The turn is the drag's part across ω_L, by its length: here ω_L·right = 0, so all of the horizontal π/10, and
    // the vertical π/20 times the sine of ω_L's angle from the camera's up.
    const glm::dvec3 w0 = -dir0;
    const double vertical = (3.14159265358979 / 20) * std::sqrt(1 - w0.z * w0.z);
    const double expected = std::hypot(3.14159265358979 / 10, vertical);
    EXPECT_NEAR(std::acos(std::clamp(glm::dot(dir0, dir1), -1.0, 1.0)), expected, 1e-9);
    // No drag, no turn. With ω_L along the camera's up, a vertical drag has no part across ω_L (nothing turns, and
    // nothing divides by zero); a horizontal one turns it by all of its π/10.
    EXPECT_EQ(control.turn_light(dir0, 0, 0, h), dir0);
    const glm::dvec3 down(0, 0, -1);
    EXPECT_EQ(control.turn_light(down, 0, -10, h), down);
    EXPECT_NEAR(std::acos(glm::dot(control.turn_light(down, 20, 0, h), down)), 3.14159265358979 / 10, 1e-9);
}

}  // namespace snell
