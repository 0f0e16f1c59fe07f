// Plays a --script (script.h) in the frame loop: each command applies before the next frame; "frames N" waits N
// frames, "spp N" until every image on screen has N samples per pixel, and a screenshot for at least one in each.
#pragma once

#include "app/viewer/screen_images.h"
#include "app/viewer/script.h"
#include "app/viewer/viewer_state.h"

#include <cstdint>
#include <string>
#include <vector>

struct GLFWwindow;

namespace snell::app {

class ScriptPlayer {
public:
    /// The script file at `path` (empty: no script, which is done from the start).
    explicit ScriptPlayer(const std::string& path);

    /// Called once per frame before its edits: counts a wait down, or applies the commands up to the next wait.
    void step(ViewerState& s, GLFWwindow* window, const ScreenImages& images);
    /// The screenshot the script waits to take (empty: none).
    const std::string& screenshot() const { return m_screenshot; }
    void screenshot_taken() { m_screenshot.clear(); }
    /// The script has run to its end, waits and screenshot included.
    bool done() const;
    /// The script line of the last command applied.
    int line() const { return m_wait_line; }

private:
    std::vector<ScriptCommand> m_script;
    size_t m_pos = 0;
    int m_wait = 0;
    uint32_t m_wait_spp = 0;  // "spp N": every image on screen must reach N samples before the script goes on
    int m_wait_line = 0;      // the script line of that "spp N"
    std::string m_screenshot;
};

}  // namespace snell::app
