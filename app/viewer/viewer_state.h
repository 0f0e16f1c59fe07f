// The viewer's state, shared by its parts: what a frame reads and what the input, the script and the overlay edit.
#pragma once

#include "app/viewer/camera_control.h"
#include "core/image.h"
#include "scene/scene.h"
#include "settings/render_settings.h"

#include <memory>

namespace snell::app {

/// How the naive image is shown beside walter's: not at all, side by side, or instead of it (key N).
enum class Compare { off, split, toggle };

/// Everything a frame reads and the input edits.
struct ViewerState {
    Scene scene;
    std::unique_ptr<CameraControl> control;
    Method method = Method::walter;
    Compare compare = Compare::off;
    bool show_naive = false;  ///< toggle mode: showing the naive image
    bool overlay = true;
    ToneMapper mapper = ToneMapper::pbr_neutral;
    float exposure = 0.0f;
    bool scene_dirty = false;  ///< camera, light or medium changed: restart the accumulation
    bool method_dirty = false;
    bool screenshot_requested = false;
    int screenshots = 0;
    // mouse
    bool left = false, middle = false;
    double last_x = 0, last_y = 0;
    int fb_width = 0, fb_height = 0;
};

}  // namespace snell::app
