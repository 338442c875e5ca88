// Screen-space subsurface scattering: the frame's subsurface targets and the two blur passes
// (shaders/sss.frag.glsl; which materials scatter and how wide: shaders/subsurface.glsl).
// The scene pass writes the diffuse light of scattering materials into sssDiffuse (through sssMsaa
// when multisampled) instead of hdr. Pass 0 blurs it along x into sssTemp; pass 1 blurs that along y
// and adds the result onto hdr (ONE + ONE), discarding pixels that do not scatter, so those keep the
// scene pass's values bit for bit.
#include "scene_renderer_impl.h"

#include "vitrine/renderer/vk_check.h"

namespace vitrine::render {

void SceneRenderer::Impl::createSubsurfaceTargets(FrameResources::Impl& f) const {
    const VkExtent2D e = f.extent;
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    f.sssDiffuse = vk::createImage(ctx, e.width, e.height, hdrFormat, usage);
    f.sssTemp = vk::createImage(ctx, e.width, e.height, hdrFormat, usage);
    if (samples != VK_SAMPLE_COUNT_1_BIT)
        f.sssMsaa = vk::createImage(ctx, e.width, e.height, hdrFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, 1,
                                    VK_IMAGE_ASPECT_COLOR_BIT, samples);
    VkDescriptorSetLayout layouts[2] = {tonemapLayout, tonemapLayout};
    VkDescriptorSet sets[2];
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = f.pool;
    ai.descriptorSetCount = 2;
    ai.pSetLayouts = layouts;
    VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &ai, sets));
    f.sssDiffuseSet = sets[0];
    f.sssTempSet = sets[1];
    const VkDescriptorImageInfo ii[2] = {{clampSampler, f.sssDiffuse.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
                                         {clampSampler, f.sssTemp.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}};
    VkWriteDescriptorSet w[2];
    for (int k = 0; k < 2; ++k) {
        w[k] = VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w[k].dstSet = sets[k];
        w[k].descriptorCount = 1;
        w[k].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w[k].pImageInfo = &ii[k];
    }
    vkUpdateDescriptorSets(ctx.device(), 2, w, 0, nullptr);
}

void SceneRenderer::Impl::recordSubsurface(VkCommandBuffer cmd, const FrameResources::Impl& f) const {
    using namespace vk;
    imageBarrier(cmd, f.sssDiffuse.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    imageBarrier(cmd, f.sssTemp.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    fullscreenPass(cmd, f.sssTemp.view, f.extent, sssBlur, tonemapPipelineLayout, f.sssDiffuseSet, glm::vec4(1, 0, 0, 0), false);
    imageBarrier(cmd, f.sssTemp.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    // hdr was written by the scene pass (resolve) just before: order the additive pass after it.
    imageBarrier(cmd, f.hdr.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    fullscreenPass(cmd, f.hdr.view, f.extent, sssComposite, tonemapPipelineLayout, f.sssTempSet, glm::vec4(0, 1, 1, 0), true);
}

} // namespace vitrine::render
