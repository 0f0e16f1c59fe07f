// Surface, swapchain, render pass and per-frame synchronisation for the viewer.
#include "app/viewer/vulkan_window.h"

#include "core/error.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <algorithm>
#include <limits>

namespace snell::app {

using gpu::vk_check;

std::vector<const char*> VulkanWindow::instance_extensions() {
    uint32_t n = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&n);
    if (!names) throw Error("GLFW found no Vulkan surface support (is a Vulkan loader installed?)");
    return std::vector<const char*>(names, names + n);
}

VulkanWindow::VulkanWindow(gpu::Context& ctx, GLFWwindow* window) : m_ctx(ctx), m_window(window) {
    vk_check(glfwCreateWindowSurface(ctx.instance(), window, nullptr, &m_surface), "glfwCreateWindowSurface");
    VkBool32 present = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical(), ctx.queue_family(), m_surface, &present);
    if (!present) throw Error("the Vulkan device's queue cannot present to this window (try --device)");
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical(), m_surface, &n, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(n);
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical(), m_surface, &n, formats.data());
    // UNORM: the present shader applies the sRGB transfer function itself.
    m_format = formats.empty() ? VK_FORMAT_B8G8R8A8_UNORM : formats[0].format;
    for (const auto& f : formats)
        if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) {
            m_format = f.format;
            break;
        }
    VkAttachmentDescription color{};
    color.format = m_format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the tone-mapped image is already in place
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &color;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    rp.dependencyCount = 1;
    rp.pDependencies = &dep;
    vk_check(vkCreateRenderPass(ctx.device(), &rp, nullptr, &m_render_pass), "vkCreateRenderPass");
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    vk_check(vkCreateSemaphore(ctx.device(), &si, nullptr, &m_acquired), "vkCreateSemaphore");
    vk_check(vkCreateSemaphore(ctx.device(), &si, nullptr, &m_rendered), "vkCreateSemaphore");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    vk_check(vkCreateFence(ctx.device(), &fi, nullptr, &m_in_flight), "vkCreateFence");
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = ctx.command_pool();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    vk_check(vkAllocateCommandBuffers(ctx.device(), &ai, &m_cb), "vkAllocateCommandBuffers");
    create_swapchain();
}

VulkanWindow::~VulkanWindow() {
    VkDevice d = m_ctx.device();
    vkDeviceWaitIdle(d);
    destroy_swapchain();
    vkFreeCommandBuffers(d, m_ctx.command_pool(), 1, &m_cb);
    vkDestroyFence(d, m_in_flight, nullptr);
    vkDestroySemaphore(d, m_acquired, nullptr);
    vkDestroySemaphore(d, m_rendered, nullptr);
    vkDestroyRenderPass(d, m_render_pass, nullptr);
    vkDestroySurfaceKHR(m_ctx.instance(), m_surface, nullptr);
}

bool VulkanWindow::bgra() const { return m_format == VK_FORMAT_B8G8R8A8_UNORM || m_format == VK_FORMAT_B8G8R8A8_SRGB; }

bool VulkanWindow::minimized() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    return w == 0 || h == 0 || glfwGetWindowAttrib(m_window, GLFW_ICONIFIED);
}

