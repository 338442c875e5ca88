#pragma once
// The one Vulkan context (instance, device, graphics queue), passed by reference; no globals.
//
// Device choice: a discrete GPU, else an integrated one, else any other (lavapipe is a CPU device);
// VITRINE_DEVICE=substring forces the device whose name contains it (case-insensitive).
// Requires Vulkan 1.3 with dynamicRendering and synchronization2.
//
// Validation: the Khronos validation layer is enabled in debug builds, when VITRINE_VALIDATION=1
// (the tests set it), or when ContextSettings::validation is true. Every warning or error it reports is
// printed and counted; validationMessages() lets tests and the CLI fail on any.
#include "vitrine/renderer/handles.h"
#include "vitrine/result.h"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace vitrine::vk {

struct ContextSettings {
    bool validation = false;                     // OR-ed with the debug build and VITRINE_VALIDATION=1
    std::vector<const char*> instanceExtensions; // e.g. what glfwGetRequiredInstanceExtensions returns
    bool swapchain = false;                      // enable VK_KHR_swapchain on the device
    // Optional: the device must be able to present to this surface, created from the instance.
    std::function<VkSurfaceKHR(VkInstance)> createSurface;
};

class Context {
public:
    static Result<std::unique_ptr<Context>> create(const ContextSettings& settings = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return m_instance; }
    VkPhysicalDevice physicalDevice() const { return m_physical; }
    VkDevice device() const { return m_device; }
    VkQueue queue() const { return m_queue; }
    uint32_t queueFamily() const { return m_queueFamily; }
    VkSurfaceKHR surface() const { return m_surface; }
    const VkPhysicalDeviceProperties& properties() const { return m_properties; }
    std::string deviceName() const { return m_properties.deviceName; }
    bool validationEnabled() const { return m_validation; }

    // Warnings and errors reported by the validation layer since creation.
    int validationMessages() const { return m_messages.load(); }
    std::vector<std::string> validationLog() const;

    uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const;

    // Records with `record`, submits, waits. For uploads and offscreen frames.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record);

private:
    Context() = default;
    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                                        const VkDebugUtilsMessengerCallbackDataEXT*, void*);

    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
    VkSurfaceKHR m_surface = VK_NULL_HANDLE;
    VkPhysicalDevice m_physical = VK_NULL_HANDLE;
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueue m_queue = VK_NULL_HANDLE;
    uint32_t m_queueFamily = 0;
    VkPhysicalDeviceProperties m_properties{};
    VkPhysicalDeviceMemoryProperties m_memory{};
    bool m_validation = false;
    UniqueCommandPool m_pool;
    UniqueFence m_fence;
    std::atomic<int> m_messages{0};
    mutable std::mutex m_logMutex;
    std::vector<std::string> m_log;
};

} // namespace vitrine::vk
