// Camera and light control from the window: mouse and keys drive the CameraControl and move the light (refused
// inside a medium; a directional light turns instead), with f3d's conventions (camera_control.h); the viewer's
// other keys (H, N, C, F12, Esc).
#pragma once

#include "app/viewer/viewer_state.h"

#include <glm/glm.hpp>
#include <memory>

struct GLFWwindow;

namespace snell::app {

/// The camera control for the scene's camera, orbiting the point of its view axis nearest the scene's centre.
std::unique_ptr<CameraControl> make_camera_control(const Scene& scene);

/// Moves light 0 to `p`, unless `p` is inside a medium (the method needs the light outside): there it stops. A
/// directional light has no position: nothing moves.
void move_light(ViewerState& s, const glm::dvec3& p);

/// Ctrl-drag (and the script's light-drag) by (dx, dy) pixels: light 0 moves in the view plane, or, when it is
/// directional, turns (CameraControl::turn_light).
void drag_light(ViewerState& s, double dx, double dy);

/// Ctrl-wheel (and light-push): light 0 moves along the view axis by `steps` (nothing for a directional light).
void push_light(ViewerState& s, double steps);

/// Routes the window's mouse, key and framebuffer-size events to `s` (Dear ImGui sees each first and may take
/// it); one viewer per process. null: events reach no state any more.
void install_input(GLFWwindow* window, ViewerState* s);

}  // namespace snell::app
