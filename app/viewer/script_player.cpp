// Plays a --script in the frame loop (script_player.h).
#include "app/viewer/script_player.h"

#include "app/viewer/viewer_input.h"
#include "core/error.h"
#include "scene/scene_edit.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <cstdio>

namespace snell::app {

namespace {

/// Applies one script command; returns the number of frames to run before the next one ("spp N" instead sets the
/// sample count the shown accumulation must reach first).
int apply_script(const ScriptCommand& c, ViewerState& s, GLFWwindow* window, std::string& screenshot_out,
                 uint32_t& spp_out) {
    auto num = [&](size_t i) { return script_number(c, i); };
    const std::string& n = c.name;
    if (n == "frames") return int(num(0));
    if (n == "spp") spp_out = uint32_t(num(0));
    else if (n == "orbit") s.control->orbit(num(0), num(1), s.fb_height), s.scene_dirty = true;
    else if (n == "pan") s.control->pan(num(0), num(1), s.fb_height), s.scene_dirty = true;
    else if (n == "zoom") s.control->zoom(num(0)), s.scene_dirty = true;
    else if (n == "reset") s.control->reset(), s.scene_dirty = true;
    else if (n == "light") set_light_position(s.scene, 0, {num(0), num(1), num(2)}), s.scene_dirty = true;
    else if (n == "light-drag") drag_light(s, num(0), num(1));  // Ctrl-drag: moves, or turns a directional light
    else if (n == "light-push") push_light(s, num(0));
    else if (n == "method") s.method = parse_method(c.args[0]), s.method_dirty = true;
    else if (n == "compare") {
        if (c.args[0] == "off") s.compare = Compare::off, s.show_naive = false;
        else if (c.args[0] == "split") s.compare = Compare::split;
        else if (c.args[0] == "toggle") s.compare = Compare::toggle, s.show_naive = !s.show_naive;
        else fail("script", "line " + std::to_string(c.line), "compare takes off, split or toggle");
    } else if (n == "exposure") s.exposure = float(num(0));
    else if (n == "tonemap") s.mapper = parse_tone_mapper(c.args[0]);
    else if (n == "resize") glfwSetWindowSize(window, int(num(0)), int(num(1)));
    else if (n == "minimize") glfwIconifyWindow(window);
    else if (n == "restore") glfwRestoreWindow(window);
    else if (n == "overlay") s.overlay = c.args[0] == "on";
    else if (n == "screenshot") screenshot_out = c.args[0];
    return 0;
}

}  // namespace

ScriptPlayer::ScriptPlayer(const std::string& path)
    : m_script(path.empty() ? std::vector<ScriptCommand>{} : parse_script(path)) {}

void ScriptPlayer::step(ViewerState& s, GLFWwindow* window, const ScreenImages& images) {
    // Scripted input: each command applies before the next frame; "frames N" waits N frames, "spp N" waits until
    // every image on screen has N samples per pixel, and a screenshot waits for at least one in each (on a loaded
    // machine a frame's budget may cover only part of the image, and an empty accumulation is no picture).
    if (m_wait > 0) --m_wait;
    else if (m_wait_spp > 0 && images.samples_on_screen() < m_wait_spp) {
    } else if (m_screenshot.empty()) {
        if (m_wait_spp > 0)
            std::fprintf(stderr, "snell view: script line %d: spp %u reached (%s)\n", m_wait_line, m_wait_spp,
                         images.describe_on_screen().c_str());
        m_wait_spp = 0;
        while (m_pos < m_script.size() && m_wait == 0 && m_wait_spp == 0) {
            m_wait_line = m_script[m_pos].line;
            m_wait = apply_script(m_script[m_pos++], s, window, m_screenshot, m_wait_spp);
            if (!m_screenshot.empty()) break;
        }
    }
}

bool ScriptPlayer::done() const {
    return m_pos >= m_script.size() && m_wait == 0 && m_wait_spp == 0 && m_screenshot.empty();
}

}  // namespace snell::app
