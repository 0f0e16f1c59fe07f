// Interactive camera and light manipulation with f3d's conventions: left-drag orbits around the focal point,
// middle or Shift-drag pans, the wheel zooms, Enter resets; Ctrl-drag moves the light in the view plane (turns a
// directional light) and Ctrl-wheel along the view axis. Pure math on snell::Camera (no GLFW here), so scripts and
// tests drive it too.
#pragma once

#include "core/camera.h"

#include <glm/glm.hpp>

namespace snell::app {

class CameraControl {
public:
    /// Starts from `initial`, orbiting around `focal` with `up` as the world's vertical axis.
    CameraControl(const Camera& initial, const glm::dvec3& focal, const glm::dvec3& up, double scene_size);

    /// Left-drag by (dx, dy) pixels of a viewport `height` pixels tall: yaw about `up`, pitch about the view's right.
    void orbit(double dx, double dy, double height);
    /// Middle/Shift-drag: move camera and focal point in the view plane (the focal point follows the cursor).
    void pan(double dx, double dy, double height);
    /// Wheel: scale the distance to the focal point by 0.9^steps (positive steps move closer).
    void zoom(double steps);
    /// Enter: back to the initial view.
    void reset();

    /// Light moved in the view plane through `light` by a drag of (dx, dy) pixels (keeps its depth).
    glm::dvec3 drag_light(const glm::dvec3& light, double dx, double dy, double height) const;
    /// Light moved along the view axis by `steps` × 5% of the scene size (Ctrl-wheel).
    glm::dvec3 push_light(const glm::dvec3& light, double steps) const;
    /// Nudge by one step (2% of the scene size) along the camera's right (x), up (y) or forward (z) axis.
    glm::dvec3 nudge_light(const glm::dvec3& light, int axis, double sign) const;
    /// A directional light's unit direction of travel turned by a drag of (dx, dy) pixels (Ctrl-drag): the direction
    /// towards the light (its marker, light_marker) follows the cursor in the view plane, by 180° per viewport height
    /// as orbit turns the camera.
    glm::dvec3 turn_light(const glm::dvec3& direction, double dx, double dy, double height) const;
    /// Where the viewer marks a light at infinity travelling along unit `direction`: towards it from the focal point,
    /// a fifth of the focal distance out (always in front of the camera, within 14° of the focal point).
    glm::dvec3 light_marker(const glm::dvec3& direction) const;

    const Camera& camera() const { return m_camera; }
    const glm::dvec3& focal() const { return m_focal; }

    /// Pixel position of a world point on a width×height image (y from the top); false when behind the camera.
    bool project(const glm::dvec3& p, int width, int height, glm::dvec2& pixel) const;

private:
    void apply();
    Camera m_initial, m_camera;
    glm::dvec3 m_focal, m_initial_focal, m_up;
    double m_scene_size;
};

}  // namespace snell::app
