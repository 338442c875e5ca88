#pragma once
// A Vulkan swapchain for the viewer window (VK_KHR_swapchain), recreated on resize and when the
// presentation engine reports it out of date.
//
// Format: B8G8R8A8_UNORM or R8G8B8A8_UNORM (SRGB_NONLINEAR colour space). The images are UNORM on
// purpose: the output pass writes the exact IEC 61966-2-1 encoding in the shader, as it does into
// renderToImage's R8G8B8A8_UNORM image, so a swapchain image holds the same bytes as a png8 render.
// Present mode: FIFO (vsync) by default; without vsync MAILBOX, else IMMEDIATE, else FIFO.
// Images are created with TRANSFER_SRC usage where the surface allows it, for screenshots.
#include "vitrine/renderer/context.h"
#include "vitrine/result.h"

#include <memory>
#include <vector>

namespace vitrine::render {

class Swapchain {
public:
    // framebuffer: the window's framebuffer size in pixels (used when the surface leaves the extent to
    // the application). `previous` (may be null) is handed to the driver as oldSwapchain.
    // Errors: no supported UNORM format, a zero-sized surface (the window is minimised), Vulkan errors.
    static Result<std::unique_ptr<Swapchain>> create(vk::Context& ctx, VkExtent2D framebuffer, bool vsync,
                                                     const Swapchain* previous = nullptr);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    VkSwapchainKHR handle() const { return m_swapchain; }
    VkFormat format() const { return m_format; }
    VkExtent2D extent() const { return m_extent; }
    VkPresentModeKHR presentMode() const { return m_presentMode; }
    bool readable() const { return m_readable; } // TRANSFER_SRC usage: screenshots can copy from it
    size_t imageCount() const { return m_images.size(); }
    VkImage image(size_t i) const { return m_images[i]; }
    VkImageView view(size_t i) const { return m_views[i]; }
    // Signalled when image i's frame is rendered; the present waits on it (one per image, so that a
    // semaphore is never re-signalled while a present may still wait on it).
    VkSemaphore renderDone(size_t i) const { return m_renderDone[i]; }

private:
    Swapchain() = default;
    vk::Context* m_ctx = nullptr;
    VkSwapchainKHR m_swapchain = VK_NULL_HANDLE;
    VkFormat m_format = VK_FORMAT_UNDEFINED;
    VkExtent2D m_extent{};
    VkPresentModeKHR m_presentMode = VK_PRESENT_MODE_FIFO_KHR;
    bool m_readable = false;
    std::vector<VkImage> m_images;
    std::vector<vk::UniqueImageView> m_views;
    std::vector<vk::UniqueSemaphore> m_renderDone;
};

const char* presentModeName(VkPresentModeKHR mode);

} // namespace vitrine::render
