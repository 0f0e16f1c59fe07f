// Vulkan instance, device and queue set-up; fenced submission with timeout and device-lost handling.
#include "gpu/vk_context.h"

#include "core/error.h"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdio>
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
    std::string message = data && data->pMessage ? data->pMessage : "(no message)";
    static_cast<ValidationLog*>(user)->record(message);
    ValidationLog::process().record(message);
    return VK_FALSE;
}

/// The messenger of a context: warnings and errors of every type, into `log`. Chained into VkInstanceCreateInfo
/// too, where it covers vkCreateInstance and vkDestroyInstance (the messenger object does not exist then).
VkDebugUtilsMessengerCreateInfoEXT messenger_info(ValidationLog* log) {
    VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mi.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mi.pfnUserCallback = debug_callback;
    mi.pUserData = log;
    return mi;
}

bool layer_extension_available(const char* layer, const char* extension) {
    uint32_t n = 0;
    vkEnumerateInstanceExtensionProperties(layer, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateInstanceExtensionProperties(layer, &n, exts.data());
    for (const auto& e : exts)
        if (!std::strcmp(e.extensionName, extension)) return true;
    return false;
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

/// With `log`, the instance runs under VK_LAYER_KHRONOS_validation with a messenger into it from creation to
/// destruction (and synchronisation validation when `sync`).
VkInstance create_instance(ValidationLog* log, bool sync, const std::vector<const char*>& extra) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "snell";
    app.apiVersion = VK_API_VERSION_1_2;
    std::vector<const char*> exts = extra;
    std::vector<const char*> layers;
    VkDebugUtilsMessengerCreateInfoEXT messenger{};
    const VkValidationFeatureEnableEXT sync_enable = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    const void* next = nullptr;
    if (log) {
        const char* layer = "VK_LAYER_KHRONOS_validation";
        if (!layer_available(layer))
            throw Error(
                "Vulkan validation requested but VK_LAYER_KHRONOS_validation is not installed (vulkan-validationlayers)");
        layers.push_back(layer);
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        messenger = messenger_info(log);
        next = &messenger;
        if (sync) {
            // VK_EXT_validation_features is the layer's own extension (1.3.239 ships it); the struct is only valid
            // with the extension enabled, so a layer without it is an error, not a silently weaker run.
            if (!layer_extension_available(layer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME))
                throw Error(
                    "synchronisation validation requested but VK_LAYER_KHRONOS_validation lacks VK_EXT_validation_features");
            exts.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
            features.enabledValidationFeatureCount = 1;
            features.pEnabledValidationFeatures = &sync_enable;
            messenger.pNext = &features;
        }
    }
    VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ci.pNext = next;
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

}  // namespace

void vk_check(VkResult r, const char* what) {
    if (r == VK_SUCCESS) return;
    if (r == VK_ERROR_DEVICE_LOST)
        throw Error(std::string("Vulkan device lost during ") + what + " (use --backend cpu)");
    throw Error(std::string("Vulkan error in ") + what + ": " + result_name(r) + " (use --backend cpu)");
}

std::vector<DeviceInfo> Context::enumerate_devices() {
    VkInstance inst = create_instance(nullptr, false, {});
    std::vector<VkPhysicalDevice> handles;
    std::vector<DeviceInfo> devices = list_devices(inst, handles);
    vkDestroyInstance(inst, nullptr);
    return devices;
}

Context::Context(const ContextOptions& options) : m_timeout_ns(options.timeout_ns) {
    // A constructor that throws runs no destructor: whatever init made is released here (a device that does not
    // open must not leak the instance or the messenger).
    try {
        init(options);
    } catch (...) {
        release();
        throw;
    }
}

void Context::init(const ContextOptions& options) {
    const char* env = std::getenv("SNELL_VK_VALIDATION");
    const std::string mode = env ? env : "";
    m_sync_validation = options.sync_validation || mode == "sync";
    m_validation = options.validation || m_sync_validation || mode == "1";
    m_instance = create_instance(m_validation ? m_log.get() : nullptr, m_sync_validation, options.instance_extensions);
    if (m_validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!create) throw Error("Vulkan validation requested but vkCreateDebugUtilsMessengerEXT is missing");
        VkDebugUtilsMessengerCreateInfoEXT mi = messenger_info(m_log.get());
        vk_check(create(m_instance, &mi, nullptr, &m_messenger), "vkCreateDebugUtilsMessengerEXT");
    }
    std::vector<VkPhysicalDevice> handles;
    std::vector<DeviceInfo> devices = list_devices(m_instance, handles);
    std::vector<size_t> usable;
    for (size_t i = 0; i < devices.size(); ++i)
        if (devices[i].has_compute && devices[i].api_version >= VK_API_VERSION_1_2) usable.push_back(i);
    if (usable.empty())
        throw Error(
            "no Vulkan 1.2 device with a compute queue (install mesa-vulkan-drivers for lavapipe, or use --backend cpu)");
    size_t pick = usable[0];
    if (!options.device.empty()) {
        bool numeric =
            std::all_of(options.device.begin(), options.device.end(), [](unsigned char c) { return std::isdigit(c); });
        bool found = false;
        for (size_t i : usable)
            if ((numeric && std::to_string(devices[i].index) == options.device) ||
                (!numeric && lower(devices[i].name).find(lower(options.device)) != std::string::npos)) {
                pick = i, found = true;
                break;
            }
        if (!found) {
            std::string list;
            for (size_t i : usable)
                list += (list.empty() ? "" : ", ") + std::to_string(devices[i].index) + ": " + devices[i].name;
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
    // shaderFloat64 where the device has it: the render pipeline's f64 root confirmation (triangle_solve.glsl's
    // confirm_root_f64) needs it; without it the f32-only pipeline is used (gpu_renderer.cpp).
    VkPhysicalDeviceFeatures available{};
    vkGetPhysicalDeviceFeatures(m_physical, &available);
    VkPhysicalDeviceFeatures enabled{};
    enabled.shaderFloat64 = available.shaderFloat64;
    m_float64 = available.shaderFloat64 == VK_TRUE;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.pEnabledFeatures = &enabled;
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
    const char* leak = std::getenv("SNELL_VK_TEST_LEAK");
    if (leak && std::string(leak) == "1") {
        // Test hook, the negative control of every leak check (tests/parity/validation_test.cpp, viewer_test.cpp):
        // a fence this context never destroys, which the validation layer must report at vkDestroyDevice.
        VkFence leaked = VK_NULL_HANDLE;
        vk_check(vkCreateFence(m_device, &fi, nullptr, &leaked), "vkCreateFence");
    }
}

Context::~Context() { release(); }

void Context::release() noexcept {
    if (m_device) {
        vkDeviceWaitIdle(m_device);
        if (m_fence) vkDestroyFence(m_device, m_fence, nullptr);
        if (m_pool) vkDestroyCommandPool(m_device, m_pool, nullptr);
        // The object tracker reports every child of the device still alive here, through the messenger below.
        vkDestroyDevice(m_device, nullptr);
    }
    if (m_messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(m_instance, m_messenger, nullptr);
    }
    // Instance-level leaks (a surface, a device) are reported here through the messenger chained at creation.
    if (m_instance) vkDestroyInstance(m_instance, nullptr);
    m_device = VK_NULL_HANDLE, m_messenger = VK_NULL_HANDLE, m_instance = VK_NULL_HANDLE;
    m_fence = VK_NULL_HANDLE, m_pool = VK_NULL_HANDLE;
    // No message is lost: what nobody read (those emitted at destruction, or by a caller that only counts) goes to
    // stderr, where the viewer and CLI tests look for "validation:".
    for (const std::string& m : m_log->take_unreported())
        std::fprintf(stderr, "snell: Vulkan validation: %s\n", m.c_str());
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

void ValidationLog::record(const std::string& message) {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_messages.push_back(message);
}

size_t ValidationLog::count() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_messages.size();
}

std::vector<std::string> ValidationLog::messages() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_reported = m_messages.size();
    return m_messages;
}

std::vector<std::string> ValidationLog::take_unreported() {
    std::lock_guard<std::mutex> lock(m_mutex);
    std::vector<std::string> out(m_messages.begin() + std::ptrdiff_t(m_reported), m_messages.end());
    m_reported = m_messages.size();
    return out;
}

ValidationLog& ValidationLog::process() {
    static ValidationLog* log = new ValidationLog;  // never destroyed: contexts in static objects outlive main
    return *log;
}

size_t Context::validation_message_count() const { return m_log->count(); }

std::vector<std::string> Context::validation_messages() const { return m_log->messages(); }

}  // namespace snell::gpu
