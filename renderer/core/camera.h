// The pinhole camera and its film convention: pixel (i, j), j counted from the top row, covers
// film [i, i+1)/W × [j, j+1)/H; rays leave the camera position through uniform points of the pixel.
#pragma once

#include <cmath>
#include <glm/glm.hpp>

namespace snell {

/// A pinhole camera in world space. `forward`, `up` are unit and orthogonal; right = forward × up.
struct Camera {
    glm::dvec3 position{0, 0, 5};
    glm::dvec3 forward{0, 0, -1};
    glm::dvec3 up{0, 1, 0};
    double yfov = 0.8;    ///< vertical field of view, radians
    double aspect = 1.0;  ///< width / height of the film as stored in the scene (renders use W/H)
    double znear = 1e-3;  ///< near plane distance along the ray (scene units)

    glm::dvec3 right() const { return glm::normalize(glm::cross(forward, up)); }

    /// Unit propagation direction of the ray through film point (fx, fy) in [0,1)², fy from the top, for an
    /// image of aspect `image_aspect` = W/H.
    glm::dvec3 ray_direction(double fx, double fy, double image_aspect) const {
        double t = std::tan(0.5 * yfov);
        double x = (2.0 * fx - 1.0) * t * image_aspect;
        double y = (1.0 - 2.0 * fy) * t;
        return glm::normalize(forward + x * right() + y * up);
    }
};

}  // namespace snell
