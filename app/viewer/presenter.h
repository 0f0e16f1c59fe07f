// Presents the accumulations: the present pass (present.comp) tone-maps the image(s) on screen, each through its
// finished rows only (display_rows.h), into a packed 8-bit pixel buffer the window copies to its swapchain image;
// PNG screenshots are that buffer, exactly what is shown without the overlay.
#pragma once

#include "app/viewer/viewer_state.h"
#include "app/viewer/vulkan_window.h"
#include "gpu/gpu_renderer.h"
#include "gpu/vk_resources.h"
#include "shared/layouts.h"

#include <glm/glm.hpp>
#include <memory>
#include <string>

namespace snell::app {

class Presenter {
public:
    Presenter(gpu::Context& ctx, VulkanWindow& vw);

    /// Sizes the pixel and row buffers for the window's extent.
    void ensure_pixels();
    /// Uploads, per screen row, the accumulation row shown of `left` and of `right`. An image that has no finished
    /// row yet (just restarted) works on until it has its first, which costs at most one row of samples.
    void upload_rows(gpu::GpuRenderer& left, gpu::GpuRenderer& right);
    /// Points the pass at the images and sets its push constants: split at the middle when `split`, the state's
    /// tone mapper and exposure, the light's marker.
    void prepare(const gpu::GpuRenderer& left, const gpu::GpuRenderer& right, bool split, const ViewerState& s);
    /// Records the pass prepared last, and the barrier before the window's copy.
    void record(VkCommandBuffer cb) const;
    VkBuffer pixels() const { return m_pixels->handle(); }
    /// Writes the pixel buffer as an 8-bit RGB PNG (the device must be idle).
    void write_png(const std::string& path) const;

private:
    gpu::Context& m_ctx;
    VulkanWindow& m_vw;
    gpu::ComputePipeline m_present;
    std::unique_ptr<gpu::Buffer> m_pixels, m_rows_a, m_rows_b;  // rows_*: per screen row, the accumulation row shown
    gpu_layout::GpuPresentPush m_push{};                        // shaders/present.comp's push constants
};

}  // namespace snell::app
