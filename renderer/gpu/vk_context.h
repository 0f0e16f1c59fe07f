// The Vulkan compute context: instance (optionally with the Khronos validation layer, whose messages are counted
// from vkCreateInstance to vkDestroyInstance), device selection (a real GPU when present, else lavapipe, or the one
// --device names), one compute queue, and fenced submission with a timeout that turns VK_ERROR_DEVICE_LOST and
// hangs into errors. No window code here.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>

namespace snell::gpu {

struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t api_version = 0;
    bool has_compute = false;
    bool software() const { return type == VK_PHYSICAL_DEVICE_TYPE_CPU; }
};

/// Validation-layer messages (warnings and errors). Shared between a Context and whoever checks it, so that it
/// outlives the device and the instance: the messages the layer emits inside vkDestroyDevice and vkDestroyInstance
/// (objects never destroyed) are recorded too and can be counted after the Context is gone. Every message of every
/// context is also recorded in process(), which the test binaries check once all their contexts are destroyed.
class ValidationLog {
public:
    void record(const std::string& message);
    size_t count() const;
    /// Every message so far; they count as reported (~Context prints the unreported ones to stderr).
    std::vector<std::string> messages() const;
    /// The messages nobody has read through messages() yet, marking them reported.
    std::vector<std::string> take_unreported();
    /// Every message of every Context of this process.
    static ValidationLog& process();

private:
    mutable std::mutex m_mutex;
    std::vector<std::string> m_messages;
    mutable size_t m_reported = 0;
};

struct ContextOptions {
    std::string device;  ///< "" = automatic; a number = index; otherwise a case-insensitive name substring
    /// Enable VK_LAYER_KHRONOS_validation (also when SNELL_VK_VALIDATION is 1 or sync). For the tests' negative
    /// controls, SNELL_VK_TEST_LEAK=1 makes every context leak one fence, which the layer reports at vkDestroyDevice.
    bool validation = false;
    /// With validation, also the layer's synchronisation validation (hazards between commands; also when
    /// SNELL_VK_VALIDATION=sync).
    bool sync_validation = false;
    uint64_t timeout_ns = 30ull * 1000 * 1000 * 1000;  ///< a fence wait longer than this is an error
    std::vector<const char*> instance_extensions;      ///< extra (the viewer adds its surface extensions)
    std::vector<const char*> device_extensions;        ///< extra (the viewer adds the swapchain)
};

/// Throws snell::Error if Vulkan fails; the message suggests --backend cpu.
void vk_check(VkResult r, const char* what);

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    /// Every physical device with its properties (creates a temporary instance).
    static std::vector<DeviceInfo> enumerate_devices();

    VkInstance instance() const { return m_instance; }
    VkPhysicalDevice physical() const { return m_physical; }
    VkDevice device() const { return m_device; }
    VkQueue queue() const { return m_queue; }
    uint32_t queue_family() const { return m_queue_family; }
    VkCommandPool command_pool() const { return m_pool; }
    const DeviceInfo& info() const { return m_info; }
    const VkPhysicalDeviceProperties& properties() const { return m_properties; }

    /// Memory type with all `want` bits (and none of `avoid` when possible); throws if none.
    uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags want, VkMemoryPropertyFlags avoid = 0) const;

    /// One-time command buffer: begin, record with `record`, submit, wait on a fence with the timeout
    /// (`timeout_ns`: the context's when 0; UINT64_MAX waits for as long as the work takes).
    template <typename F> void run_commands(F&& record, uint64_t timeout_ns = 0) {
        VkCommandBuffer cb = begin_commands();
        record(cb);
        submit_and_wait(cb, timeout_ns);
    }
    VkCommandBuffer begin_commands();
    void submit_and_wait(VkCommandBuffer cb, uint64_t timeout_ns = 0);

    /// Validation-layer messages (warnings and errors) seen so far.
    size_t validation_message_count() const;
    std::vector<std::string> validation_messages() const;
    /// This context's log, which lives on after the context: hold it to count the messages emitted at destruction.
    std::shared_ptr<ValidationLog> validation_log() const { return m_log; }
    bool validation_enabled() const { return m_validation; }
    bool sync_validation_enabled() const { return m_sync_validation; }
    /// shaderFloat64 is enabled on this device (it has the feature).
    bool float64_enabled() const { return m_float64; }

private:
    void init(const ContextOptions& options);
    /// Destroys what exists, in reverse order of creation (also after a failed init).
    void release() noexcept;

    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
    VkPhysicalDevice m_physical = VK_NULL_HANDLE;
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueue m_queue = VK_NULL_HANDLE;
    uint32_t m_queue_family = 0;
    VkCommandPool m_pool = VK_NULL_HANDLE;
    VkFence m_fence = VK_NULL_HANDLE;
    DeviceInfo m_info;
    VkPhysicalDeviceProperties m_properties{};
    bool m_validation = false;
    bool m_sync_validation = false;
    bool m_float64 = false;
    uint64_t m_timeout_ns = 0;
    /// Destroyed after the instance (members outlive the destructor's body): the messenger's user data.
    std::shared_ptr<ValidationLog> m_log = std::make_shared<ValidationLog>();
};

}  // namespace snell::gpu
