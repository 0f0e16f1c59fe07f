// Buffers, staging copies and compute pipelines.
#include "gpu/vk_resources.h"

#include "core/error.h"

#include <cstring>

namespace snell::gpu {

Buffer::Buffer(Context& ctx, size_t bytes, bool host_visible) : m_ctx(&ctx), m_size(std::max<size_t>(bytes, 16)) {
    if (m_size > ctx.properties().limits.maxStorageBufferRange)
        throw Error("a GPU buffer of " + std::to_string(m_size) + " bytes exceeds the device's storage buffer range (" +
                    std::to_string(ctx.properties().limits.maxStorageBufferRange) + "); use --backend cpu");
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = m_size;
    bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    vk_check(vkCreateBuffer(ctx.device(), &bi, nullptr, &m_buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), m_buffer, &req);
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(ctx.physical(), &mp);
    // Prefer memory that is device-local AND host-visible (lavapipe, integrated GPUs, ReBAR): no staging needed.
    uint32_t type = UINT32_MAX;
    const VkMemoryPropertyFlags both = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                       VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    for (uint32_t i = 0; i < mp.memoryTypeCount && type == UINT32_MAX; ++i)
        if ((req.memoryTypeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & both) == both) type = i;
    if (type == UINT32_MAX)
        type = host_visible ? ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                                      VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)
                            : ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = type;
    vk_check(vkAllocateMemory(ctx.device(), &ai, nullptr, &m_memory), "vkAllocateMemory");
    vk_check(vkBindBufferMemory(ctx.device(), m_buffer, m_memory, 0), "vkBindBufferMemory");
    if (mp.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
        vk_check(vkMapMemory(ctx.device(), m_memory, 0, VK_WHOLE_SIZE, 0, &m_mapped), "vkMapMemory");
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
    if (!m_ctx) return;
    if (m_mapped) vkUnmapMemory(m_ctx->device(), m_memory);
    if (m_buffer) vkDestroyBuffer(m_ctx->device(), m_buffer, nullptr);
    if (m_memory) vkFreeMemory(m_ctx->device(), m_memory, nullptr);
    m_ctx = nullptr, m_buffer = VK_NULL_HANDLE, m_memory = VK_NULL_HANDLE, m_mapped = nullptr, m_size = 0;
}

Buffer::Buffer(Buffer&& o) noexcept { *this = std::move(o); }

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        release();
        m_ctx = o.m_ctx, m_buffer = o.m_buffer, m_memory = o.m_memory, m_size = o.m_size, m_mapped = o.m_mapped;
        o.m_ctx = nullptr, o.m_buffer = VK_NULL_HANDLE, o.m_memory = VK_NULL_HANDLE, o.m_mapped = nullptr, o.m_size = 0;
    }
    return *this;
}

void Buffer::upload(const void* data, size_t bytes, size_t offset) {
    if (offset + bytes > m_size) throw Error("GPU buffer upload out of range");
    if (m_mapped) {
        std::memcpy(static_cast<char*>(m_mapped) + offset, data, bytes);
        return;
    }
    Buffer staging(*m_ctx, bytes, true);
    staging.upload(data, bytes);
    m_ctx->run_commands([&](VkCommandBuffer cb) {
        VkBufferCopy c{0, offset, bytes};
        vkCmdCopyBuffer(cb, staging.handle(), m_buffer, 1, &c);
    });
}

void Buffer::download(void* data, size_t bytes, size_t offset) {
    if (offset + bytes > m_size) throw Error("GPU buffer download out of range");
    if (m_mapped) {
        std::memcpy(data, static_cast<const char*>(m_mapped) + offset, bytes);
        return;
    }
    Buffer staging(*m_ctx, bytes, true);
    m_ctx->run_commands([&](VkCommandBuffer cb) {
        VkBufferCopy c{offset, 0, bytes};
        vkCmdCopyBuffer(cb, m_buffer, staging.handle(), 1, &c);
    });
    staging.download(data, bytes);
}

void Buffer::fill_zero() {
    if (m_mapped) {
        std::memset(m_mapped, 0, m_size);
        return;
    }
    m_ctx->run_commands([&](VkCommandBuffer cb) { vkCmdFillBuffer(cb, m_buffer, 0, VK_WHOLE_SIZE, 0); });
}

