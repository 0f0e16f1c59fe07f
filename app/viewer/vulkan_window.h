// A GLFW window with its Vulkan surface and swapchain (recreated on resize, paused while minimized), the render
// pass the overlay draws in, and one frame in flight. The only code besides app/ that sees GLFW: none.
#pragma once

#include "gpu/vk_context.h"

#include <vector>
#include <vulkan/vulkan.h>

struct GLFWwindow;

namespace snell::app {

class VulkanWindow {
public:
    VulkanWindow(gpu::Context& ctx, GLFWwindow* window);
    ~VulkanWindow();
    VulkanWindow(const VulkanWindow&) = delete;
    VulkanWindow& operator=(const VulkanWindow&) = delete;

    /// Instance extensions GLFW needs for surfaces (glfwInit must have succeeded).
    static std::vector<const char*> instance_extensions();

    /// Waits for the previous frame, acquires an image and begins its command buffer. False when the window is
    /// minimised or the swapchain had to be recreated (skip this frame).
    bool begin_frame(VkCommandBuffer& cb, uint32_t& image);
    /// Copies `pixels` (packed 8-bit, extent-sized) into the image, runs `overlay` inside the render pass, submits
    /// and presents.
    template <typename F> void end_frame(VkCommandBuffer cb, uint32_t image, VkBuffer pixels, F&& overlay) {
        record_copy(cb, image, pixels);
        begin_pass(cb, image);
        overlay(cb);
        finish(cb, image);
    }

    VkExtent2D extent() const { return m_extent; }
    VkFormat format() const { return m_format; }
    bool bgra() const;
    VkRenderPass render_pass() const { return m_render_pass; }
    uint32_t image_count() const { return uint32_t(m_images.size()); }
    bool minimized() const;
    /// Framebuffer size changed since the last swapchain: recreate before the next frame.
    void invalidate() { m_stale = true; }

private:
    void create_swapchain();
    void destroy_swapchain();
    void record_copy(VkCommandBuffer cb, uint32_t image, VkBuffer pixels);
    void begin_pass(VkCommandBuffer cb, uint32_t image);
    void finish(VkCommandBuffer cb, uint32_t image);

    gpu::Context& m_ctx;
    GLFWwindow* m_window;
    VkSurfaceKHR m_surface = VK_NULL_HANDLE;
    VkSwapchainKHR m_swapchain = VK_NULL_HANDLE;
    VkFormat m_format = VK_FORMAT_B8G8R8A8_UNORM;
    VkExtent2D m_extent{0, 0};
    std::vector<VkImage> m_images;
    std::vector<VkImageView> m_views;
    std::vector<VkFramebuffer> m_framebuffers;
    VkRenderPass m_render_pass = VK_NULL_HANDLE;
    VkSemaphore m_acquired = VK_NULL_HANDLE, m_rendered = VK_NULL_HANDLE;
    VkFence m_in_flight = VK_NULL_HANDLE;
    VkCommandBuffer m_cb = VK_NULL_HANDLE;
    bool m_stale = false;
};

}  // namespace snell::app
