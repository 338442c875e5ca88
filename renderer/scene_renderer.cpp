// Pipelines and frames of the one render path (see scene_renderer.h).
#include "scene_renderer_impl.h"
#include "shadow_caster.h"

#include "vitrine/renderer/vk_check.h"
#include "vitrine/shaders.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>

namespace vitrine::render {
namespace {

struct PipelineDesc {
    VkShaderModule vert, frag;
    VkPipelineLayout layout;
    VkFormat colorFormat;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
    bool vertexInput = false;
    bool depthTest = false, depthWrite = false, blend = false;
    bool depthBias = false; // shadow maps: slope-scaled bias against acne
    bool positionOnly = false; // the depth-only vertex shader reads only the position
    bool wireframe = false;    // VK_POLYGON_MODE_LINE (the viewer's wireframe view; needs fillModeNonSolid)
    uint32_t colorAttachments = 1; // the scene pass: 2 (hdr and the subsurface target, both colorFormat, same blend)
    bool additive = false;     // ONE + ONE (the subsurface pass adding its blur onto the hdr target)
};

vk::UniquePipeline createPipeline(vk::Context& ctx, const PipelineDesc& d) {
    VkPipelineShaderStageCreateInfo stages[2]{{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                              {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = d.vert;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = d.frag;
    stages[1].pName = "main";
    const bool depthOnly = d.frag == VK_NULL_HANDLE;

    VkVertexInputBindingDescription binding{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    const VkVertexInputAttributeDescription attrs[] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
        {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, tangent)},
        {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv0)},
        {4, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv1)},
        {5, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, color)}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    if (d.vertexInput) {
        vi.vertexBindingDescriptionCount = 1;
        vi.pVertexBindingDescriptions = &binding;
        vi.vertexAttributeDescriptionCount = d.positionOnly ? 1u : uint32_t(std::size(attrs));
        vi.pVertexAttributeDescriptions = attrs;
    }
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = d.wireframe ? VK_POLYGON_MODE_LINE : VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE; // dynamic (Vulkan 1.3 core) for mesh pipelines
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE; // glTF 2.0 §3.7.2.1
    rs.lineWidth = 1.0f;
    if (d.depthBias) {
        rs.depthBiasEnable = VK_TRUE;
        rs.depthBiasConstantFactor = 1.0f;
        rs.depthBiasSlopeFactor = 1.5f;
    }
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = d.samples;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = d.depthTest;
    ds.depthWriteEnable = d.depthWrite;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    VkPipelineColorBlendAttachmentState att{};
    att.colorWriteMask = 0xF;
    if (d.blend) { // premultiplied "over" in linear light (glTF alphaMode BLEND)
        att.blendEnable = VK_TRUE;
        att.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
        att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        att.colorBlendOp = VK_BLEND_OP_ADD;
        att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
        att.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    if (d.additive) {
        att.blendEnable = VK_TRUE;
        att.srcColorBlendFactor = att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
        att.srcAlphaBlendFactor = att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
        att.colorBlendOp = att.alphaBlendOp = VK_BLEND_OP_ADD;
    }
    // Identical states for every attachment (no independentBlend needed): the subsurface target's
    // alpha is 0 wherever a blended material draws, so "over" leaves it unchanged there.
    const VkPipelineColorBlendAttachmentState atts[2] = {att, att};
    const VkFormat formats[2] = {d.colorFormat, d.colorFormat};
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = depthOnly ? 0 : d.colorAttachments;
    cb.pAttachments = atts;
    std::vector<VkDynamicState> dyn = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    if (d.vertexInput) dyn.push_back(VK_DYNAMIC_STATE_CULL_MODE);
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dy.dynamicStateCount = uint32_t(dyn.size());
    dy.pDynamicStates = dyn.data();
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = depthOnly ? 0 : d.colorAttachments;
    rendering.pColorAttachmentFormats = formats;
    rendering.depthAttachmentFormat = d.depthFormat;

    VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    ci.stageCount = depthOnly ? 1 : 2;
    ci.pStages = stages;
    ci.pVertexInputState = &vi;
    ci.pInputAssemblyState = &ia;
    ci.pViewportState = &vp;
    ci.pRasterizationState = &rs;
    ci.pMultisampleState = &ms;
    ci.pDepthStencilState = &ds;
    ci.pColorBlendState = &cb;
    ci.pDynamicState = &dy;
    ci.layout = d.layout;
    VkPipeline p;
    VK_CHECK(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p));
    return vk::UniquePipeline(ctx.device(), p);
}

void setViewport(VkCommandBuffer cmd, VkExtent2D e) {
    VkViewport v{0, 0, float(e.width), float(e.height), 0.0f, 1.0f};
    VkRect2D s{{0, 0}, e};
    vkCmdSetViewport(cmd, 0, 1, &v);
    vkCmdSetScissor(cmd, 0, 1, &s);
}

bool supportsBlendedAttachment(vk::Context& ctx, VkFormat f) {
    VkFormatProperties p;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), f, &p);
    return p.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT;
}

