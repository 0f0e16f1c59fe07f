// Vulkan instance, device and queue set-up; fenced submission with timeout and device-lost handling.
#include "gpu/vk_context.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

namespace snell::gpu {

namespace {

const char* result_name(VkResult r) {
    switch (r) {
    case VK_SUCCESS: return "VK_SUCCESS";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
    default: return "VkResult error";
    }
}

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    static_cast<Context*>(user)->record_message(data && data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
}

bool layer_available(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto& l : layers)
        if (!std::strcmp(l.layerName, name)) return true;
    return false;
}

int type_rank(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
    }
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

VkInstance create_instance(bool validation, const std::vector<const char*>& extra, bool& debug_utils) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "snell";
    app.apiVersion = VK_API_VERSION_1_2;
    std::vector<const char*> exts = extra;
    std::vector<const char*> layers;
    debug_utils = false;
    if (validation) {
        if (!layer_available("VK_LAYER_KHRONOS_validation"))
            throw Error("Vulkan validation requested but VK_LAYER_KHRONOS_validation is not installed (vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        debug_utils = true;
    }
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pApplicationInfo = &app;
    ci.enabledExtensionCount = uint32_t(exts.size());
    ci.ppEnabledExtensionNames = exts.data();
    ci.enabledLayerCount = uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    VkInstance inst = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &inst);
    if (r != VK_SUCCESS)
        throw Error(std::string("cannot create a Vulkan 1.2 instance (") + result_name(r) +
                    "): no Vulkan driver? install mesa-vulkan-drivers, or use --backend cpu");
    return inst;
}

std::vector<DeviceInfo> list_devices(VkInstance inst, std::vector<VkPhysicalDevice>& handles) {
    uint32_t n = 0;
    vkEnumeratePhysicalDevices(inst, &n, nullptr);
    handles.resize(n);
    vkEnumeratePhysicalDevices(inst, &n, handles.data());
    std::vector<DeviceInfo> out;
    for (uint32_t i = 0; i < n; ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(handles[i], &p);
        DeviceInfo d;
        d.index = i, d.name = p.deviceName, d.type = p.deviceType, d.api_version = p.apiVersion;
        uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(handles[i], &qn, nullptr);
        std::vector<VkQueueFamilyProperties> qf(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(handles[i], &qn, qf.data());
        for (const auto& q : qf) d.has_compute |= (q.queueFlags & VK_QUEUE_COMPUTE_BIT) != 0;
        out.push_back(d);
    }
    return out;
}

} // namespace

void vk_check(VkResult r, const char* what) {
    if (r == VK_SUCCESS) return;
    if (r == VK_ERROR_DEVICE_LOST) throw Error(std::string("Vulkan device lost during ") + what + " (use --backend cpu)");
    throw Error(std::string("Vulkan error in ") + what + ": " + result_name(r) + " (use --backend cpu)");
}

std::vector<DeviceInfo> Context::enumerate_devices() {
    bool dbg = false;
    VkInstance inst = create_instance(false, {}, dbg);
    std::vector<VkPhysicalDevice> handles;
    std::vector<DeviceInfo> devices = list_devices(inst, handles);
    vkDestroyInstance(inst, nullptr);
    return devices;
}

