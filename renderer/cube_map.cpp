// Cube-map upload (cube_map.h).
#include "cube_map.h"

#include "vitrine/renderer/vk_check.h"

#include <glm/gtc/packing.hpp>

#include <cstring>

namespace vitrine::render {

vk::Image uploadCubeMap(vk::Context& ctx, const std::vector<std::array<ImageData, 6>>& levels) {
    if (levels.empty()) throw vk::VulkanError(VK_ERROR_INITIALIZATION_FAILED, "cube map without levels");
    const uint32_t side = uint32_t(levels[0][0].width), mips = uint32_t(levels.size());
    vk::Image img = vk::createImage(ctx, side, side, VK_FORMAT_R16G16B16A16_SFLOAT, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                    mips, VK_IMAGE_ASPECT_COLOR_BIT, VK_SAMPLE_COUNT_1_BIT,
                                    {6, VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT, VK_IMAGE_VIEW_TYPE_CUBE});
    const VkImage image = img.image;

    // Half floats, level by level, face by face, into one staging buffer.
    size_t total = 0;
    for (uint32_t k = 0; k < mips; ++k) {
        const uint32_t n = std::max(1u, side >> k);
        for (const auto& f : levels[k])
            if (uint32_t(f.width) != n || uint32_t(f.height) != n || f.channels != 4 || f.type != PixelType::F32)
                throw vk::VulkanError(VK_ERROR_INITIALIZATION_FAILED, "cube map level " + std::to_string(k) + " is not " +
                                                                          std::to_string(n) + "x" + std::to_string(n) + " RGBA F32");
        total += size_t(n) * n * 8 * 6;
    }
    vk::Buffer staging = vk::createBuffer(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    std::vector<VkBufferImageCopy> copies;
    auto* dst = static_cast<uint8_t*>(staging.mapped);
    size_t offset = 0;
    for (uint32_t k = 0; k < mips; ++k)
        for (uint32_t f = 0; f < 6; ++f) {
            const ImageData& face = levels[k][f];
            const auto* src = reinterpret_cast<const float*>(face.bytes.data());
            const size_t count = size_t(face.width) * face.height * 4;
            for (size_t i = 0; i < count; ++i) {
                const uint16_t h = glm::packHalf1x16(src[i]);
                std::memcpy(dst + offset + i * 2, &h, 2);
            }
            VkBufferImageCopy c{};
            c.bufferOffset = offset;
            c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, k, f, 1};
            c.imageExtent = {uint32_t(face.width), uint32_t(face.height), 1};
            copies.push_back(c);
            offset += count * 2;
        }
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        vk::imageBarrier(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        vkCmdCopyBufferToImage(cmd, staging.buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(copies.size()), copies.data());
        vk::imageBarrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    });
    return img;
}

} // namespace vitrine::render
