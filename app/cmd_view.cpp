// `snell view SCENE`: the interactive viewer, and its scripted, screenshot-taking mode for tests under Xvfb.
#include "app/cli.h"
#include "app/commands.h"
#include "app/render_options.h"
#include "app/viewer/viewer.h"
#include "core/error.h"
#include "cpu/volume_choice.h"
#include "scene/gltf_loader.h"

#include <cstdio>
#include <filesystem>

namespace snell::app {

int run_view(int argc, char** argv, int first) {
    std::vector<OptionSpec> o = {
        {"--size", "WxH",
         "window size (default 512 wide, height from the camera's aspect); the render follows the window"},
        {"--device", "NAME|INDEX", "Vulkan device (default: a real GPU when present, else lavapipe)"},
        {"--frames", "N",
         "stop after N frames, script or not (default: run until the window closes or the script ends)"},
        {"--script", "FILE",
         "scripted input: frames, spp, orbit, pan, zoom, light, light-drag, method, compare, screenshot ...; the viewer stops at its end"},
        {"--screenshot", "FILE", "when the viewer stops, write what it shows (.png) or the accumulated mean (.exr)"},
        {"--screenshot-template", "T",
         "F12 file names without extension (default snell-{scene}-{spp}spp-{n}; also {method})"},
        {"--no-overlay", "", "start with the overlay hidden (H toggles it)"},
        {"--exposure", "EV", "display exposure in stops (default 0)"},
        {"--tonemap", "NAME", "pbr-neutral (default) | aces | linear"},
        {"--frame-budget", "MS", "target milliseconds per frame; rendering work adapts to it (default 83)"},
        {"--check-display", "", "exit 0 when a display is available, 1 otherwise (for scripts)"},
    };
    for (const OptionSpec& s : render_option_specs())
        if (s.name != "--size" && s.name != "--time-limit" && s.name != "--spp" && s.name != "--threads" &&
            s.name.rfind("--no-", 0) != 0 && s.name != "--oracle")
            o.push_back(s);
    o.push_back(default_light_option());
    Command cmd(
        "view", "SCENE [options]",
        "Opens SCENE in a window and refines it progressively on the GPU (or lavapipe). Left-drag orbits around\n"
        "the focal point, middle or Shift-drag pans, the wheel zooms, Enter resets the view. The light moves:\n"
        "Ctrl-drag in the view plane, Ctrl-wheel along the view axis, arrows and Page Up/Down nudge it. Any\n"
        "change restarts the accumulation. N toggles the naive image (shadow rays ignore refraction), C splits\n"
        "walter | naive, H hides the overlay, F12 saves a PNG of the view and an EXR of the accumulation.\n"
        "Without a display it exits with an error: use `snell render` for headless images.",
        o, {"SCENE"}, 0, 1);
    if (!cmd.parse(argc, argv, first)) return k_exit_ok;
    if (cmd.has("--check-display")) return display_available() ? k_exit_ok : k_exit_failure;
    if (cmd.positionals().empty()) throw UsageError("'snell view' expects SCENE");
    ViewerOptions v;
    v.scene_path = cmd.positionals()[0];
    v.frames = int(cmd.get_int("--frames", -1, 0, 1 << 30));
    v.script = cmd.get("--script");
    v.screenshot = cmd.get("--screenshot");
    if (!v.screenshot.empty()) (void)image_format_from_path(v.screenshot);
    if (!v.script.empty() && !std::filesystem::exists(v.script))
        throw UsageError("--script: no file '" + v.script + "'");
    v.screenshot_template = cmd.get("--screenshot-template", v.screenshot_template);
    v.overlay = !cmd.has("--no-overlay");
    v.exposure = float(cmd.get_double("--exposure", 0.0, -40, 40));
    v.tone_mapper = parse_tone_mapper(cmd.get_choice("--tonemap", "pbr-neutral", {"pbr-neutral", "aces", "linear"}));
    v.frame_budget = cmd.get_double("--frame-budget", 83.0, 5.0, 10000.0) / 1000.0;
    v.context.device = cmd.get("--device");
    Scene scene = load_scene(v.scene_path, LoadLimits{}, parse_load_options(cmd));
    v.settings = parse_render_settings(cmd, scene);
    if (cmd.has("--size")) {
        auto [w, h] = parse_size("--size", cmd.get("--size"), 8192);
        v.settings.width = w, v.settings.height = h;
    }
    // Chosen once for the view it opens with; moving the light or the camera keeps the choice.
    v.settings = cpu::resolve_volume_estimator(scene, v.settings);
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "snell view: warning: %s\n", w.c_str());
    return run_viewer(v, std::move(scene));
}

}  // namespace snell::app