VkFormat outputFormat(OutputFormat f) {
    switch (f) {
    case OutputFormat::Png16: return VK_FORMAT_R16G16B16A16_UNORM;
    case OutputFormat::Exr: return VK_FORMAT_R32G32B32A32_SFLOAT;
    default: return VK_FORMAT_R8G8B8A8_UNORM;
    }
}

} // namespace

void SceneRenderer::Impl::createPipelines() {
    VkDevice d = ctx.device();
    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(gpu::DrawPush)};
    static_assert(sizeof(gpu::DrawPush) <= 128, "lavapipe allows 128 bytes of push constants");
    VkDescriptorSetLayout sets[2] = {frameLayout, materialLayout};
    VkPipelineLayoutCreateInfo li{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    li.setLayoutCount = 2;
    li.pSetLayouts = sets;
    li.pushConstantRangeCount = 1;
    li.pPushConstantRanges = &push;
    VkPipelineLayout l;
    VK_CHECK(vkCreatePipelineLayout(d, &li, nullptr, &l));
    sceneLayout = vk::UniquePipelineLayout(d, l);

    VkPushConstantRange tpush{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(glm::vec4)};
    VkPipelineLayoutCreateInfo tli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    tli.setLayoutCount = 1;
    tli.pSetLayouts = tonemapLayout.ptr();
    tli.pushConstantRangeCount = 1;
    tli.pPushConstantRanges = &tpush;
    VK_CHECK(vkCreatePipelineLayout(d, &tli, nullptr, &l));
    tonemapPipelineLayout = vk::UniquePipelineLayout(d, l);

    auto fullscreen = vk::createShaderModule(ctx, shaders::spirv("fullscreen.vert"));
    auto skyFrag = vk::createShaderModule(ctx, shaders::spirv("sky.frag"));
    auto meshVert = vk::createShaderModule(ctx, shaders::spirv("mesh.vert"));
    auto meshFrag = vk::createShaderModule(ctx, shaders::spirv("mesh.frag"));
    auto scenePass = [](PipelineDesc p) { // hdr + the subsurface target (mesh.frag's outDiffuse)
        p.colorAttachments = 2;
        return p;
    };
    sky = createPipeline(ctx, scenePass({fullscreen, skyFrag, sceneLayout, hdrFormat, kDepthFormat, samples}));
    opaque = createPipeline(ctx, scenePass({meshVert, meshFrag, sceneLayout, hdrFormat, kDepthFormat, samples, true, true, true, false}));
    blended = createPipeline(ctx, scenePass({meshVert, meshFrag, sceneLayout, hdrFormat, kDepthFormat, samples, true, true, false, true}));
    auto sssFrag = vk::createShaderModule(ctx, shaders::spirv("sss.frag"));
    sssBlur = createPipeline(ctx, {fullscreen, sssFrag, tonemapPipelineLayout, hdrFormat});
    PipelineDesc composite{fullscreen, sssFrag, tonemapPipelineLayout, hdrFormat};
    composite.additive = true;
    sssComposite = createPipeline(ctx, composite);
    VkPhysicalDeviceFeatures features{};
    vkGetPhysicalDeviceFeatures(ctx.physicalDevice(), &features);
    if (features.fillModeNonSolid) { // context.cpp enables it where the device has it
        PipelineDesc w{meshVert, meshFrag, sceneLayout, hdrFormat, kDepthFormat, samples, true, true, true, false};
        w.wireframe = true;
        wire = createPipeline(ctx, scenePass(w));
    }
    auto shadowVert = vk::createShaderModule(ctx, shaders::spirv("shadow.vert"));
    shadow = createPipeline(ctx, {shadowVert, VK_NULL_HANDLE, sceneLayout, VK_FORMAT_UNDEFINED, kDepthFormat,
                                  VK_SAMPLE_COUNT_1_BIT, true, true, true, false, true, true});
}

