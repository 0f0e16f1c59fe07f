// The Dear ImGui overlay (overlay.h).
#include "app/viewer/overlay.h"

#include "app/viewer/overlay_text.h"
#include "solver/scene_analysis.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <algorithm>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

namespace snell::app {

namespace {

void check_imgui(VkResult r) { gpu::vk_check(r, "Dear ImGui Vulkan backend"); }

}  // namespace

Overlay::Overlay(gpu::Context& ctx, VulkanWindow& vw, GLFWwindow* window) : m_device(ctx.device()) {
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
    gpu::vk_check(vkCreateDescriptorPool(ctx.device(), &dpi, nullptr, &m_pool), "vkCreateDescriptorPool");
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = ctx.instance();
    ii.PhysicalDevice = ctx.physical();
    ii.Device = ctx.device();
    ii.QueueFamily = ctx.queue_family();
    ii.Queue = ctx.queue();
    ii.DescriptorPool = m_pool;
    ii.MinImageCount = 2;
    ii.ImageCount = std::max(2u, vw.image_count());
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = check_imgui;
    ImGui_ImplVulkan_Init(&ii, vw.render_pass());
    ctx.run_commands([](VkCommandBuffer cb) { ImGui_ImplVulkan_CreateFontsTexture(cb); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Overlay::~Overlay() {
    vkDeviceWaitIdle(m_device);
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(m_device, m_pool, nullptr);
}

void Overlay::build(ViewerState& s, const std::string& scene_name, gpu::GpuRenderer& shown, const std::string& device,
                    double frame_ms, double samples_per_second) {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (s.overlay) {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::Begin("snell", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
        ImGui::Text("%s", scene_name.c_str());
        ImGui::Text("%zu triangles, %zu media, %zu lights", s.scene.triangles.size(), s.scene.media.size(),
                    s.scene.lights.size());
        for (const std::string& line : light_overlay_lines(s.scene)) ImGui::TextUnformatted(line.c_str());
        ImGui::Text("%s", device.c_str());
        ImGui::Separator();
        gpu::GpuCounters counters = shown.read_counters();
        ImGui::Text("%u spp   %.1f ms/frame   %.3g samples/s", shown.samples(), frame_ms, samples_per_second);
        ImGui::Text("roots per receiver %.2f   uncertified 0 (heuristic oracle)",
                    counters.receivers ? double(counters.visible) / double(counters.receivers) : 0.0);
        if (counters.budget_hits)
            ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%u invocations hit the loop budget", counters.budget_hits);
        ImGui::Separator();
        int method = int(s.method);
        if (ImGui::Combo("method", &method, "walter\0naive\0pathtrace\0")) {
            // pathtrace needs a sphere light to hit, and cannot hit a directional one (the renderers refuse both).
            bool sphere = false;
            for (const Light& l : s.scene.lights) sphere |= l.radius > 0;
            const bool can_pathtrace = sphere && pathtrace_directional_problem(s.scene).empty();
            if (Method(method) != Method::pathtrace || can_pathtrace) s.method = Method(method), s.method_dirty = true;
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
            const char* label = l.at_infinity() ? "light irradiance (W/m^2)" : "light intensity (W/sr)";
            if (ImGui::SliderFloat(label, &power, 0.0f, float(std::max(10.0, 4 * l.intensity.x)))) {
                l.intensity = glm::dvec3(power) * (l.intensity.x > 0 ? l.intensity / l.intensity.x : glm::dvec3(1.0));
                s.scene_dirty = true;
            }
            if (l.radius > 0 && ImGui::SliderFloat("light radius", &radius, 1e-4f, float(4 * l.radius + 1e-3))) {
                l.radius = radius;
                s.scene_dirty = true;
            }
            if (l.at_infinity()) ImGui::TextDisabled("Ctrl-drag / arrows: turn the light");
            else ImGui::TextDisabled("Ctrl-drag / Ctrl-wheel / arrows / PgUp PgDn: move the light");
        }
        ImGui::SliderFloat("exposure", &s.exposure, -10.0f, 10.0f);
        int mapper = int(s.mapper);
        if (ImGui::Combo("tone mapper", &mapper, "PBR Neutral\0ACES\0linear\0")) s.mapper = ToneMapper(mapper);
        ImGui::TextDisabled("H: hide overlay   F12: screenshot   Enter: reset view");
        ImGui::End();
    }
    ImGui::Render();
}

void Overlay::record(VkCommandBuffer cb) { ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cb); }

}  // namespace snell::app
