#include "vitrine/renderer/context.h"

#include "vitrine/renderer/vk_check.h"
#include "keep_modules.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace vitrine::vk {
namespace {

bool envFlag(const char* name) {
    const char* v = std::getenv(name);
    return v && (std::strcmp(v, "1") == 0 || std::strcmp(v, "true") == 0 || std::strcmp(v, "on") == 0);
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

int typeRank(VkPhysicalDeviceType t) {
    switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
    }
}

bool hasLayer(const char* name) {
    uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

} // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<Context*>(user);
    const char* level = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning";
    std::fprintf(stderr, "vitrine: Vulkan validation %s: %s\n", level, data->pMessage);
    self->m_messages.fetch_add(1);
    std::lock_guard lock(self->m_logMutex);
    self->m_log.emplace_back(data->pMessage ? data->pMessage : "");
    return VK_FALSE;
}

std::vector<std::string> Context::validationLog() const {
    std::lock_guard lock(m_logMutex);
    return m_log;
}

Result<std::unique_ptr<Context>> Context::create(const ContextSettings& settings) {
    std::unique_ptr<Context> ctx(new Context());
    try {
#ifndef NDEBUG
        const bool debugBuild = true;
#else
        const bool debugBuild = false;
#endif
        ctx->m_validation = settings.validation || debugBuild || envFlag("VITRINE_VALIDATION");
        constexpr const char* kValidation = "VK_LAYER_KHRONOS_validation";
        if (ctx->m_validation && !hasLayer(kValidation))
            return makeError("Vulkan validation was requested but VK_LAYER_KHRONOS_validation is not installed "
                             "(Debian package vulkan-validationlayers)");
        uint32_t apiVersion = 0;
        vkEnumerateInstanceVersion(&apiVersion);
        if (apiVersion < VK_API_VERSION_1_3)
            return makeError("the Vulkan loader supports only " + std::to_string(VK_API_VERSION_MAJOR(apiVersion)) + "." +
                             std::to_string(VK_API_VERSION_MINOR(apiVersion)) + "; Vitrine needs 1.3");

        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "vitrine";
        app.pEngineName = "vitrine";
        app.apiVersion = VK_API_VERSION_1_3;
        std::vector<const char*> extensions = settings.instanceExtensions;
        std::vector<const char*> layers;
        VkDebugUtilsMessengerCreateInfoEXT dbg{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        dbg.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        dbg.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        dbg.pfnUserCallback = &Context::debugCallback;
        dbg.pUserData = ctx.get();
        VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        if (ctx->m_validation) {
            layers.push_back(kValidation);
            extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
            ici.pNext = &dbg; // also catches messages from vkCreateInstance/vkDestroyInstance
        }
        ici.pApplicationInfo = &app;
        ici.enabledLayerCount = uint32_t(layers.size());
        ici.ppEnabledLayerNames = layers.data();
        ici.enabledExtensionCount = uint32_t(extensions.size());
        ici.ppEnabledExtensionNames = extensions.data();
        if (VkResult r = vkCreateInstance(&ici, nullptr, &ctx->m_instance); r != VK_SUCCESS)
            return makeError(std::string("cannot create a Vulkan instance (") + resultName(r) +
                             "): is a Vulkan driver installed? (Debian: mesa-vulkan-drivers for lavapipe)");
        detail::keepVulkanModulesLoaded(); // sanitizer builds: no false leak reports at exit (keep_modules.h)
        if (ctx->m_validation) {
            auto fn = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(ctx->m_instance, "vkCreateDebugUtilsMessengerEXT"));
            VK_CHECK(fn(ctx->m_instance, &dbg, nullptr, &ctx->m_messenger));
        }
        if (settings.createSurface) ctx->m_surface = settings.createSurface(ctx->m_instance);

        // Choose the device.
        uint32_t count = 0;
        VK_CHECK(vkEnumeratePhysicalDevices(ctx->m_instance, &count, nullptr));
        std::vector<VkPhysicalDevice> devices(count);
        VK_CHECK(vkEnumeratePhysicalDevices(ctx->m_instance, &count, devices.data()));
        const char* forced = std::getenv("VITRINE_DEVICE");
        std::string available;
        int bestRank = 1 << 30;
        for (VkPhysicalDevice pd : devices) {
            VkPhysicalDeviceProperties props;
            vkGetPhysicalDeviceProperties(pd, &props);
            available += std::string(available.empty() ? "" : ", ") + props.deviceName;
            if (props.apiVersion < VK_API_VERSION_1_3) continue;
            VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
            VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
            vkGetPhysicalDeviceFeatures2(pd, &f2);
            if (!f13.dynamicRendering || !f13.synchronization2) continue;
            uint32_t qn = 0;
            vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, nullptr);
            std::vector<VkQueueFamilyProperties> qf(qn);
            vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, qf.data());
            int family = -1;
            for (uint32_t i = 0; i < qn && family < 0; ++i) {
                if (!(qf[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
                VkBool32 present = VK_TRUE;
                if (ctx->m_surface) vkGetPhysicalDeviceSurfaceSupportKHR(pd, i, ctx->m_surface, &present);
                if (present) family = int(i);
            }
            if (family < 0) continue;
            if (forced && *forced && lower(props.deviceName).find(lower(forced)) == std::string::npos) continue;
            const int rank = typeRank(props.deviceType);
            if (rank < bestRank) {
                bestRank = rank;
                ctx->m_physical = pd;
                ctx->m_queueFamily = uint32_t(family);
                ctx->m_properties = props;
            }
        }
        if (!ctx->m_physical) {
            std::string why = forced && *forced ? std::string("no device matching VITRINE_DEVICE='") + forced + "'"
                                                : std::string("no Vulkan 1.3 device with dynamic rendering and synchronization2");
            return makeError(why + " (devices: " + (available.empty() ? "none" : available) + ")");
        }
        vkGetPhysicalDeviceMemoryProperties(ctx->m_physical, &ctx->m_memory);

        const float priority = 1.0f;
        VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qci.queueFamilyIndex = ctx->m_queueFamily;
        qci.queueCount = 1;
        qci.pQueuePriorities = &priority;
        VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        f13.dynamicRendering = VK_TRUE;
        f13.synchronization2 = VK_TRUE;
        // maintenance4 relaxes interface matching (a fullscreen vertex shader may write outputs that a
        // fragment shader does not read) where the device has it; lavapipe does.
        VkPhysicalDeviceVulkan13Features have13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        VkPhysicalDeviceFeatures2 have{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &have13};
        vkGetPhysicalDeviceFeatures2(ctx->m_physical, &have);
        f13.maintenance4 = have13.maintenance4;
        VkPhysicalDeviceFeatures supported{};
        vkGetPhysicalDeviceFeatures(ctx->m_physical, &supported);
        VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
        features.features.samplerAnisotropy = supported.samplerAnisotropy;
        features.features.fillModeNonSolid = supported.fillModeNonSolid;
        std::vector<const char*> devExt;
        if (settings.swapchain) devExt.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
        VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &qci;
        dci.enabledExtensionCount = uint32_t(devExt.size());
        dci.ppEnabledExtensionNames = devExt.data();
        VK_CHECK(vkCreateDevice(ctx->m_physical, &dci, nullptr, &ctx->m_device));
        vkGetDeviceQueue(ctx->m_device, ctx->m_queueFamily, 0, &ctx->m_queue);

        VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pci.queueFamilyIndex = ctx->m_queueFamily;
        VkCommandPool pool;
        VK_CHECK(vkCreateCommandPool(ctx->m_device, &pci, nullptr, &pool));
        ctx->m_pool = UniqueCommandPool(ctx->m_device, pool);
        VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        VkFence fence;
        VK_CHECK(vkCreateFence(ctx->m_device, &fci, nullptr, &fence));
        ctx->m_fence = UniqueFence(ctx->m_device, fence);
    } catch (const VulkanError& e) {
        return makeError(std::string("Vulkan initialisation failed: ") + e.what());
    }
    return ctx;
}

Context::~Context() {
    if (m_device) vkDeviceWaitIdle(m_device);
    m_fence.reset();
    m_pool.reset();
    if (m_device) vkDestroyDevice(m_device, nullptr);
    if (m_surface) vkDestroySurfaceKHR(m_instance, m_surface, nullptr);
    if (m_messenger) {
        auto fn = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        fn(m_instance, m_messenger, nullptr);
    }
    if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

uint32_t Context::memoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const {
    for (uint32_t i = 0; i < m_memory.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (m_memory.memoryTypes[i].propertyFlags & flags) == flags) return i;
    throw VulkanError(VK_ERROR_FEATURE_NOT_PRESENT, "no memory type with the required properties");
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = m_pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(m_device, &ai, &cmd));
    struct Free {
        VkDevice d;
        VkCommandPool p;
        VkCommandBuffer c;
        ~Free() { vkFreeCommandBuffers(d, p, 1, &c); }
    } guard{m_device, m_pool, cmd};
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkCommandBufferSubmitInfo cbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cbi.commandBuffer = cmd;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cbi;
    VkFence fence = m_fence;
    VK_CHECK(vkResetFences(m_device, 1, &fence));
    VK_CHECK(vkQueueSubmit2(m_queue, 1, &si, fence));
    VK_CHECK(vkWaitForFences(m_device, 1, &fence, VK_TRUE, UINT64_MAX));
}

} // namespace vitrine::vk