void VulkanWindow::create_swapchain() {
    VkSurfaceCapabilitiesKHR caps;
    vk_check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(m_ctx.physical(), m_surface, &caps), "surface capabilities");
    int w = 0, h = 0;
    glfwGetFramebufferSize(m_window, &w, &h);
    if (caps.currentExtent.width != std::numeric_limits<uint32_t>::max()) m_extent = caps.currentExtent;
    else m_extent = {uint32_t(w), uint32_t(h)};
    m_extent.width = std::clamp(m_extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    m_extent.height = std::clamp(m_extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (m_extent.width == 0 || m_extent.height == 0) return;
    uint32_t count = std::max(2u, caps.minImageCount);
    if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = m_surface;
    ci.minImageCount = count;
    ci.imageFormat = m_format;
    ci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    ci.imageExtent = m_extent;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    ci.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available
    ci.clipped = VK_TRUE;
    vk_check(vkCreateSwapchainKHR(m_ctx.device(), &ci, nullptr, &m_swapchain), "vkCreateSwapchainKHR");
    uint32_t n = 0;
    vkGetSwapchainImagesKHR(m_ctx.device(), m_swapchain, &n, nullptr);
    m_images.resize(n);
    vkGetSwapchainImagesKHR(m_ctx.device(), m_swapchain, &n, m_images.data());
    for (VkImage img : m_images) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = img;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = m_format;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view;
        vk_check(vkCreateImageView(m_ctx.device(), &vi, nullptr, &view), "vkCreateImageView");
        m_views.push_back(view);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = m_render_pass;
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = m_extent.width;
        fi.height = m_extent.height;
        fi.layers = 1;
        VkFramebuffer fb;
        vk_check(vkCreateFramebuffer(m_ctx.device(), &fi, nullptr, &fb), "vkCreateFramebuffer");
        m_framebuffers.push_back(fb);
    }
    m_stale = false;
}

void VulkanWindow::destroy_swapchain() {
    VkDevice d = m_ctx.device();
    for (VkFramebuffer fb : m_framebuffers) vkDestroyFramebuffer(d, fb, nullptr);
    for (VkImageView v : m_views) vkDestroyImageView(d, v, nullptr);
    m_framebuffers.clear(), m_views.clear(), m_images.clear();
    if (m_swapchain) vkDestroySwapchainKHR(d, m_swapchain, nullptr);
    m_swapchain = VK_NULL_HANDLE;
}

bool VulkanWindow::begin_frame(VkCommandBuffer& cb, uint32_t& image) {
    if (minimized()) return false;
    vk_check(vkWaitForFences(m_ctx.device(), 1, &m_in_flight, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    if (m_stale || !m_swapchain) {
        vkDeviceWaitIdle(m_ctx.device());
        destroy_swapchain();
        create_swapchain();
        if (!m_swapchain) return false;
    }
    VkResult r = vkAcquireNextImageKHR(m_ctx.device(), m_swapchain, UINT64_MAX, m_acquired, VK_NULL_HANDLE, &image);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        m_stale = true;
        return false;
    }
    if (r != VK_SUBOPTIMAL_KHR) vk_check(r, "vkAcquireNextImageKHR");
    vk_check(vkResetFences(m_ctx.device(), 1, &m_in_flight), "vkResetFences");
    vkResetCommandBuffer(m_cb, 0);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(m_cb, &bi), "vkBeginCommandBuffer");
    cb = m_cb;
    return true;
}

void VulkanWindow::record_copy(VkCommandBuffer cb, uint32_t image, VkBuffer pixels) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = 0;
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = m_images[image];
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &b);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {m_extent.width, m_extent.height, 1};
    vkCmdCopyBufferToImage(cb, pixels, m_images[image], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, 0, 0,
                         nullptr, 0, nullptr, 1, &b);
}

void VulkanWindow::begin_pass(VkCommandBuffer cb, uint32_t image) {
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = m_render_pass;
    rb.framebuffer = m_framebuffers[image];
    rb.renderArea = {{0, 0}, m_extent};
    vkCmdBeginRenderPass(cb, &rb, VK_SUBPASS_CONTENTS_INLINE);
}

void VulkanWindow::finish(VkCommandBuffer cb, uint32_t image) {
    vkCmdEndRenderPass(cb);
    vk_check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
    VkPipelineStageFlags wait = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &m_acquired;
    si.pWaitDstStageMask = &wait;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &m_rendered;
    vk_check(vkQueueSubmit(m_ctx.queue(), 1, &si, m_in_flight), "vkQueueSubmit");
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &m_rendered;
    pi.swapchainCount = 1;
    pi.pSwapchains = &m_swapchain;
    pi.pImageIndices = &image;
    VkResult r = vkQueuePresentKHR(m_ctx.queue(), &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) m_stale = true;
    else vk_check(r, "vkQueuePresentKHR");
}

}  // namespace snell::app
