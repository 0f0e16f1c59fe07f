// The viewer's frame loop: input (mouse, keys, script) edits the camera, the light and the parameters, any edit
// restarts the accumulation at once, the renderer works for what the frame budget leaves, and the tone-mapped
// accumulation plus the ImGui overlay are presented. Every image on screen (walter, or walter | naive in a split)
// is shown only through rows it has rendered (display_rows.h), and a script's waits ("spp N", a screenshot) wait
// for every image on screen. The parts: viewer_input (camera and light control), script_player, screen_images
// (the renderers on screen), presenter (the present pass) and overlay (Dear ImGui).
#include "app/viewer/viewer.h"

#include "app/viewer/overlay.h"
#include "app/viewer/overlay_text.h"
#include "app/viewer/presenter.h"
#include "app/viewer/screen_images.h"
#include "app/viewer/script_player.h"
#include "app/viewer/viewer_input.h"
#include "app/viewer/viewer_state.h"
#include "app/viewer/vulkan_window.h"
#include "core/error.h"
#include "gpu/gpu_renderer.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace snell::app {

namespace {

using clock_type = std::chrono::steady_clock;

std::string expand_template(const std::string& t, const ViewerState& s, uint32_t spp, const std::string& scene_name) {
    std::string out = t;
    auto replace = [&](const std::string& key, const std::string& value) {
        for (size_t p; (p = out.find(key)) != std::string::npos;) out.replace(p, key.size(), value);
    };
    replace("{scene}", scene_name);
    replace("{spp}", std::to_string(spp));
    replace("{n}", std::to_string(s.screenshots));
    replace("{method}", method_name(s.method));
    return out;
}

/// Frame counts and times of the session (the exit line) and of the last frame (the frame budget, the overlay).
struct FrameTimes {
    int frames = 0;
    double frame_ms = 0, work_ms = 0, samples_per_second = 0;
    double acquire_seconds = 0, work_seconds = 0;  // totals for the exit line: waiting for the swapchain, rendering
    clock_type::time_point last_frame = clock_type::now();
    const clock_type::time_point loop_start = last_frame;
};

/// PNG: exactly the displayed image (without the overlay); EXR: the accumulated mean with its spp.
void write_screenshot(const std::string& path, const Presenter& presenter, ScreenImages& images, const ViewerState& s,
                      const ViewerOptions& options) {
    if (image_format_from_path(path) == ImageFormat::png) {
        presenter.write_png(path);
    } else {
        gpu::GpuRenderer& shown = images.left();
        Image mean = shown.read_mean();
        mean.metadata["snell.scene"] = options.scene_path;
        mean.metadata["snell.spp"] = std::to_string(shown.samples());
        mean.metadata["snell.method"] = (&shown == images.naive()) ? "naive" : method_name(s.method);
        mean.metadata["snell.backend"] = "vulkan";
        mean.metadata["snell.device"] = shown.device_name();
        mean.metadata["snell.seed"] = std::to_string(options.settings.seed);
        // The lights as the overlay describes them (kind, direction): the viewer's light edits, for scripts and tests.
        std::string lights;
        for (const std::string& line : light_overlay_lines(s.scene)) lights += (lights.empty() ? "" : "; ") + line;
        mean.metadata["snell.lights"] = lights;
        write_image(path, mean);
    }
    std::fprintf(stderr, "snell view: wrote %s\n", path.c_str());
}

/// Renders for what the frame budget leaves after presenting (measured last frame), at least one dispatch, and
/// uploads the rows each image on screen shows.
void render_frame(const ViewerOptions& options, ScreenImages& images, Presenter& presenter, VkExtent2D ext,
                  FrameTimes& t) {
    auto work_start = clock_type::now();
    double budget = std::max(0.005, options.frame_budget - std::max(0.0, t.frame_ms - t.work_ms) / 1000.0);
    uint32_t before = images.main().samples();
    images.work_for(budget);
    presenter.upload_rows(images.left(), images.right());
    t.work_ms = std::chrono::duration<double, std::milli>(clock_type::now() - work_start).count();
    t.work_seconds += t.work_ms / 1000.0;
    if (t.work_ms > 0)
        t.samples_per_second = double(images.main().samples() - before) * ext.width * ext.height / (t.work_ms / 1000.0);
}

/// One line for scripts and benchmarks: frame rate over the whole session and what the accumulation reached.
void print_session(const FrameTimes& t, const ScreenImages& images, VkExtent2D ext) {
    const int frames = t.frames;
    double seconds = std::chrono::duration<double>(clock_type::now() - t.loop_start).count();
    double per = frames > 0 ? 1000.0 / frames : 0.0;
    std::fprintf(stderr,
                 "snell view: %d frames in %.2f s (%.1f fps), %u spp at %ux%u; per frame %.1f ms rendering, "
                 "%.1f ms waiting for the swapchain, %.1f ms the rest\n",
                 frames, seconds, seconds > 0 ? frames / seconds : 0.0, images.main().samples(), ext.width, ext.height,
                 t.work_seconds * per, t.acquire_seconds * per, (seconds - t.work_seconds - t.acquire_seconds) * per);
}

}  // namespace

bool display_available() {
    const char* d = std::getenv("DISPLAY");
    const char* wl = std::getenv("WAYLAND_DISPLAY");
    return (d && *d) || (wl && *wl);
}

