// The viewer's frame loop: input (mouse, keys, script) edits the camera, the light and the parameters, any edit
// restarts the accumulation at once, the renderer works for what the frame budget leaves, and the tone-mapped
// accumulation plus the ImGui overlay are presented. Every image on screen (walter, or walter | naive in a split)
// is shown only through rows it has rendered (display_rows.h), and a script's waits ("spp N", a screenshot) wait
// for every image on screen.
#include "app/viewer/viewer.h"

#include "app/viewer/camera_control.h"
#include "app/viewer/display_rows.h"
#include "app/viewer/overlay_text.h"
#include "app/viewer/script.h"
#include "app/viewer/vulkan_window.h"
#include "core/error.h"
#include "gpu/gpu_renderer.h"
#include "gpu/vk_resources.h"
#include "scene/scene_edit.h"
#include "spirv/present.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace snell::app {

namespace {

using clock_type = std::chrono::steady_clock;

enum class Compare { off, split, toggle };

/// Everything a frame reads and the input edits.
struct State {
    Scene scene;
    std::unique_ptr<CameraControl> control;
    Method method = Method::walter;
    Compare compare = Compare::off;
    bool show_naive = false;        ///< toggle mode: showing the naive image
    bool overlay = true;
    ToneMapper mapper = ToneMapper::pbr_neutral;
    float exposure = 0.0f;
    bool scene_dirty = false;       ///< camera, light or medium changed: restart the accumulation
    bool method_dirty = false;
    bool screenshot_requested = false;
    int screenshots = 0;
    // mouse
    bool left = false, middle = false;
    double last_x = 0, last_y = 0;
    int fb_width = 0, fb_height = 0;
};

State* g_state = nullptr;  // GLFW callbacks reach the state through here (one viewer per process)

bool imgui_wants_mouse() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse; }
bool imgui_wants_keyboard() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard; }

void move_light(State& s, const glm::dvec3& p) {
    if (s.scene.lights.empty()) return;
    // Positions inside a medium are refused (the method needs the light outside): the light stops at the edge.
    if (light_position_valid(s.scene, 0, p)) {
        s.scene.lights[0].position = p;
        s.scene_dirty = true;
    }
}

void on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
    State& s = *g_state;
    if (imgui_wants_mouse() && action == GLFW_PRESS) return;
    glfwGetCursorPos(w, &s.last_x, &s.last_y);
    if (button == GLFW_MOUSE_BUTTON_LEFT) s.left = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE) s.middle = action == GLFW_PRESS;
}

