// Orbit, pan, zoom and light drag (see camera_control.h).
#include "app/viewer/camera_control.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/rotate_vector.hpp>

namespace snell::app {

CameraControl::CameraControl(const Camera& initial, const glm::dvec3& focal, const glm::dvec3& up, double scene_size)
    : m_initial(initial), m_camera(initial), m_focal(focal), m_initial_focal(focal), m_up(glm::normalize(up)),
      m_scene_size(scene_size) {}

void CameraControl::orbit(double dx, double dy, double height) {
    // A drag across the whole viewport height turns by 180°.
    const double k = 3.14159265358979 / std::max(1.0, height);
    glm::dvec3 offset = m_camera.position - m_focal;
    offset = glm::rotate(offset, -dx * k, m_up);
    glm::dvec3 forward = glm::normalize(-offset);
    glm::dvec3 right = glm::normalize(glm::cross(forward, m_up));
    glm::dvec3 pitched = glm::rotate(offset, -dy * k, right);
    // Keep away from the poles so the up vector stays defined.
    if (std::abs(glm::dot(glm::normalize(pitched), m_up)) < 0.995) offset = pitched;
    m_camera.position = m_focal + offset;
    apply();
}

void CameraControl::pan(double dx, double dy, double height) {
    double dist = glm::length(m_camera.position - m_focal);
    double world_per_pixel = 2.0 * dist * std::tan(0.5 * m_camera.yfov) / std::max(1.0, height);
    glm::dvec3 shift = (-dx * m_camera.right() + dy * m_camera.up) * world_per_pixel;
    m_camera.position += shift;
    m_focal += shift;
    apply();
}

void CameraControl::zoom(double steps) {
    glm::dvec3 offset = m_camera.position - m_focal;
    double len = glm::length(offset) * std::pow(0.9, steps);
    len = std::max(len, 1e-4 * m_scene_size);
    m_camera.position = m_focal + glm::normalize(offset) * len;
    apply();
}

void CameraControl::reset() {
    m_camera = m_initial;
    m_focal = m_initial_focal;
}

void CameraControl::apply() {
    m_camera.forward = glm::normalize(m_focal - m_camera.position);
    glm::dvec3 right = glm::normalize(glm::cross(m_camera.forward, m_up));
    m_camera.up = glm::normalize(glm::cross(right, m_camera.forward));
}

glm::dvec3 CameraControl::drag_light(const glm::dvec3& light, double dx, double dy, double height) const {
    double depth = std::max(1e-6 * m_scene_size, glm::dot(light - m_camera.position, m_camera.forward));
    double world_per_pixel = 2.0 * depth * std::tan(0.5 * m_camera.yfov) / std::max(1.0, height);
    return light + (dx * m_camera.right() - dy * m_camera.up) * world_per_pixel;
}

glm::dvec3 CameraControl::push_light(const glm::dvec3& light, double steps) const {
    return light + m_camera.forward * (0.05 * m_scene_size * steps);
}

glm::dvec3 CameraControl::nudge_light(const glm::dvec3& light, int axis, double sign) const {
    glm::dvec3 dir = axis == 0 ? m_camera.right() : axis == 1 ? m_camera.up : m_camera.forward;
    return light + dir * (0.02 * m_scene_size * sign);
}

glm::dvec3 CameraControl::turn_light(const glm::dvec3& direction, double dx, double dy, double height) const {
    // The drag as a tangent of the unit sphere at ω_L = −direction, turned by its length (π per viewport height):
    // ω_L' = cos|t| ω_L + sin|t| t/|t|, a rotation about ω_L × t that moves ω_L towards the drag.
    const double k = 3.14159265358979 / std::max(1.0, height);
    const glm::dvec3 w = -glm::normalize(direction);
    glm::dvec3 t = (dx * m_camera.right() - dy * m_camera.up) * k;
    t -= glm::dot(t, w) * w;
    const double a = glm::length(t);
    if (!(a > 0)) return direction;
    return -glm::normalize(std::cos(a) * w + std::sin(a) * (t / a));
}

glm::dvec3 CameraControl::light_marker(const glm::dvec3& direction) const {
    return m_focal - 0.2 * glm::length(m_camera.position - m_focal) * glm::normalize(direction);
}

bool CameraControl::project(const glm::dvec3& p, int width, int height, glm::dvec2& pixel) const {
    glm::dvec3 d = p - m_camera.position;
    double z = glm::dot(d, m_camera.forward);
    if (z <= 0) return false;
    double t = std::tan(0.5 * m_camera.yfov), aspect = double(width) / height;
    double x = glm::dot(d, m_camera.right()) / (z * t * aspect), y = glm::dot(d, m_camera.up) / (z * t);
    pixel = {(x + 1) * 0.5 * width, (1 - y) * 0.5 * height};
    return true;
}

}  // namespace snell::app