int run_viewer(const ViewerOptions& options, Scene scene_in) {
    if (!display_available()) throw Error("no display ($DISPLAY is not set): use `snell render` for headless images");
    if (!glfwInit()) throw Error("cannot open the display (GLFW init failed): use `snell render` for headless images");
    struct GlfwGuard {
        ~GlfwGuard() { glfwTerminate(); }
    } glfw_guard;
    if (!glfwVulkanSupported()) throw Error("GLFW finds no Vulkan loader: use `snell render --backend cpu`");

    ViewerState s;
    s.scene = std::move(scene_in);
    s.method = options.settings.method;
    s.overlay = options.overlay;
    s.mapper = options.tone_mapper;
    s.exposure = options.exposure;
    ScriptPlayer script(options.script);

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    GLFWwindow* window = glfwCreateWindow(options.settings.width, options.settings.height,
                                          ("snell - " + options.scene_path).c_str(), nullptr, nullptr);
    if (!window) throw Error("cannot create a window (use `snell render` for headless images)");
    struct WindowGuard {
        GLFWwindow* w;
        ~WindowGuard() { glfwDestroyWindow(w); }
    } window_guard{window};
    glfwGetFramebufferSize(window, &s.fb_width, &s.fb_height);

    gpu::ContextOptions co = options.context;
    for (const char* e : VulkanWindow::instance_extensions()) co.instance_extensions.push_back(e);
    co.device_extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    gpu::Context ctx(co);
    VulkanWindow vw(ctx, window);

    s.control = make_camera_control(s.scene);

    RenderSettings rs = options.settings;
    rs.width = std::max(1, s.fb_width), rs.height = std::max(1, s.fb_height);
    ScreenImages images(ctx, s, rs);
    Presenter presenter(ctx, vw);
    Overlay overlay(ctx, vw, window);
    install_input(window, &s);

    const std::string scene_name = std::filesystem::path(options.scene_path).stem().string();
    FrameTimes t;
    while (!glfwWindowShouldClose(window)) {
        if (vw.minimized()) glfwWaitEventsTimeout(0.05);
        else glfwPollEvents();
        script.step(s, window, images);

        // Resize: new swapchain and accumulation buffers.
        if (!vw.minimized() &&
            (uint32_t(s.fb_width) != vw.extent().width || uint32_t(s.fb_height) != vw.extent().height))
            vw.invalidate();
        images.apply_edits(s);

        VkCommandBuffer cb;
        uint32_t image = 0;
        auto acquire_start = clock_type::now();
        const bool acquired = vw.begin_frame(cb, image);
        t.acquire_seconds += std::chrono::duration<double>(clock_type::now() - acquire_start).count();
        if (!acquired) {
            if (!vw.minimized()) continue;
            // Minimised: keep refining quietly every image that is shown, so the picture is better when it comes back
            // (and a script waiting for samples of each goes on).
            images.work_minimized();
            continue;
        }
        VkExtent2D ext = vw.extent();
        images.resize(int(ext.width), int(ext.height));
        presenter.ensure_pixels();
        render_frame(options, images, presenter, ext, t);
        // Tone-map into the pixel buffer, copy to the swapchain image, draw the overlay.
        gpu::GpuRenderer& a = images.left();
        presenter.prepare(a, images.right(), images.split(), s);
        overlay.build(s, scene_name, a, images.main().device_name(), t.frame_ms, t.samples_per_second);
        presenter.record(cb);
        vw.end_frame(cb, image, presenter.pixels(), [](VkCommandBuffer c) { Overlay::record(c); });
        ++t.frames;

        auto now = clock_type::now();
        t.frame_ms = std::chrono::duration<double, std::milli>(now - t.last_frame).count();
        t.last_frame = now;

        const bool script_shot_ready =
            !script.screenshot().empty() && !s.scene_dirty && !s.method_dirty && images.samples_on_screen() > 0;
        if (s.screenshot_requested || script_shot_ready) {
            vkDeviceWaitIdle(ctx.device());
            std::string path = script.screenshot().empty()
                                   ? expand_template(options.screenshot_template, s, a.samples(), scene_name) + ".png"
                                   : script.screenshot();
            write_screenshot(path, presenter, images, s, options);
            if (script.screenshot().empty())
                write_screenshot(expand_template(options.screenshot_template, s, a.samples(), scene_name) + ".exr",
                                 presenter, images, s, options);
            ++s.screenshots;
            s.screenshot_requested = false;
            script.screenshot_taken();
        }
        // --frames N stops the viewer after N frames, script or not; a script that has run to its end (waits and
        // screenshot included) stops it too.
        if (options.frames >= 0 && t.frames >= options.frames) {
            if (!script.done())
                std::fprintf(
                    stderr, "snell view: stopped after %d frames (--frames) before the script's end (at its line %d)\n",
                    t.frames, script.line());
            break;
        }
        if (!options.script.empty() && script.done()) break;
    }
    vkDeviceWaitIdle(ctx.device());
    print_session(t, images, vw.extent());
    if (!options.screenshot.empty()) write_screenshot(options.screenshot, presenter, images, s, options);
    if (ctx.validation_enabled() && ctx.validation_message_count()) {
        for (const std::string& m : ctx.validation_messages())
            std::fprintf(stderr, "snell view: validation: %s\n", m.c_str());
        return 1;
    }
    install_input(window, nullptr);
    return 0;
}

}  // namespace snell::app