VkPipeline SceneRenderer::Impl::tonemapPipeline(VkFormat format) {
    auto it = tonemap.find(format);
    if (it != tonemap.end()) return it->second;
    auto fullscreen = vk::createShaderModule(ctx, shaders::spirv("fullscreen.vert"));
    auto frag = vk::createShaderModule(ctx, shaders::spirv("tonemap.frag"));
    auto p = createPipeline(ctx, {fullscreen, frag, tonemapPipelineLayout, format});
    return tonemap.emplace(format, std::move(p)).first->second;
}

gpu::FrameUniforms SceneRenderer::Impl::frameUniformsFor(const RenderSettings& settings, const CameraState& cam) const {
    gpu::FrameUniforms u{};
    u.viewProj = cam.projection * cam.view;
    u.invViewProj = glm::inverse(u.viewProj);
    u.cameraPosition = glm::vec4(cam.position, cam.orthographic ? 1.0f : 0.0f);
    u.cameraForward = glm::vec4(cam.forward, 0.0f);
    u.env = glm::vec4(float(environment.mode), environment.intensity, environment.rotation,
                      environment.mode == gpu::kEnvMap ? float(envCube.mipLevels) : 1.0f);
    u.envColor = glm::vec4(environment.uniformRadiance, 1.0f);
    for (int k = 0; k < 9; ++k) u.sh[k] = glm::vec4(environment.sh[size_t(k)], 0.0f);
    u.outputParams = glm::vec4(exposureScale(settings), 0.0f, 0.0f, 0.0f);
    std::vector<gpu::GpuLight> lights = sceneLights;
    for (const auto& l : settings.lights) {
        gpu::GpuLight g{};
        g.positionType = glm::vec4(0.0f, 0.0f, 0.0f, float(gpu::kLightDirectional));
        g.directionRange = glm::vec4(glm::normalize(l.direction), 0.0f);
        g.colorIntensity = glm::vec4(l.color, l.lux);
        lights.push_back(g);
    }
    if (defaultLighting) { // key light from the camera's upper left (render_settings.h)
        const glm::mat3 camToWorld = glm::transpose(glm::mat3(cam.view));
        const glm::vec3 dir = glm::normalize(camToWorld * glm::vec3(0.5f, -0.6f, -1.0f));
        gpu::GpuLight g{};
        g.positionType = glm::vec4(0.0f, 0.0f, 0.0f, float(gpu::kLightDirectional));
        g.directionRange = glm::vec4(dir, 0.0f);
        g.colorIntensity = glm::vec4(1.0f, 1.0f, 1.0f, kDefaultKeyLux);
        lights.push_back(g);
    }
    const size_t n = std::min(lights.size(), size_t(gpu::kMaxLights));
    for (size_t i = 0; i < n; ++i) u.lights[i] = lights[i];
    u.counts = glm::ivec4(int(n), -1, channelView == ChannelView::Wireframe ? gpu::kViewShaded : int(channelView), 0);
    setupShadowCaster(u, lights, n, framing); // shadow_caster.h: which light casts, and its projection
    return u;
}

void SceneRenderer::Impl::recordDraw(VkCommandBuffer cmd, const Draw& draw, int shadowLayer) const {
    gpu::DrawPush push = draw.push;
    push.shadowLayer = glm::ivec4(shadowLayer, 0, 0, 0);
    vkCmdPushConstants(cmd, sceneLayout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
    VkDeviceSize offset = 0;
    VkBuffer vb = draw.primitive->vertices.buffer;
    vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
    vkCmdBindIndexBuffer(cmd, draw.primitive->indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, draw.primitive->indexCount, 1, 0, 0, 0);
}

void SceneRenderer::Impl::recordShadows(VkCommandBuffer cmd, const gpu::FrameUniforms& u) const {
    vk::imageBarrier(cmd, shadowMap.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                     VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                     VK_IMAGE_ASPECT_DEPTH_BIT);
    // Layers no caster uses are never sampled (mesh.frag reads only the casters' layers).
    const int layers = shadowLayersUsed(u);
    for (int layer = 0; layer < layers; ++layer) {
        VkRenderingAttachmentInfo dep{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        dep.imageView = shadowLayers[size_t(layer)];
        dep.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
        dep.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        dep.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        dep.clearValue.depthStencil = {1.0f, 0};
        const VkExtent2D extent{uint32_t(gpu::kShadowMapSize), uint32_t(gpu::kShadowMapSize)};
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, extent};
        ri.layerCount = 1;
        ri.pDepthAttachment = &dep;
        vkCmdBeginRendering(cmd, &ri);
        setViewport(cmd, extent);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sceneLayout, 0, 1, &frameSet, 0, nullptr);
        vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE); // scans are often open: both sides cast
        for (const Draw& draw : draws) {
            if (materials[size_t(draw.primitive->material)].blend) continue; // blended surfaces cast no shadow
            recordDraw(cmd, draw, layer);
        }
        vkCmdEndRendering(cmd);
    }
    vk::imageBarrier(cmd, shadowMap.image, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL,
                     VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
}

