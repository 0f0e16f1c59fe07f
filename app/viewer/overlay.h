// The Dear ImGui overlay: its GLFW and Vulkan back ends (set up with the window, torn down before it) and the panel
// of each frame: scene, device, samples and counters, and the method, comparison, medium, light and tone-mapping
// controls, which edit the viewer's state.
#pragma once

#include "app/viewer/viewer_state.h"
#include "app/viewer/vulkan_window.h"
#include "gpu/gpu_renderer.h"
#include "gpu/vk_context.h"

#include <string>
#include <vulkan/vulkan.h>

struct GLFWwindow;

namespace snell::app {

class Overlay {
public:
    /// Initialises Dear ImGui for `window` and the render pass of `vw` (uploading its font).
    Overlay(gpu::Context& ctx, VulkanWindow& vw, GLFWwindow* window);
    /// Waits for the device, then shuts Dear ImGui down.
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    /// Builds this frame's draw data: the panel when `s.overlay`, showing `shown` (its samples and counters) on
    /// `device`, with the frame time and sampling rate.
    void build(ViewerState& s, const std::string& scene_name, gpu::GpuRenderer& shown, const std::string& device,
               double frame_ms, double samples_per_second);
    /// Records the draw data built last into `cb` (inside the window's render pass).
    static void record(VkCommandBuffer cb);

private:
    VkDevice m_device;
    VkDescriptorPool m_pool = VK_NULL_HANDLE;
};

}  // namespace snell::app
