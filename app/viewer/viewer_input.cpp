// Camera and light control from the window (viewer_input.h): GLFW's mouse, scroll, key and framebuffer-size
// callbacks, each offered to Dear ImGui first. Ctrl-drag moves light 0, or turns it when it is directional.
#include "app/viewer/viewer_input.h"

#include "scene/scene_edit.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <algorithm>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

namespace snell::app {

namespace {

ViewerState* g_state = nullptr;  // GLFW callbacks reach the state through here (one viewer per process)

bool imgui_wants_mouse() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse; }
bool imgui_wants_keyboard() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard; }

}  // namespace

void move_light(ViewerState& s, const glm::dvec3& p) {
    if (s.scene.lights.empty() || s.scene.lights[0].at_infinity()) return;  // a light at infinity has no position
    // Positions inside a medium are refused (the method needs the light outside): the light stops at the edge.
    if (light_position_valid(s.scene, 0, p)) {
        s.scene.lights[0].position = p;
        s.scene_dirty = true;
    }
}

void drag_light(ViewerState& s, double dx, double dy) {
    if (s.scene.lights.empty()) return;
    Light& l = s.scene.lights[0];
    if (l.at_infinity()) {
        // A light at infinity has no position to move: the drag turns its direction (its marker follows the cursor).
        l.direction = s.control->turn_light(l.direction, dx, dy, s.fb_height);
        s.scene_dirty = true;
        return;
    }
    move_light(s, s.control->drag_light(l.position, dx, dy, s.fb_height));
}

void push_light(ViewerState& s, double steps) {
    if (!s.scene.lights.empty()) move_light(s, s.control->push_light(s.scene.lights[0].position, steps));
}

namespace {

/// Arrows and Page Up/Down: a 2%-of-the-scene step along the camera's axes; a directional light turns by 2° instead
/// (arrows only: along the view axis it has nothing to move).
void nudge_light(ViewerState& s, int axis, double sign) {
    if (s.scene.lights.empty()) return;
    if (!s.scene.lights[0].at_infinity()) {
        move_light(s, s.control->nudge_light(s.scene.lights[0].position, axis, sign));
        return;
    }
    const double step = std::max(1, s.fb_height) / 90.0;  // 2° at turn_light's 180° per viewport height
    if (axis == 0) drag_light(s, sign * step, 0);
    if (axis == 1) drag_light(s, 0, -sign * step);
}

void on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
    ViewerState& s = *g_state;
    if (imgui_wants_mouse() && action == GLFW_PRESS) return;
    glfwGetCursorPos(w, &s.last_x, &s.last_y);
    if (button == GLFW_MOUSE_BUTTON_LEFT) s.left = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE) s.middle = action == GLFW_PRESS;
}

void on_cursor(GLFWwindow* w, double x, double y) {
    ViewerState& s = *g_state;
    double dx = x - s.last_x, dy = y - s.last_y;
    s.last_x = x, s.last_y = y;
    if (!s.left && !s.middle) return;
    bool ctrl =
        glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    if (ctrl && s.left && !s.scene.lights.empty()) {
        drag_light(s, dx, dy);
    } else if (s.middle || (s.left && shift)) {
        s.control->pan(dx, dy, s.fb_height);
        s.scene_dirty = true;
    } else if (s.left) {
        s.control->orbit(dx, dy, s.fb_height);
        s.scene_dirty = true;
    }
}

void on_scroll(GLFWwindow* w, double xoff, double yoff) {
    ImGui_ImplGlfw_ScrollCallback(w, xoff, yoff);
    ViewerState& s = *g_state;
    if (imgui_wants_mouse()) return;
    bool ctrl =
        glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    if (ctrl && !s.scene.lights.empty()) push_light(s, yoff);
    else {
        s.control->zoom(yoff);
        s.scene_dirty = true;
    }
}

void on_key(GLFWwindow* w, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
    ViewerState& s = *g_state;
    if (action == GLFW_RELEASE || imgui_wants_keyboard()) return;
    switch (key) {
    case GLFW_KEY_ENTER:
        s.control->reset();
        s.scene_dirty = true;
        break;
    case GLFW_KEY_F12: s.screenshot_requested = true; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, 1); break;
    case GLFW_KEY_H: s.overlay = !s.overlay; break;
    case GLFW_KEY_N:
        if (s.compare == Compare::off) s.compare = Compare::toggle;
        s.show_naive = !s.show_naive;
        break;
    case GLFW_KEY_C: s.compare = s.compare == Compare::split ? Compare::off : Compare::split; break;
    // Light nudges: arrows in the view plane, Page Up/Down along the view axis.
    case GLFW_KEY_LEFT: nudge_light(s, 0, -1); break;
    case GLFW_KEY_RIGHT: nudge_light(s, 0, 1); break;
    case GLFW_KEY_UP: nudge_light(s, 1, 1); break;
    case GLFW_KEY_DOWN: nudge_light(s, 1, -1); break;
    case GLFW_KEY_PAGE_UP: nudge_light(s, 2, 1); break;
    case GLFW_KEY_PAGE_DOWN: nudge_light(s, 2, -1); break;
    default: break;
    }
}

void on_framebuffer_size(GLFWwindow*, int w, int h) { g_state->fb_width = w, g_state->fb_height = h; }

}  // namespace

std::unique_ptr<CameraControl> make_camera_control(const Scene& scene) {
    // Focal point: the point of the view axis nearest the scene's centre.
    Bounds3 b = triangle_bounds(scene, 0, uint32_t(scene.triangles.size()));
    glm::dvec3 centre = b.empty() ? scene.camera.position + scene.camera.forward : b.center();
    const Camera& cam0 = scene.camera;
    glm::dvec3 focal = cam0.position + cam0.forward * std::max(1e-3, glm::dot(centre - cam0.position, cam0.forward));
    return std::make_unique<CameraControl>(cam0, focal, cam0.up, std::max(b.diagonal(), 1e-3));
}

void install_input(GLFWwindow* window, ViewerState* s) {
    g_state = s;
    if (!s) return;
    glfwSetMouseButtonCallback(window, on_mouse_button);
    glfwSetCursorPosCallback(window, on_cursor);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
    glfwSetCharCallback(window, ImGui_ImplGlfw_CharCallback);
    glfwSetFramebufferSizeCallback(window, on_framebuffer_size);
}

}  // namespace snell::app