void SceneRenderer::Impl::recordScene(VkCommandBuffer cmd, VkImageView colorView, VkImageView resolve, VkImageView depth,
                                      VkExtent2D extent, FrameStats* stats, VkImageView sssColor, VkImageView sssResolve) const {
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = colorView;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    if (samples != VK_SAMPLE_COUNT_1_BIT) { // box-filter resolve of the scene radiance (linear light)
        color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        color.resolveImageView = resolve;
        color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    }
    VkRenderingAttachmentInfo colors[2] = {color, color}; // [1]: the subsurface target, cleared to 0
    colors[1].imageView = sssColor;
    colors[1].resolveImageView = samples != VK_SAMPLE_COUNT_1_BIT ? sssResolve : VK_NULL_HANDLE;
    VkRenderingAttachmentInfo dep{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    dep.imageView = depth;
    dep.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    dep.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    dep.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    dep.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, extent};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 2;
    ri.pColorAttachments = colors;
    ri.pDepthAttachment = &dep;
    vkCmdBeginRendering(cmd, &ri);
    setViewport(cmd, extent);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sceneLayout, 0, 1, &frameSet, 0, nullptr);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sky);
    vkCmdDraw(cmd, 3, 1, 0, 0);

    for (int pass = 0; pass < 2; ++pass) { // opaque and masked first, then blended
        const bool lines = channelView == ChannelView::Wireframe && wire;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lines ? wire : pass == 0 ? opaque : blended);
        for (const Draw& draw : draws) {
            const GpuMaterial& mat = materials[size_t(draw.primitive->material)];
            if (mat.blend != (pass == 1)) continue;
            vkCmdSetCullMode(cmd, mat.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, sceneLayout, 1, 1, &mat.set, 0, nullptr);
            recordDraw(cmd, draw);
            if (stats) {
                stats->drawCalls++;
                stats->triangles += draw.primitive->indexCount / 3;
            }
        }
    }
    vkCmdEndRendering(cmd);
}

void SceneRenderer::Impl::recordOutput(VkCommandBuffer cmd, VkDescriptorSet hdrSet, VkImageView target, VkFormat format,
                                       VkExtent2D extent, const RenderSettings& settings) const {
    int mode = gpu::kToneCalibrated;
    if (settings.format == OutputFormat::Exr) mode = gpu::kToneLinear;
    else if (settings.toneMapping == ToneMapping::Neutral) mode = gpu::kToneNeutral;
    else if (settings.toneMapping == ToneMapping::Aces) mode = gpu::kToneAces;
    fullscreenPass(cmd, target, extent, tonemap.at(format), tonemapPipelineLayout, hdrSet,
                   glm::vec4(exposureScale(settings), float(mode), 0.0f, 0.0f), false);
}

void fullscreenPass(VkCommandBuffer cmd, VkImageView target, VkExtent2D extent, VkPipeline pipeline, VkPipelineLayout layout,
                    VkDescriptorSet source, const glm::vec4& push, bool load) {
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = target;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = load ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, extent};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &color;
    vkCmdBeginRendering(cmd, &ri);
    setViewport(cmd, extent);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &source, 0, nullptr);
    vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof push, &push);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
}

