// `snell view`: the interactive viewer (window, progressive refinement, movable light, overlay, walter/naive
// comparison), and its headless-testable mode (--frames, --script, --screenshot) under Xvfb.
#pragma once

#include "core/image.h"
#include "gpu/vk_context.h"
#include "scene/scene.h"
#include "settings/render_settings.h"

#include <string>

namespace snell::app {

struct ViewerOptions {
    std::string scene_path;
    RenderSettings settings;  ///< method, seed, volume samples ... (width/height: the window)
    gpu::ContextOptions context;
    int frames = -1;         ///< stop after this many frames (-1: until the window closes)
    std::string script;      ///< scripted input (script.h)
    std::string screenshot;  ///< written when the viewer stops (.png shown image, .exr mean)
    std::string screenshot_template = "snell-{scene}-{spp}spp-{n}";  ///< F12 names: {scene} {spp} {n} {method}
    bool overlay = true;
    ToneMapper tone_mapper = ToneMapper::pbr_neutral;
    float exposure = 0.0f;
    double frame_budget = 1.0 / 12.0;  ///< target seconds per frame (rendering work adapts to it)
};

/// Opens the window and runs until it closes or `frames` frames were shown. Returns the exit code. Throws
/// snell::Error when there is no display (the message points to `snell render`).
int run_viewer(const ViewerOptions& options, Scene scene);

/// True when GLFW can open a display here (X11 via $DISPLAY).
bool display_available();

}  // namespace snell::app
