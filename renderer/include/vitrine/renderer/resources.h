#pragma once
// Buffers and images with their own memory (one allocation each: scenes here have tens of resources,
// not thousands), uploads through a staging buffer, and synchronization2 layout barriers.
#include "vitrine/renderer/context.h"

#include <span>
#include <vector>

namespace vitrine::vk {

struct Buffer {
    UniqueBuffer buffer;
    UniqueMemory memory;
    VkDeviceSize size = 0;
    void* mapped = nullptr; // persistently mapped when host visible
};

// hostVisible: HOST_VISIBLE | HOST_COHERENT, mapped; otherwise DEVICE_LOCAL.
Buffer createBuffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible);
// A device-local buffer filled with `bytes` through a staging copy.
Buffer createBufferWithData(Context& ctx, const void* bytes, VkDeviceSize size, VkBufferUsageFlags usage);

struct Image {
    UniqueImage image;
    UniqueMemory memory;
    UniqueImageView view;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    uint32_t mipLevels = 1;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

uint32_t mipCount(uint32_t width, uint32_t height);

// Array layers of an image (cube maps, shadow-map arrays): how many, the image's create flags (e.g.
// CUBE_COMPATIBLE) and the type of the view over all of them.
struct ImageLayers {
    uint32_t count = 1;
    VkImageCreateFlags flags = 0;
    VkImageViewType viewType = VK_IMAGE_VIEW_TYPE_2D;
};

// A device-local 2D image, its memory and one view over every mip level and layer.
Image createImage(Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
                  uint32_t mipLevels = 1, VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT,
                  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT, const ImageLayers& layers = {});

// Uploads level 0 from tightly packed `pixels`, then fills the other levels with linear blits (a box-like
// filter; for sRGB formats the blit filters in linear light, Vulkan spec §20.5 "Image Copies with
// Scaling"). Leaves the image in SHADER_READ_ONLY_OPTIMAL.
void uploadImage(Context& ctx, Image& image, const void* pixels, size_t bytes);

// A layout transition of the given mip levels, over every array layer.
void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageLayout oldLayout, VkImageLayout newLayout,
                  VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT,
                  uint32_t baseMip = 0, uint32_t mipLevels = VK_REMAINING_MIP_LEVELS);

// Uploads every mip level from `levels` (tightly packed, level 0 first; as many as image.mipLevels).
// Leaves the image in SHADER_READ_ONLY_OPTIMAL.
void uploadImageLevels(Context& ctx, Image& image, const std::vector<std::vector<uint8_t>>& levels);

UniqueShaderModule createShaderModule(Context& ctx, std::span<const uint32_t> spirv);

} // namespace vitrine::vk