void on_cursor(GLFWwindow* w, double x, double y) {
    State& s = *g_state;
    double dx = x - s.last_x, dy = y - s.last_y;
    s.last_x = x, s.last_y = y;
    if (!s.left && !s.middle) return;
    bool ctrl = glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    if (ctrl && s.left && !s.scene.lights.empty()) {
        move_light(s, s.control->drag_light(s.scene.lights[0].position, dx, dy, s.fb_height));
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
    State& s = *g_state;
    if (imgui_wants_mouse()) return;
    bool ctrl = glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    if (ctrl && !s.scene.lights.empty()) move_light(s, s.control->push_light(s.scene.lights[0].position, yoff));
    else {
        s.control->zoom(yoff);
        s.scene_dirty = true;
    }
}

void on_key(GLFWwindow* w, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
    State& s = *g_state;
    if (action == GLFW_RELEASE || imgui_wants_keyboard()) return;
    switch (key) {
    case GLFW_KEY_ENTER: s.control->reset(); s.scene_dirty = true; break;
    case GLFW_KEY_F12: s.screenshot_requested = true; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(w, 1); break;
    case GLFW_KEY_H: s.overlay = !s.overlay; break;
    case GLFW_KEY_N:
        if (s.compare == Compare::off) s.compare = Compare::toggle;
        s.show_naive = !s.show_naive;
        break;
    case GLFW_KEY_C: s.compare = s.compare == Compare::split ? Compare::off : Compare::split; break;
    // Light nudges: arrows in the view plane, Page Up/Down along the view axis.
    case GLFW_KEY_LEFT: if (!s.scene.lights.empty()) move_light(s, s.control->nudge_light(s.scene.lights[0].position, 0, -1)); break;
    case GLFW_KEY_RIGHT: if (!s.scene.lights.empty()) move_light(s, s.control->nudge_light(s.scene.lights[0].position, 0, 1)); break;
    case GLFW_KEY_UP: if (!s.scene.lights.empty()) move_light(s, s.control->nudge_light(s.scene.lights[0].position, 1, 1)); break;
    case GLFW_KEY_DOWN: if (!s.scene.lights.empty()) move_light(s, s.control->nudge_light(s.scene.lights[0].position, 1, -1)); break;
    case GLFW_KEY_PAGE_UP: if (!s.scene.lights.empty()) move_light(s, s.control->nudge_light(s.scene.lights[0].position, 2, 1)); break;
    case GLFW_KEY_PAGE_DOWN: if (!s.scene.lights.empty()) move_light(s, s.control->nudge_light(s.scene.lights[0].position, 2, -1)); break;
    default: break;
    }
}

void on_framebuffer_size(GLFWwindow*, int w, int h) {
    g_state->fb_width = w, g_state->fb_height = h;
}

void check_imgui(VkResult r) { gpu::vk_check(r, "Dear ImGui Vulkan backend"); }

std::string expand_template(const std::string& t, const State& s, uint32_t spp, const std::string& scene_name) {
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

/// Applies one script command; returns the number of frames to run before the next one ("spp N" instead sets the
/// sample count the shown accumulation must reach first).
int apply_script(const ScriptCommand& c, State& s, GLFWwindow* window, std::string& screenshot_out, uint32_t& spp_out) {
    auto num = [&](size_t i) { return script_number(c, i); };
    const std::string& n = c.name;
    if (n == "frames") return int(num(0));
    if (n == "spp") spp_out = uint32_t(num(0));
    else if (n == "orbit") s.control->orbit(num(0), num(1), s.fb_height), s.scene_dirty = true;
    else if (n == "pan") s.control->pan(num(0), num(1), s.fb_height), s.scene_dirty = true;
    else if (n == "zoom") s.control->zoom(num(0)), s.scene_dirty = true;
    else if (n == "reset") s.control->reset(), s.scene_dirty = true;
    else if (n == "light") set_light_position(s.scene, 0, {num(0), num(1), num(2)}), s.scene_dirty = true;
    else if (n == "light-drag") move_light(s, s.control->drag_light(s.scene.lights.at(0).position, num(0), num(1), s.fb_height));
    else if (n == "light-push") move_light(s, s.control->push_light(s.scene.lights.at(0).position, num(0)));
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

} // namespace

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

    State s;
    g_state = &s;
    s.scene = std::move(scene_in);
    s.method = options.settings.method;
    s.overlay = options.overlay;
    s.mapper = options.tone_mapper;
    s.exposure = options.exposure;
    std::vector<ScriptCommand> script = options.script.empty() ? std::vector<ScriptCommand>{} : parse_script(options.script);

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

    // Focal point: the point of the view axis nearest the scene's centre.
    Bounds3 b = triangle_bounds(s.scene, 0, uint32_t(s.scene.triangles.size()));
    glm::dvec3 centre = b.empty() ? s.scene.camera.position + s.scene.camera.forward : b.center();
    const Camera& cam0 = s.scene.camera;
    glm::dvec3 focal = cam0.position + cam0.forward * std::max(1e-3, glm::dot(centre - cam0.position, cam0.forward));
    s.control = std::make_unique<CameraControl>(cam0, focal, cam0.up, std::max(b.diagonal(), 1e-3));

    RenderSettings rs = options.settings;
    rs.width = std::max(1, s.fb_width), rs.height = std::max(1, s.fb_height);
    std::unique_ptr<gpu::GpuRenderer> main_renderer = std::make_unique<gpu::GpuRenderer>(ctx, s.scene, rs);
    std::unique_ptr<gpu::GpuRenderer> naive_renderer;  // created when a comparison is first asked for

    gpu::ComputePipeline present(ctx, spirv::present.data, spirv::present.size, 5, 48);
    std::unique_ptr<gpu::Buffer> pixels, rows_a, rows_b;  // rows_*: per screen row, the accumulation row shown
    auto ensure_pixels = [&]() {
        size_t bytes = size_t(vw.extent().width) * vw.extent().height * 4;
        if (!pixels || pixels->size() < bytes) pixels = std::make_unique<gpu::Buffer>(ctx, std::max<size_t>(bytes, 16));
        size_t row_bytes = size_t(vw.extent().height) * 4;
        if (!rows_a || rows_a->size() < row_bytes) {
            rows_a = std::make_unique<gpu::Buffer>(ctx, std::max<size_t>(row_bytes, 16));
            rows_b = std::make_unique<gpu::Buffer>(ctx, std::max<size_t>(row_bytes, 16));
        }
    };

    // Dear ImGui.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, false);
    VkDescriptorPoolSize pool_sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dpi.maxSets = 16;
    dpi.poolSizeCount = 1;
    dpi.pPoolSizes = pool_sizes;
    VkDescriptorPool imgui_pool;
    gpu::vk_check(vkCreateDescriptorPool(ctx.device(), &dpi, nullptr, &imgui_pool), "vkCreateDescriptorPool");
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = ctx.instance();
    ii.PhysicalDevice = ctx.physical();
    ii.Device = ctx.device();
    ii.QueueFamily = ctx.queue_family();
    ii.Queue = ctx.queue();
    ii.DescriptorPool = imgui_pool;
    ii.MinImageCount = 2;
    ii.ImageCount = std::max(2u, vw.image_count());
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = check_imgui;
    ImGui_ImplVulkan_Init(&ii, vw.render_pass());
    ctx.run_commands([](VkCommandBuffer cb) { ImGui_ImplVulkan_CreateFontsTexture(cb); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    struct ImGuiGuard {
        VkDevice d;
        VkDescriptorPool p;
        ~ImGuiGuard() {
            vkDeviceWaitIdle(d);
            ImGui_ImplVulkan_Shutdown();
            ImGui_ImplGlfw_Shutdown();
            ImGui::DestroyContext();
            vkDestroyDescriptorPool(d, p, nullptr);
        }
    } imgui_guard{ctx.device(), imgui_pool};

    glfwSetMouseButtonCallback(window, on_mouse_button);
    glfwSetCursorPosCallback(window, on_cursor);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
    glfwSetCharCallback(window, ImGui_ImplGlfw_CharCallback);
    glfwSetFramebufferSizeCallback(window, on_framebuffer_size);

    const std::string scene_name = std::filesystem::path(options.scene_path).stem().string();
    size_t script_pos = 0;
    int script_wait = 0;
    uint32_t script_wait_spp = 0;  // "spp N": every image on screen must reach N samples before the script goes on
    int script_wait_line = 0;      // the script line of that "spp N"
    int frames = 0;
    double frame_ms = 0, work_ms = 0, samples_per_second = 0;
    double acquire_seconds = 0, work_seconds = 0;  // totals for the exit line: waiting for the swapchain, rendering
    std::string script_screenshot;
    auto last_frame = clock_type::now();
    const auto loop_start = last_frame;

    auto write_screenshot = [&](const std::string& path) {
        // PNG: exactly the displayed image (without the overlay); EXR: the accumulated mean with its spp.
        if (image_format_from_path(path) == ImageFormat::png) {
            std::vector<uint32_t> px(size_t(vw.extent().width) * vw.extent().height);
            pixels->download(px.data(), px.size() * 4);
            std::vector<unsigned char> rgb(3 * px.size());
            for (size_t i = 0; i < px.size(); ++i) {
                uint32_t v = px[i];
                unsigned char c0 = v & 255u, c1 = (v >> 8) & 255u, c2 = (v >> 16) & 255u;
                rgb[3 * i] = vw.bgra() ? c2 : c0, rgb[3 * i + 1] = c1, rgb[3 * i + 2] = vw.bgra() ? c0 : c2;
            }
            write_png8(path, int(vw.extent().width), int(vw.extent().height), rgb);
        } else {
            gpu::GpuRenderer& shown = (s.compare == Compare::toggle && s.show_naive && naive_renderer) ? *naive_renderer : *main_renderer;
            Image mean = shown.read_mean();
            mean.metadata["snell.scene"] = options.scene_path;
            mean.metadata["snell.spp"] = std::to_string(shown.samples());
            mean.metadata["snell.method"] = (&shown == naive_renderer.get()) ? "naive" : method_name(s.method);
            mean.metadata["snell.backend"] = "vulkan";
            mean.metadata["snell.device"] = shown.device_name();
            mean.metadata["snell.seed"] = std::to_string(options.settings.seed);
            write_image(path, mean);
        }
        std::fprintf(stderr, "snell view: wrote %s\n", path.c_str());
    };

    // The images on screen: walter alone, naive alone (toggle) or both (split). A naive image asked for but not
    // created yet (it is made later in the frame) counts as one with no samples.
    auto naive_on_screen = [&]() { return s.compare == Compare::split || (s.compare == Compare::toggle && s.show_naive); };
    auto main_on_screen = [&]() { return !(s.compare == Compare::toggle && s.show_naive); };
    auto samples_on_screen = [&]() {
        uint32_t n = main_on_screen() ? main_renderer->samples() : UINT32_MAX;
        if (naive_on_screen()) n = std::min(n, naive_renderer ? naive_renderer->samples() : 0u);
        return n;
    };
    auto describe_on_screen = [&]() {
        std::string d;
        if (main_on_screen()) d += std::string(method_name(s.method)) + " " + std::to_string(main_renderer->samples()) + " spp";
        if (naive_on_screen())
            d += std::string(d.empty() ? "" : ", ") + "naive " + std::to_string(naive_renderer ? naive_renderer->samples() : 0u) + " spp";
        return d;
    };

    while (!glfwWindowShouldClose(window)) {
        if (vw.minimized()) glfwWaitEventsTimeout(0.05);
        else glfwPollEvents();

        // Scripted input: each command applies before the next frame; "frames N" waits N frames, "spp N" waits until
        // every image on screen has N samples per pixel, and a screenshot waits for at least one in each (on a loaded
        // machine a frame's budget may cover only part of the image, and an empty accumulation is no picture).
        if (script_wait > 0) --script_wait;
        else if (script_wait_spp > 0 && samples_on_screen() < script_wait_spp) {
        } else if (script_screenshot.empty()) {
            if (script_wait_spp > 0)
                std::fprintf(stderr, "snell view: script line %d: spp %u reached (%s)\n", script_wait_line, script_wait_spp,
                             describe_on_screen().c_str());
            script_wait_spp = 0;
            while (script_pos < script.size() && script_wait == 0 && script_wait_spp == 0) {
                script_wait_line = script[script_pos].line;
                script_wait = apply_script(script[script_pos++], s, window, script_screenshot, script_wait_spp);
                if (!script_screenshot.empty()) break;
            }
        }

        // Resize: new swapchain and accumulation buffers.
        if (!vw.minimized() && (uint32_t(s.fb_width) != vw.extent().width || uint32_t(s.fb_height) != vw.extent().height))
            vw.invalidate();
        if (s.method_dirty) {
            main_renderer->set_method(s.method);
            s.method_dirty = false;
        }
        if (s.scene_dirty) {
            s.scene.camera = s.control->camera();
            main_renderer->update_scene(s.scene);
            if (naive_renderer) naive_renderer->update_scene(s.scene);
            s.scene_dirty = false;
        }
        bool want_naive = s.compare == Compare::split || (s.compare == Compare::toggle && s.show_naive);
        if (want_naive && !naive_renderer) {
            RenderSettings nr = rs;
            nr.method = Method::naive;
            nr.width = main_renderer->width(), nr.height = main_renderer->height();
            naive_renderer = std::make_unique<gpu::GpuRenderer>(ctx, s.scene, nr);
        }

        VkCommandBuffer cb;
        uint32_t image = 0;
        auto acquire_start = clock_type::now();
        const bool acquired = vw.begin_frame(cb, image);
        acquire_seconds += std::chrono::duration<double>(clock_type::now() - acquire_start).count();
        if (!acquired) {
            if (!vw.minimized()) continue;
            // Minimised: keep refining quietly every image that is shown, so the picture is better when it comes back
            // (and a script waiting for samples of each goes on).
            if (main_on_screen()) main_renderer->work_for(0.01);
            if (naive_on_screen() && naive_renderer) naive_renderer->work_for(0.01);
            continue;
        }
        VkExtent2D ext = vw.extent();
        if (int(ext.width) != main_renderer->width() || int(ext.height) != main_renderer->height()) {
            main_renderer->resize(int(ext.width), int(ext.height));
            if (naive_renderer) naive_renderer->resize(int(ext.width), int(ext.height));
        }
        ensure_pixels();

        // Work for what the frame budget leaves after presenting (measured last frame); at least one dispatch.
        auto work_start = clock_type::now();
        double budget = std::max(0.005, options.frame_budget - std::max(0.0, frame_ms - work_ms) / 1000.0);
        uint32_t before = main_renderer->samples();
        if (s.compare == Compare::split && naive_renderer) {
            main_renderer->work_for(0.5 * budget);
            naive_renderer->work_for(0.5 * budget);
        } else if (s.compare == Compare::toggle && s.show_naive && naive_renderer) {
            naive_renderer->work_for(budget);
        } else {
            main_renderer->work_for(budget);
        }
        // Tone-map into the pixel buffer, copy to the swapchain image, draw the overlay.
        gpu::GpuRenderer& a = (s.compare == Compare::toggle && s.show_naive && naive_renderer) ? *naive_renderer : *main_renderer;
        gpu::GpuRenderer& bref = (s.compare == Compare::split && naive_renderer) ? *naive_renderer : a;
        // Each image is shown through its finished rows only; one that has none yet (just restarted) works on until
        // it has its first row, which costs at most one row of samples.
        auto row_map = [&](gpu::GpuRenderer& r) {
            std::vector<uint32_t> map = nearest_finished_rows(r.finished_rows(), uint32_t(r.height()));
            while (map.empty()) {
                r.work_for(0.0);
                map = nearest_finished_rows(r.finished_rows(), uint32_t(r.height()));
            }
            return map;
        };
        rows_a->upload(row_map(a));
        rows_b->upload(row_map(bref));
        work_ms = std::chrono::duration<double, std::milli>(clock_type::now() - work_start).count();
        work_seconds += work_ms / 1000.0;
        if (work_ms > 0) samples_per_second = double(main_renderer->samples() - before) * ext.width * ext.height / (work_ms / 1000.0);
        present.bind({&a.mean_buffer(), &bref.mean_buffer(), pixels.get(), rows_a.get(), rows_b.get()});
        struct {
            glm::uvec4 size;
            glm::vec4 params;
            glm::uvec4 format;
        } push{};
        uint32_t split = s.compare == Compare::split && naive_renderer ? ext.width / 2 : ext.width;
        push.size = glm::uvec4(ext.width, ext.height, split, uint32_t(s.mapper == ToneMapper::pbr_neutral ? 0 : s.mapper == ToneMapper::aces ? 1 : 2));
        glm::dvec2 marker(-1.0);
        if (!s.scene.lights.empty() && s.control->project(s.scene.lights[0].position, int(ext.width), int(ext.height), marker)) {
        } else {
            marker = glm::dvec2(-1.0);
        }
        push.params = glm::vec4(s.exposure, float(marker.x), float(marker.y), 6.0f);
        push.format = glm::uvec4(vw.bgra() ? 1u : 0u, 0, 0, 0);

        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        if (s.overlay) {
            ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
            ImGui::Begin("snell", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
            ImGui::Text("%s", scene_name.c_str());
            ImGui::Text("%zu triangles, %zu media, %zu lights", s.scene.triangles.size(), s.scene.media.size(), s.scene.lights.size());
            for (const std::string& line : light_overlay_lines(s.scene)) ImGui::TextUnformatted(line.c_str());
            ImGui::Text("%s", main_renderer->device_name().c_str());
            ImGui::Separator();
            gpu::GpuCounters counters = a.read_counters();
            ImGui::Text("%u spp   %.1f ms/frame   %.3g samples/s", a.samples(), frame_ms, samples_per_second);
            ImGui::Text("roots per receiver %.2f   uncertified 0 (heuristic oracle)",
                        counters.receivers ? double(counters.visible) / double(counters.receivers) : 0.0);
            if (counters.budget_hits) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%u invocations hit the loop budget", counters.budget_hits);
            ImGui::Separator();
            int method = int(s.method);
            if (ImGui::Combo("method", &method, "walter\0naive\0pathtrace\0")) {
                bool sphere = false;
                for (const Light& l : s.scene.lights) sphere |= l.radius > 0;
                if (Method(method) != Method::pathtrace || sphere) s.method = Method(method), s.method_dirty = true;
            }
            int compare = int(s.compare);
            if (ImGui::Combo("compare with naive", &compare, "off\0split\0toggle (N)\0")) {
                s.compare = Compare(compare);
                if (s.compare == Compare::off) s.show_naive = false;
            }
            ImGui::TextDisabled("oracle: heuristic (the guaranteed oracle is CPU-only)");
            if (!s.scene.media.empty()) {
                Medium& m = s.scene.media[0];
                float eta = float(m.int_ior), g = float(m.g);
                float ss[3] = {float(m.sigma_s.x), float(m.sigma_s.y), float(m.sigma_s.z)};
                float sa[3] = {float(m.sigma_a.x), float(m.sigma_a.y), float(m.sigma_a.z)};
                bool changed = ImGui::SliderFloat("eta (int_ior)", &eta, 1.0f, 2.5f);
                changed |= ImGui::InputFloat3("sigma_s", ss);
                changed |= ImGui::InputFloat3("sigma_a", sa);
                changed |= ImGui::SliderFloat("g", &g, -0.95f, 0.95f);
                if (changed) {
                    for (Medium& med : s.scene.media) {
                        med.int_ior = eta, med.g = g;
                        med.sigma_s = glm::max(glm::dvec3(ss[0], ss[1], ss[2]), glm::dvec3(0.0));
                        med.sigma_a = glm::max(glm::dvec3(sa[0], sa[1], sa[2]), glm::dvec3(0.0));
                    }
                    s.scene_dirty = true;
                }
            }
            if (!s.scene.lights.empty()) {
                Light& l = s.scene.lights[0];
                float power = float(l.intensity.x), radius = float(l.radius);
                if (ImGui::SliderFloat("light intensity", &power, 0.0f, float(std::max(10.0, 4 * l.intensity.x)))) {
                    l.intensity = glm::dvec3(power) * (l.intensity.x > 0 ? l.intensity / l.intensity.x : glm::dvec3(1.0));
                    s.scene_dirty = true;
                }
                if (l.radius > 0 && ImGui::SliderFloat("light radius", &radius, 1e-4f, float(4 * l.radius + 1e-3))) {
                    l.radius = radius;
                    s.scene_dirty = true;
                }
                ImGui::TextDisabled("Ctrl-drag / Ctrl-wheel / arrows / PgUp PgDn: move the light");
            }
            ImGui::SliderFloat("exposure", &s.exposure, -10.0f, 10.0f);
            int mapper = int(s.mapper);
            if (ImGui::Combo("tone mapper", &mapper, "PBR Neutral\0ACES\0linear\0")) s.mapper = ToneMapper(mapper);
            ImGui::TextDisabled("H: hide overlay   F12: screenshot   Enter: reset view");
            ImGui::End();
        }
        ImGui::Render();

        present.record(cb, &push, (ext.width + 15) / 16, (ext.height + 15) / 16);
        gpu::compute_barrier(cb);
        vw.end_frame(cb, image, pixels->handle(), [](VkCommandBuffer c) { ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), c); });
        ++frames;

        auto now = clock_type::now();
        frame_ms = std::chrono::duration<double, std::milli>(now - last_frame).count();
        last_frame = now;

        const bool script_shot_ready = !script_screenshot.empty() && !s.scene_dirty && !s.method_dirty && samples_on_screen() > 0;
        if (s.screenshot_requested || script_shot_ready) {
            vkDeviceWaitIdle(ctx.device());
            std::string path = script_screenshot.empty()
                                   ? expand_template(options.screenshot_template, s, a.samples(), scene_name) + ".png"
                                   : script_screenshot;
            write_screenshot(path);
            if (script_screenshot.empty()) write_screenshot(expand_template(options.screenshot_template, s, a.samples(), scene_name) + ".exr");
            ++s.screenshots;
            s.screenshot_requested = false;
            script_screenshot.clear();
        }
        // --frames N stops the viewer after N frames, script or not; a script that has run to its end (waits and
        // screenshot included) stops it too.
        const bool script_done = script_pos >= script.size() && script_wait == 0 && script_wait_spp == 0 && script_screenshot.empty();
        if (options.frames >= 0 && frames >= options.frames) {
            if (!script_done)
                std::fprintf(stderr, "snell view: stopped after %d frames (--frames) before the script's end (at its line %d)\n",
                             frames, script_wait_line);
            break;
        }
        if (!options.script.empty() && script_done) break;
    }
    vkDeviceWaitIdle(ctx.device());
    {
        // One line for scripts and benchmarks: frame rate over the whole session and what the accumulation reached.
        double seconds = std::chrono::duration<double>(clock_type::now() - loop_start).count();
        double per = frames > 0 ? 1000.0 / frames : 0.0;
        std::fprintf(stderr, "snell view: %d frames in %.2f s (%.1f fps), %u spp at %ux%u; per frame %.1f ms rendering, "
                     "%.1f ms waiting for the swapchain, %.1f ms the rest\n", frames, seconds,
                     seconds > 0 ? frames / seconds : 0.0, main_renderer->samples(), vw.extent().width, vw.extent().height,
                     work_seconds * per, acquire_seconds * per, (seconds - work_seconds - acquire_seconds) * per);
    }
    if (!options.screenshot.empty()) write_screenshot(options.screenshot);
    if (ctx.validation_enabled() && ctx.validation_message_count()) {
        for (const std::string& m : ctx.validation_messages()) std::fprintf(stderr, "snell view: validation: %s\n", m.c_str());
        return 1;
    }
    g_state = nullptr;
    return 0;
}

} // namespace snell::app
