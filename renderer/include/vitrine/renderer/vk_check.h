#pragma once
// VK_CHECK stays on in release builds: a failed call throws VulkanError with file:line,
// the call and the VkResult. VulkanError never leaves the renderer: every public renderer entry point
// catches it and returns a Result. Expected results (SUBOPTIMAL, OUT_OF_DATE) are handled at the call.
#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace vitrine::vk {

const char* resultName(VkResult r);

class VulkanError : public std::runtime_error {
public:
    VulkanError(VkResult r, const std::string& what) : std::runtime_error(what), result(r) {}
    VkResult result;
};

[[noreturn]] void throwVkError(VkResult r, const char* call, const char* file, int line);

} // namespace vitrine::vk

#define VK_CHECK(call)                                                                                            \
    do {                                                                                                          \
        VkResult vk_check_result_ = (call);                                                                       \
        if (vk_check_result_ < 0) ::vitrine::vk::throwVkError(vk_check_result_, #call, __FILE__, __LINE__);       \
    } while (0)
