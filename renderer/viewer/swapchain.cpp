// Swapchain creation (Vulkan spec §34.10 "WSI Swapchain"); see swapchain.h.
#include "vitrine/renderer/swapchain.h"

#include "vitrine/renderer/vk_check.h"

#include <algorithm>

namespace vitrine::render {

const char* presentModeName(VkPresentModeKHR mode) {
    switch (mode) {
    case VK_PRESENT_MODE_FIFO_KHR: return "FIFO";
    case VK_PRESENT_MODE_MAILBOX_KHR: return "MAILBOX";
    case VK_PRESENT_MODE_IMMEDIATE_KHR: return "IMMEDIATE";
    case VK_PRESENT_MODE_FIFO_RELAXED_KHR: return "FIFO_RELAXED";
    default: return "other";
    }
}

Result<std::unique_ptr<Swapchain>> Swapchain::create(vk::Context& ctx, VkExtent2D framebuffer, bool vsync,
                                                     const Swapchain* previous) {
    VkSurfaceKHR surface = ctx.surface();
    if (!surface) return makeError("swapchain: the context has no window surface");
    std::unique_ptr<Swapchain> sc(new Swapchain());
    sc->m_ctx = &ctx;
    try {
        VkPhysicalDevice pd = ctx.physicalDevice();
        VkSurfaceCapabilitiesKHR caps;
        VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(pd, surface, &caps));
        uint32_t n = 0;
        VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &n, nullptr));
        std::vector<VkSurfaceFormatKHR> formats(n);
        VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &n, formats.data()));
        VkSurfaceFormatKHR chosen{VK_FORMAT_UNDEFINED, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR};
        for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM}) {
            for (const auto& f : formats)
                if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) chosen = f;
            if (chosen.format != VK_FORMAT_UNDEFINED) break;
        }
        if (chosen.format == VK_FORMAT_UNDEFINED)
            return makeError("swapchain: the surface offers neither B8G8R8A8_UNORM nor R8G8B8A8_UNORM in the sRGB colour space");

        VkExtent2D extent = caps.currentExtent;
        if (extent.width == 0xFFFFFFFFu) { // the application chooses (Vulkan spec: VkSurfaceCapabilitiesKHR)
            extent.width = std::clamp(framebuffer.width, caps.minImageExtent.width, caps.maxImageExtent.width);
            extent.height = std::clamp(framebuffer.height, caps.minImageExtent.height, caps.maxImageExtent.height);
        }
        if (extent.width == 0 || extent.height == 0) return makeError("swapchain: the surface has zero size (minimised window)");

        n = 0;
        VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface, &n, nullptr));
        std::vector<VkPresentModeKHR> modes(n);
        VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface, &n, modes.data()));
        auto has = [&](VkPresentModeKHR m) { return std::find(modes.begin(), modes.end(), m) != modes.end(); };
        VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR; // the one mode every implementation has
        if (!vsync) {
            if (has(VK_PRESENT_MODE_MAILBOX_KHR)) mode = VK_PRESENT_MODE_MAILBOX_KHR;
            else if (has(VK_PRESENT_MODE_IMMEDIATE_KHR)) mode = VK_PRESENT_MODE_IMMEDIATE_KHR;
        }

        uint32_t images = std::max(caps.minImageCount + 1, 3u);
        if (caps.maxImageCount > 0) images = std::min(images, caps.maxImageCount);
        sc->m_readable = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

        VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
        ci.surface = surface;
        ci.minImageCount = images;
        ci.imageFormat = chosen.format;
        ci.imageColorSpace = chosen.colorSpace;
        ci.imageExtent = extent;
        ci.imageArrayLayers = 1;
        ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | (sc->m_readable ? VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT) : VkImageUsageFlags(0));
        ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
        ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR) ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                                                                                             : caps.currentTransform;
        ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                                ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                                : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
        ci.presentMode = mode;
        ci.clipped = VK_TRUE;
        ci.oldSwapchain = previous ? previous->m_swapchain : VK_NULL_HANDLE;
        VK_CHECK(vkCreateSwapchainKHR(ctx.device(), &ci, nullptr, &sc->m_swapchain));
        sc->m_format = chosen.format;
        sc->m_extent = extent;
        sc->m_presentMode = mode;

        n = 0;
        VK_CHECK(vkGetSwapchainImagesKHR(ctx.device(), sc->m_swapchain, &n, nullptr));
        sc->m_images.resize(n);
        VK_CHECK(vkGetSwapchainImagesKHR(ctx.device(), sc->m_swapchain, &n, sc->m_images.data()));
        for (VkImage img : sc->m_images) {
            VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
            vi.image = img;
            vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
            vi.format = chosen.format;
            vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            VkImageView v;
            VK_CHECK(vkCreateImageView(ctx.device(), &vi, nullptr, &v));
            sc->m_views.emplace_back(ctx.device(), v);
            VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
            VkSemaphore s;
            VK_CHECK(vkCreateSemaphore(ctx.device(), &si, nullptr, &s));
            sc->m_renderDone.emplace_back(ctx.device(), s);
        }
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("swapchain: ") + e.what());
    }
    return sc;
}

Swapchain::~Swapchain() {
    m_views.clear();
    m_renderDone.clear();
    if (m_swapchain) vkDestroySwapchainKHR(m_ctx->device(), m_swapchain, nullptr);
}

} // namespace vitrine::render
