#pragma once
// Private state of SceneRenderer, shared by gpu_scene.cpp (uploads) and scene_renderer.cpp (frames).
#include "vitrine/renderer/scene_renderer.h"

#include "../shaders/shared_types.h"

#include <map>

namespace vitrine::render {

struct Vertex {
    glm::vec3 position; // mm (the draw's model matrix scales to metres)
    glm::vec3 normal;
    glm::vec4 tangent;
    glm::vec2 uv0;
    glm::vec2 uv1;
    glm::vec4 color;
};

struct GpuPrimitive {
    vk::Buffer vertices;
    vk::Buffer indices;
    uint32_t indexCount = 0;
    int material = 0; // index into materials (the default material is last)
};

struct GpuMaterial {
    vk::Buffer uniforms;
    VkDescriptorSet set = VK_NULL_HANDLE;
    bool blend = false;
    bool doubleSided = false;
};

struct Draw {
    const GpuPrimitive* primitive;
    gpu::DrawPush push; // object (mm) -> world (m) and its normal matrix, computed once at upload
};

struct FrameResources::Impl {
    VkExtent2D extent{};
    vk::Image hdr;   // resolved scene radiance, sampled by the output pass
    vk::Image msaa;  // the multisampled colour target (when samples > 1)
    vk::Image depth;
    vk::UniqueDescriptorPool pool;
    VkDescriptorSet hdrSet = VK_NULL_HANDLE; // tonemapLayout: binding 0 = hdr
    // Subsurface scattering (subsurface_pass.cpp): the scene pass's second colour attachment (diffuse
    // light of scattering materials; multisampled when samples > 1, resolved into sssDiffuse) and the
    // blur's intermediate; each sampled through a tonemapLayout set.
    vk::Image sssMsaa, sssDiffuse, sssTemp;
    VkDescriptorSet sssDiffuseSet = VK_NULL_HANDLE, sssTempSet = VK_NULL_HANDLE;
};

struct SceneRenderer::Impl {
    vk::Context& ctx;
    explicit Impl(vk::Context& c) : ctx(c) {}

    // Scene resources (gpu_scene.cpp).
    std::vector<std::vector<GpuPrimitive>> meshes;
    std::vector<GpuMaterial> materials;
    std::map<std::pair<int, bool>, vk::Image> textures; // (image index, sRGB) -> uploaded image
    std::vector<vk::UniqueSampler> samplers;            // one per asset sampler, then the default
    vk::Image white, flatNormal, envMap, envCube, dfgLut, shadowMap; // envMap: lat-long background; envCube: GGX-prefiltered
    vk::UniqueSampler clampSampler, envSampler, shadowSampler;
    std::vector<vk::UniqueImageView> shadowLayers; // shadowMap is a depth array (shadow_caster.h); one view per layer
    std::vector<Draw> draws;
    std::vector<gpu::GpuLight> sceneLights;
    EnvironmentData environment;
    SceneFraming framing;
    bool defaultLighting = false;
    RenderSettings uploadSettings; // what create() was given: sampler anisotropy, parallax (gpu_scene.cpp)

    vk::UniqueDescriptorSetLayout frameLayout, materialLayout, tonemapLayout;
    vk::UniqueDescriptorPool pool;
    VkDescriptorSet frameSet = VK_NULL_HANDLE;
    vk::Buffer frameUniforms;

    // Pipelines (scene_renderer.cpp).
    vk::UniquePipelineLayout sceneLayout, tonemapPipelineLayout;
    vk::UniquePipeline sky, opaque, blended, shadow;
    vk::UniquePipeline wire; // opaque in VK_POLYGON_MODE_LINE; null without fillModeNonSolid
    vk::UniquePipeline sssBlur, sssComposite; // sss.frag: pass 0 into sssTemp, pass 1 added onto hdr
    bool anySubsurface = false; // a material scatters (subsurfaceMaterial in subsurface.glsl): set by upload
    ChannelView channelView = ChannelView::Shaded;
    std::map<VkFormat, vk::UniquePipeline> tonemap;
    VkFormat hdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_4_BIT; // MSAA of the scene pass (4x, or 1x where unsupported)
    static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

    void upload(const asset::Scene& scene);
    void createLayouts(size_t materialCount);
    void createPipelines();
    VkPipeline tonemapPipeline(VkFormat format);
    gpu::FrameUniforms frameUniformsFor(const RenderSettings& settings, const CameraState& cam) const;
    // Pushes the draw's transforms, binds its buffers and draws it.
    // shadowLayer: the shadow-array layer (DrawPush::shadowLayer.x) in the shadow pass.
    void recordDraw(VkCommandBuffer cmd, const Draw& draw, int shadowLayer = 0) const;
    // Renders the layers of the shadow array that u's casters use and leaves the array ready for sampling.
    void recordShadows(VkCommandBuffer cmd, const gpu::FrameUniforms& u) const;
    // Records sky + meshes into `color`/`depth` (multisampled when samples > 1, then resolved into
    // `resolve`; all in attachment layouts).
    void recordScene(VkCommandBuffer cmd, VkImageView color, VkImageView resolve, VkImageView depth, VkExtent2D extent,
                     FrameStats* stats, VkImageView sssColor, VkImageView sssResolve) const;
    // The two blur passes of the subsurface target, adding the result onto f.hdr (subsurface_pass.cpp).
    // Expects f.sssDiffuse and f.hdr in COLOR_ATTACHMENT_OPTIMAL after the scene pass.
    void recordSubsurface(VkCommandBuffer cmd, const FrameResources::Impl& f) const;
    // Creates frame f's subsurface images and descriptor sets from f.pool (subsurface_pass.cpp).
    void createSubsurfaceTargets(FrameResources::Impl& f) const;
    // Writes `u` into frameUniforms inside the command buffer, ordered after earlier frames' reads.
    void recordUniforms(VkCommandBuffer cmd, const gpu::FrameUniforms& u) const;
    void recordOutput(VkCommandBuffer cmd, VkDescriptorSet hdrSet, VkImageView target, VkFormat format, VkExtent2D extent,
                      const RenderSettings& settings) const;
};

// One full-screen triangle into `target` (dynamic rendering, one colour attachment kept or, without
// `load`, overwritten): `pipeline` with `source` bound as set 0 and `push` as its fragment push
// constant. The tone-mapping output and the subsurface blur passes (scene_renderer.cpp).
void fullscreenPass(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, VkPipeline pipeline, VkPipelineLayout layout,
                    VkDescriptorSet source, const glm::vec4& push, bool load);

} // namespace vitrine::render