ComputePipeline::ComputePipeline(Context& ctx, const uint32_t* spirv, size_t words, uint32_t bindings,
                                 uint32_t push_bytes, const std::vector<SpecConstant>& constants)
    : m_ctx(ctx), m_bindings(bindings), m_push_bytes(push_bytes) {
    VkDevice dev = ctx.device();
    VkShaderModuleCreateInfo mi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    mi.codeSize = words * sizeof(uint32_t);
    mi.pCode = spirv;
    vk_check(vkCreateShaderModule(dev, &mi, nullptr, &m_module), "vkCreateShaderModule");
    std::vector<VkDescriptorSetLayoutBinding> b(bindings);
    for (uint32_t i = 0; i < bindings; ++i)
        b[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    li.bindingCount = bindings;
    li.pBindings = b.data();
    vk_check(vkCreateDescriptorSetLayout(dev, &li, nullptr, &m_set_layout), "vkCreateDescriptorSetLayout");
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
    VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &m_set_layout;
    pli.pushConstantRangeCount = push_bytes ? 1 : 0;
    pli.pPushConstantRanges = push_bytes ? &range : nullptr;
    vk_check(vkCreatePipelineLayout(dev, &pli, nullptr, &m_layout), "vkCreatePipelineLayout");
    std::vector<VkSpecializationMapEntry> entries;
    std::vector<uint32_t> values;
    for (size_t i = 0; i < constants.size(); ++i) {
        entries.push_back({constants[i].id, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
        values.push_back(constants[i].value);
    }
    VkSpecializationInfo si{uint32_t(entries.size()), entries.data(), values.size() * sizeof(uint32_t), values.data()};
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = m_module;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = entries.empty() ? nullptr : &si;
    ci.layout = m_layout;
    vk_check(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &m_pipeline), "vkCreateComputePipelines");
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, std::max(1u, bindings)};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.maxSets = 1;
    dpi.poolSizeCount = 1;
    dpi.pPoolSizes = &ps;
    vk_check(vkCreateDescriptorPool(dev, &dpi, nullptr, &m_pool), "vkCreateDescriptorPool");
    VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    dai.descriptorPool = m_pool;
    dai.descriptorSetCount = 1;
    dai.pSetLayouts = &m_set_layout;
    vk_check(vkAllocateDescriptorSets(dev, &dai, &m_set), "vkAllocateDescriptorSets");
}

ComputePipeline::~ComputePipeline() {
    VkDevice dev = m_ctx.device();
    vkDeviceWaitIdle(dev);
    vkDestroyDescriptorPool(dev, m_pool, nullptr);
    vkDestroyPipeline(dev, m_pipeline, nullptr);
    vkDestroyPipelineLayout(dev, m_layout, nullptr);
    vkDestroyDescriptorSetLayout(dev, m_set_layout, nullptr);
    vkDestroyShaderModule(dev, m_module, nullptr);
}

void ComputePipeline::bind(const std::vector<const Buffer*>& buffers) {
    if (buffers.size() != m_bindings) throw Error("compute pipeline: wrong number of buffers bound");
    std::vector<VkDescriptorBufferInfo> infos(buffers.size());
    std::vector<VkWriteDescriptorSet> writes(buffers.size());
    for (size_t i = 0; i < buffers.size(); ++i) {
        infos[i] = {buffers[i]->handle(), 0, VK_WHOLE_SIZE};
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = m_set;
        writes[i].dstBinding = uint32_t(i);
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(m_ctx.device(), uint32_t(writes.size()), writes.data(), 0, nullptr);
}

void ComputePipeline::record(VkCommandBuffer cb, const void* push, uint32_t gx, uint32_t gy, uint32_t gz) const {
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipeline);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, m_layout, 0, 1, &m_set, 0, nullptr);
    if (m_push_bytes && push) vkCmdPushConstants(cb, m_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, m_push_bytes, push);
    vkCmdDispatch(cb, gx, gy, gz);
}

void compute_barrier(VkCommandBuffer cb) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask =
        VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT |
                             VK_PIPELINE_STAGE_TRANSFER_BIT,
                         0, 1, &mb, 0, nullptr, 0, nullptr);
}

}  // namespace snell::gpu