SceneRenderer::SceneRenderer(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
SceneRenderer::~SceneRenderer() {
    if (m_impl) vkDeviceWaitIdle(m_impl->ctx.device());
}

Result<std::unique_ptr<SceneRenderer>> SceneRenderer::create(vk::Context& ctx, const asset::Scene& scene,
                                                             const RenderSettings& settings) {
    auto impl = std::make_unique<Impl>(ctx);
    bool anyLight = !settings.lights.empty();
    for (const auto& n : scene.nodes) anyLight |= n.light >= 0;
    const bool useDefault = !anyLight && settings.environment.kind == EnvironmentSpec::Kind::Default;
    auto env = loadEnvironment(settings.environment, useDefault);
    if (!env) return env.error();
    impl->environment = std::move(*env);
    impl->defaultLighting = useDefault;
    impl->uploadSettings = settings;
    try {
        if (settings.format != OutputFormat::Png8 && supportsBlendedAttachment(ctx, VK_FORMAT_R32G32B32A32_SFLOAT))
            impl->hdrFormat = VK_FORMAT_R32G32B32A32_SFLOAT; // full float precision for 16-bit and EXR output
        // MSAA 4x where the device has it for both targets (lavapipe: 1x and 4x only, docs/platform.md).
        const VkSampleCountFlags counts = ctx.properties().limits.framebufferColorSampleCounts &
                                          ctx.properties().limits.framebufferDepthSampleCounts;
        impl->samples = (counts & VK_SAMPLE_COUNT_4_BIT) && settings.msaa ? VK_SAMPLE_COUNT_4_BIT : VK_SAMPLE_COUNT_1_BIT;
        impl->framing = framingOf(scene);
        impl->upload(scene);
        impl->createPipelines();
        // Frames write their uniforms with vkCmdUpdateBuffer (recordUniforms), so that several frames
        // in flight can share this one buffer: replace the upload's buffer by a transfer destination.
        impl->frameUniforms = vk::createBuffer(ctx, sizeof(gpu::FrameUniforms),
                                               VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
        VkDescriptorBufferInfo bi{impl->frameUniforms.buffer, 0, sizeof(gpu::FrameUniforms)};
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = impl->frameSet;
        w.dstBinding = 0;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        w.pBufferInfo = &bi;
        vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("renderer: ") + e.what());
    }
    return std::unique_ptr<SceneRenderer>(new SceneRenderer(std::move(impl)));
}

FrameResources::FrameResources(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
FrameResources::~FrameResources() = default;
VkExtent2D FrameResources::extent() const { return m_impl->extent; }

const SceneFraming& SceneRenderer::framing() const { return m_impl->framing; }

bool SceneRenderer::setChannelView(ChannelView view) {
    if (view == ChannelView::Wireframe && !m_impl->wire) return false;
    m_impl->channelView = view;
    return true;
}

void SceneRenderer::setEnvironmentTransform(float intensity, float rotationDeg) {
    if (std::isfinite(intensity) && intensity >= 0.0f) m_impl->environment.intensity = intensity;
    if (std::isfinite(rotationDeg)) m_impl->environment.rotation = rotationDeg * 3.14159265358979f / 180.0f;
}

Result<std::unique_ptr<FrameResources>> SceneRenderer::createFrame(VkExtent2D extent) {
    Impl& r = *m_impl;
    vk::Context& ctx = r.ctx;
    if (extent.width < 1 || extent.height < 1 || extent.width > uint32_t(kMaxRenderSide) || extent.height > uint32_t(kMaxRenderSide))
        return makeError("render size " + std::to_string(extent.width) + "x" + std::to_string(extent.height) +
                         " is out of range (1.." + std::to_string(kMaxRenderSide) + ")");
    try {
        auto f = std::make_unique<FrameResources::Impl>();
        f->extent = extent;
        f->hdr = vk::createImage(ctx, extent.width, extent.height, r.hdrFormat,
                                 VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
        f->depth = vk::createImage(ctx, extent.width, extent.height, Impl::kDepthFormat,
                                   VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, 1, VK_IMAGE_ASPECT_DEPTH_BIT, r.samples);
        if (r.samples != VK_SAMPLE_COUNT_1_BIT)
            f->msaa = vk::createImage(ctx, extent.width, extent.height, r.hdrFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, 1,
                                      VK_IMAGE_ASPECT_COLOR_BIT, r.samples);

        // The output pass samples the HDR target through its own small descriptor pool.
        VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 3}; // hdr, sssDiffuse, sssTemp
        VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        pci.maxSets = 3;
        pci.poolSizeCount = 1;
        pci.pPoolSizes = &size;
        VkDescriptorPool rawPool;
        VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &rawPool));
        f->pool = vk::UniqueDescriptorPool(ctx.device(), rawPool);
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = f->pool;
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = r.tonemapLayout.ptr();
        VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &ai, &f->hdrSet));
        VkDescriptorImageInfo ii{r.clampSampler, f->hdr.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = f->hdrSet;
        w.descriptorCount = 1;
        w.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w.pImageInfo = &ii;
        vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
        r.createSubsurfaceTargets(*f);
        return std::make_unique<FrameResources>(std::move(f));
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("renderer: ") + e.what());
    }
}

