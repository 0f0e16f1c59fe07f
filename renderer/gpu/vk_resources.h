// RAII Vulkan storage buffers (device-local with staging, or host-visible when the device's memory is both, as on
// lavapipe and integrated GPUs) and compute pipelines built from embedded SPIR-V with specialization constants.
#pragma once

#include "gpu/vk_context.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace snell::gpu {

class Buffer {
public:
    Buffer() = default;
    /// A storage buffer of `bytes` (at least 16). Host-visible memory is used when `host_visible` or when the
    /// device-local memory is also host-visible.
    Buffer(Context& ctx, size_t bytes, bool host_visible = false);
    ~Buffer();
    Buffer(Buffer&& o) noexcept;
    Buffer& operator=(Buffer&& o) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;

    void upload(const void* data, size_t bytes, size_t offset = 0);
    void download(void* data, size_t bytes, size_t offset = 0);
    void fill_zero();
    template <typename T> void upload(const std::vector<T>& v) {
        if (!v.empty()) upload(v.data(), v.size() * sizeof(T));
    }

    VkBuffer handle() const { return m_buffer; }
    size_t size() const { return m_size; }

private:
    void release();
    Context* m_ctx = nullptr;
    VkBuffer m_buffer = VK_NULL_HANDLE;
    VkDeviceMemory m_memory = VK_NULL_HANDLE;
    size_t m_size = 0;
    void* m_mapped = nullptr;  ///< non-null when host-visible
};

/// One specialization constant (all snell's are 32-bit).
struct SpecConstant {
    uint32_t id;
    uint32_t value;
};

class ComputePipeline {
public:
    /// `bindings` storage buffers at set 0, bindings 0..n−1, and `push_bytes` of push constants.
    ComputePipeline(Context& ctx, const uint32_t* spirv, size_t words, uint32_t bindings, uint32_t push_bytes,
                    const std::vector<SpecConstant>& constants = {});
    ~ComputePipeline();
    ComputePipeline(const ComputePipeline&) = delete;
    ComputePipeline& operator=(const ComputePipeline&) = delete;

    /// Points binding i at buffers[i] (whole range).
    void bind(const std::vector<const Buffer*>& buffers);
    /// Records bind + push constants + dispatch.
    void record(VkCommandBuffer cb, const void* push, uint32_t gx, uint32_t gy = 1, uint32_t gz = 1) const;

private:
    Context& m_ctx;
    VkShaderModule m_module = VK_NULL_HANDLE;
    VkDescriptorSetLayout m_set_layout = VK_NULL_HANDLE;
    VkPipelineLayout m_layout = VK_NULL_HANDLE;
    VkPipeline m_pipeline = VK_NULL_HANDLE;
    VkDescriptorPool m_pool = VK_NULL_HANDLE;
    VkDescriptorSet m_set = VK_NULL_HANDLE;
    uint32_t m_bindings = 0, m_push_bytes = 0;
};

/// A compute-to-compute and compute-to-host memory barrier.
void compute_barrier(VkCommandBuffer cb);

}  // namespace snell::gpu