Context::Context(const ContextOptions& options) : m_timeout_ns(options.timeout_ns) {
    const char* env = std::getenv("SNELL_VK_VALIDATION");
    m_validation = options.validation || (env && std::string(env) == "1");
    bool debug_utils = false;
    m_instance = create_instance(m_validation, options.instance_extensions, debug_utils);
    if (debug_utils) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(m_instance, "vkCreateDebugUtilsMessengerEXT"));
        VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = debug_callback;
        mi.pUserData = this;
        if (create) vk_check(create(m_instance, &mi, nullptr, &m_messenger), "vkCreateDebugUtilsMessengerEXT");
    }
    std::vector<VkPhysicalDevice> handles;
    std::vector<DeviceInfo> devices = list_devices(m_instance, handles);
    std::vector<size_t> usable;
    for (size_t i = 0; i < devices.size(); ++i)
        if (devices[i].has_compute && devices[i].api_version >= VK_API_VERSION_1_2) usable.push_back(i);
    if (usable.empty()) {
        vkDestroyInstance(m_instance, nullptr);
        m_instance = VK_NULL_HANDLE;
        throw Error("no Vulkan 1.2 device with a compute queue (install mesa-vulkan-drivers for lavapipe, or use --backend cpu)");
    }
    size_t pick = usable[0];
    if (!options.device.empty()) {
        bool numeric = std::all_of(options.device.begin(), options.device.end(), [](unsigned char c) { return std::isdigit(c); });
        bool found = false;
        for (size_t i : usable)
            if ((numeric && std::to_string(devices[i].index) == options.device) ||
                (!numeric && lower(devices[i].name).find(lower(options.device)) != std::string::npos)) {
                pick = i, found = true;
                break;
            }
        if (!found) {
            std::string list;
            for (size_t i : usable) list += (list.empty() ? "" : ", ") + std::to_string(devices[i].index) + ": " + devices[i].name;
            vkDestroyInstance(m_instance, nullptr);
            m_instance = VK_NULL_HANDLE;
            throw Error("--device '" + options.device + "' matches no Vulkan device (available: " + list + ")");
        }
    } else {
        for (size_t i : usable)
            if (type_rank(devices[i].type) < type_rank(devices[pick].type)) pick = i;
    }
    m_info = devices[pick];
    m_physical = handles[pick];
    vkGetPhysicalDeviceProperties(m_physical, &m_properties);

    uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(m_physical, &qn, nullptr);
    std::vector<VkQueueFamilyProperties> qf(qn);
    vkGetPhysicalDeviceQueueFamilyProperties(m_physical, &qn, qf.data());
    m_queue_family = UINT32_MAX;
    for (uint32_t i = 0; i < qn; ++i)
        if (qf[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
            // Prefer a family that can also do graphics (the viewer presents from the same queue).
            if (m_queue_family == UINT32_MAX || (qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) m_queue_family = i;
            if (qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) break;
        }
    float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = m_queue_family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.enabledExtensionCount = uint32_t(options.device_extensions.size());
    di.ppEnabledExtensionNames = options.device_extensions.data();
    vk_check(vkCreateDevice(m_physical, &di, nullptr, &m_device), "vkCreateDevice");
    vkGetDeviceQueue(m_device, m_queue_family, 0, &m_queue);
    VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = m_queue_family;
    vk_check(vkCreateCommandPool(m_device, &pi, nullptr, &m_pool), "vkCreateCommandPool");
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    vk_check(vkCreateFence(m_device, &fi, nullptr, &m_fence), "vkCreateFence");
}

Context::~Context() {
    if (m_device) {
        vkDeviceWaitIdle(m_device);
        if (m_fence) vkDestroyFence(m_device, m_fence, nullptr);
        if (m_pool) vkDestroyCommandPool(m_device, m_pool, nullptr);
        vkDestroyDevice(m_device, nullptr);
    }
    if (m_messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(m_instance, m_messenger, nullptr);
    }
    if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

uint32_t Context::memory_type(uint32_t bits, VkMemoryPropertyFlags want, VkMemoryPropertyFlags avoid) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(m_physical, &mp);
    for (int pass = 0; pass < 2; ++pass)
        for (uint32_t i = 0; i < mp.memoryTypeCount; ++i) {
            VkMemoryPropertyFlags f = mp.memoryTypes[i].propertyFlags;
            if ((bits & (1u << i)) && (f & want) == want && (pass == 1 || (f & avoid) == 0)) return i;
        }
    throw Error("no suitable Vulkan memory type (use --backend cpu)");
}

VkCommandBuffer Context::begin_commands() {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = m_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cb;
    vk_check(vkAllocateCommandBuffers(m_device, &ai, &cb), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(cb, &bi), "vkBeginCommandBuffer");
    return cb;
}

void Context::submit_and_wait(VkCommandBuffer cb, uint64_t timeout_ns) {
    vk_check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    vk_check(vkResetFences(m_device, 1, &m_fence), "vkResetFences");
    const uint64_t timeout = timeout_ns ? timeout_ns : m_timeout_ns;
    VkResult r = vkQueueSubmit(m_queue, 1, &si, m_fence);
    if (r == VK_SUCCESS) r = vkWaitForFences(m_device, 1, &m_fence, VK_TRUE, timeout);
    if (r == VK_TIMEOUT) {
        // The work is still running: freeing its command buffer or unwinding into the destructors of the buffers it
        // uses would pull them from under the device (lavapipe's worker thread crashed exactly so, when two
        // processes compiled a large pipeline at once and its first dispatch ran past the timeout). Wait for the
        // device first: a real GPU's watchdog ends a true hang with VK_ERROR_DEVICE_LOST, lavapipe has none.
        vkDeviceWaitIdle(m_device);
        vkFreeCommandBuffers(m_device, m_pool, 1, &cb);
        throw Error("a GPU dispatch did not finish within " + std::to_string(timeout / 1000000000ull) +
                    " s (the device may be hung; use --backend cpu)");
    }
    vkFreeCommandBuffers(m_device, m_pool, 1, &cb);
    vk_check(r, "vkQueueSubmit/vkWaitForFences");
}

void Context::record_message(const std::string& message) {
    std::lock_guard<std::mutex> lock(m_log_mutex);
    m_messages.push_back(message);
}

size_t Context::validation_message_count() const {
    std::lock_guard<std::mutex> lock(m_log_mutex);
    return m_messages.size();
}

std::vector<std::string> Context::validation_messages() const {
    std::lock_guard<std::mutex> lock(m_log_mutex);
    return m_messages;
}

} // namespace snell::gpu