void SceneRenderer::Impl::recordUniforms(VkCommandBuffer cmd, const gpu::FrameUniforms& u) const {
    // Earlier frames on this queue may still read the buffer: order the write after their reads
    // (a barrier's first scope covers every command submitted before it, Vulkan spec §7.1).
    VkBufferMemoryBarrier2 before{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    before.srcStageMask = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    before.srcAccessMask = VK_ACCESS_2_UNIFORM_READ_BIT;
    before.dstStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    before.dstAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    before.srcQueueFamilyIndex = before.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    before.buffer = frameUniforms.buffer;
    before.size = VK_WHOLE_SIZE;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.bufferMemoryBarrierCount = 1;
    dep.pBufferMemoryBarriers = &before;
    vkCmdPipelineBarrier2(cmd, &dep);
    static_assert(sizeof(gpu::FrameUniforms) % 4 == 0 && sizeof(gpu::FrameUniforms) <= 65536,
                  "vkCmdUpdateBuffer takes at most 65536 bytes, a multiple of 4");
    vkCmdUpdateBuffer(cmd, frameUniforms.buffer, 0, sizeof u, &u);
    VkBufferMemoryBarrier2 after = before;
    after.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
    after.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
    after.dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    after.dstAccessMask = VK_ACCESS_2_UNIFORM_READ_BIT;
    dep.pBufferMemoryBarriers = &after;
    vkCmdPipelineBarrier2(cmd, &dep);
}

Result<void> SceneRenderer::recordFrame(VkCommandBuffer cmd, FrameResources& frameResources, const RenderTarget& target,
                                        const RenderSettings& settings, FrameStats* stats) {
    Impl& r = *m_impl;
    FrameResources::Impl& f = *frameResources.m_impl;
    const VkExtent2D extent = target.extent;
    if (extent.width != f.extent.width || extent.height != f.extent.height)
        return makeError("renderer: frame resources are " + std::to_string(f.extent.width) + "x" + std::to_string(f.extent.height) +
                         " but the target is " + std::to_string(extent.width) + "x" + std::to_string(extent.height));
    auto cam = resolveCamera(r.framing, settings.camera, float(extent.width) / float(extent.height));
    if (!cam) return cam.error();
    try {
        r.tonemapPipeline(target.format);
        gpu::FrameUniforms uniforms = r.frameUniformsFor(settings, *cam);
        // Channel views write material inputs, not light: nothing to scatter (mesh.frag's early return).
        const bool subsurface = settings.subsurface && r.anySubsurface && r.channelView == ChannelView::Shaded;
        // Pixels per metre across the view at 1 m depth (perspective) or at any depth (orthographic).
        uniforms.subsurface = glm::vec4(subsurface ? 1.0f : 0.0f, 0.5f * float(extent.height) * std::abs(cam->projection[1][1]), 0, 0);
        r.recordUniforms(cmd, uniforms);
        auto stamp = [&](uint32_t k) { // FrameStats::timestamps (bench/frame)
            if (stats && stats->timestamps)
                vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, stats->timestamps, stats->firstQuery + k);
        };
        stamp(0);
        using namespace vk;
        imageBarrier(cmd, f.hdr.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        imageBarrier(cmd, f.depth.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_ACCESS_2_NONE,
                     VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                     VK_IMAGE_ASPECT_DEPTH_BIT);
        if (f.msaa.image)
            imageBarrier(cmd, f.msaa.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_NONE,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        for (const vk::Image* img : {&f.sssMsaa, &f.sssDiffuse})
            if (img->image)
                imageBarrier(cmd, img->image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                             VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE,
                             VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        r.recordShadows(cmd, uniforms);
        stamp(1);
        r.recordScene(cmd, f.msaa.image ? f.msaa.view.get() : f.hdr.view.get(), f.hdr.view, f.depth.view, extent, stats,
                      f.sssMsaa.image ? f.sssMsaa.view.get() : f.sssDiffuse.view.get(), f.sssDiffuse.view);
        if (subsurface) r.recordSubsurface(cmd, f); // counted in the scene pass's time
        stamp(2);
        imageBarrier(cmd, f.hdr.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
        imageBarrier(cmd, target.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, target.srcStage,
                     VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        r.recordOutput(cmd, f.hdrSet, target.view, target.format, extent, settings);
        stamp(3);
        if (target.finalLayout != VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL ||
            target.dstStage != VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT)
            imageBarrier(cmd, target.image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, target.finalLayout,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, target.dstStage,
                         target.dstAccess);
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("renderer: ") + e.what());
    }
    return {};
}

Result<ImageData> SceneRenderer::renderToImage(const RenderSettings& settings, FrameStats* stats) {
    Impl& r = *m_impl;
    vk::Context& ctx = r.ctx;
    if (settings.width <= 0 || settings.height <= 0 || settings.width > kMaxRenderSide || settings.height > kMaxRenderSide)
        return makeError("render size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                         " is out of range (1.." + std::to_string(kMaxRenderSide) + ")");
    auto cam = resolveCamera(r.framing, settings.camera, float(settings.width) / float(settings.height));
    if (!cam) return cam.error();
    try {
        const VkExtent2D extent{uint32_t(settings.width), uint32_t(settings.height)};
        auto frame = createFrame(extent);
        if (!frame) return frame.error();
        RenderTarget target;
        target.format = outputFormat(settings.format);
        target.extent = extent;
        vk::Image out = vk::createImage(ctx, extent.width, extent.height, target.format,
                                        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
        target.image = out.image;
        target.view = out.view;
        const size_t texel = target.format == VK_FORMAT_R8G8B8A8_UNORM ? 4 : target.format == VK_FORMAT_R16G16B16A16_UNORM ? 8 : 16;
        vk::Buffer readback = vk::createBuffer(ctx, VkDeviceSize(extent.width) * extent.height * texel,
                                               VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

        Result<void> recorded;
        ctx.submitAndWait([&](VkCommandBuffer cmd) {
            recorded = recordFrame(cmd, **frame, target, settings, stats);
            if (!recorded) return;
            VkBufferImageCopy copy{};
            copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            copy.imageExtent = {extent.width, extent.height, 1};
            vkCmdCopyImageToBuffer(cmd, out.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &copy);
            VkBufferMemoryBarrier2 hb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
            hb.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
            hb.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
            hb.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
            hb.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
            hb.srcQueueFamilyIndex = hb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            hb.buffer = readback.buffer;
            hb.size = VK_WHOLE_SIZE;
            VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
            dep.bufferMemoryBarrierCount = 1;
            dep.pBufferMemoryBarriers = &hb;
            vkCmdPipelineBarrier2(cmd, &dep);
        });
        if (!recorded) return recorded.error();

        // RGBA on the GPU -> RGB on disk.
        const PixelType type = settings.format == OutputFormat::Png8    ? PixelType::U8
                               : settings.format == OutputFormat::Png16 ? PixelType::U16
                                                                        : PixelType::F32;
        ImageData img(settings.width, settings.height, 3, type);
        const size_t bps = bytesPerSample(type);
        const auto* src = static_cast<const uint8_t*>(readback.mapped);
        for (size_t i = 0, n = size_t(settings.width) * settings.height; i < n; ++i)
            std::memcpy(&img.bytes[i * 3 * bps], src + i * 4 * bps, 3 * bps);
        return img;
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("renderer: ") + e.what());
    }
}

Result<ImageData> renderOffscreen(const asset::Scene& scene, const RenderSettings& settings, int* validationMessages,
                                  std::string* deviceName) {
    auto ctx = vk::Context::create();
    if (!ctx) return ctx.error();
    Result<ImageData> result = makeError("not rendered");
    {
        auto renderer = SceneRenderer::create(**ctx, scene, settings);
        if (!renderer) return renderer.error();
        result = (*renderer)->renderToImage(settings);
    }
    if (validationMessages) *validationMessages = (*ctx)->validationMessages();
    if (deviceName) *deviceName = (*ctx)->deviceName();
    return result;
}

} // namespace vitrine::render
