// Uploading an asset::Scene: vertex/index buffers, textures with mip chains, samplers, material
// uniforms and descriptor sets, the environment and the DFG table.
#include "scene_renderer_impl.h"

#include "cube_map.h"
#include "shadow_caster.h"

#include "vitrine/colour.h"
#include "vitrine/renderer/vk_check.h"
#include "vitrine/tangents.h"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vitrine::render {
namespace {

// Texture slots and whether each is sRGB-encoded (glTF 2.0 §3.9; KHR_materials_specular;
// KHR_materials_pbrSpecularGlossiness: the specular-glossiness texture is sRGB in RGB, linear in A).
struct SlotInfo {
    const asset::TextureRef* ref;
    bool srgb;
};

std::array<SlotInfo, gpu::kTextureSlots> slotsOf(const asset::Material& m) {
    const bool sg = m.workflow == asset::Workflow::SpecularGlossiness;
    return {{{sg ? &m.diffuseTexture : &m.baseColorTexture, true},
             {sg ? &m.specularGlossinessTexture : &m.metallicRoughnessTexture, sg},
             {&m.normalTexture, false},
             {&m.occlusionTexture, false},
             {&m.emissiveTexture, true},
             {&m.specularTexture, false},
             {&m.specularColorTexture, true},
             {&m.heightTexture, false},
             {&m.diffuseTransmissionTexture, false},
             {&m.diffuseTransmissionColorTexture, true},
             {&m.thicknessTexture, false}}};
}

// Expands any ImageData to 4 channels in an uploadable format.
std::pair<VkFormat, std::vector<uint8_t>> toRgba(const ImageData& img, bool srgb) {
    const size_t n = size_t(img.width) * img.height;
    auto channel = [&](size_t i, int c) -> size_t { // source channel for RGBA c
        const int ch = img.channels;
        if (c == 3) return ch == 2 || ch >= 4 ? (ch == 2 ? 1 : 3) : size_t(-1);
        if (ch <= 2) return 0;
        (void)i;
        return size_t(c);
    };
    if (img.type == PixelType::U8) {
        std::vector<uint8_t> out(n * 4);
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) {
                const size_t s = channel(i, c);
                out[i * 4 + c] = s == size_t(-1) ? 255 : img.bytes[i * img.channels + s];
            }
        return {srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM, std::move(out)};
    }
    // 16-bit and float: half floats in linear light (Vulkan has no 16-bit sRGB format).
    std::vector<uint8_t> out(n * 8);
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 4; ++c) {
            const size_t s = channel(i, c);
            float v = 1.0f;
            if (s != size_t(-1)) {
                const int x = int(i % img.width), y = int(i / img.width);
                v = img.get(x, y, int(s));
                if (srgb && c < 3 && img.type == PixelType::U16) v = float(colour::srgbDecode(v));
            }
            const uint16_t h = glm::packHalf1x16(v);
            std::memcpy(&out[(i * 4 + c) * 2], &h, 2);
        }
    return {VK_FORMAT_R16G16B16A16_SFLOAT, std::move(out)};
}

bool canGenerateMips(vk::Context& ctx, VkFormat format) {
    VkFormatProperties p;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), format, &p);
    const VkFormatFeatureFlags need =
        VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    return (p.optimalTilingFeatures & need) == need;
}

vk::Image uploadTexture(vk::Context& ctx, const ImageData& img, bool srgb) {
    auto [format, bytes] = toRgba(img, srgb);
    const uint32_t mips = canGenerateMips(ctx, format) ? vk::mipCount(img.width, img.height) : 1;
    vk::Image out = vk::createImage(ctx, uint32_t(img.width), uint32_t(img.height), format,
                                    VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, mips);
    vk::uploadImage(ctx, out, bytes.data(), bytes.size());
    return out;
}

// Uploads image `index` of the scene: its own mip chain when Scene::imageLevels has one (a KTX2 file's
// levels, KTX 2.0 §4 "Level Index": level k is max(1, floor(w / 2^k)) x max(1, floor(h / 2^k))), else
// level 0 with generated levels. A chain whose sizes, pixel type or channel count do not follow level 0
// is an error naming the file, the image and the level (thrown as VulkanError; create() returns it).
vk::Image uploadSceneImage(vk::Context& ctx, const asset::Scene& scene, int index, bool srgb) {
    const ImageData& base = scene.images[size_t(index)];
    if (size_t(index) >= scene.imageLevels.size() || scene.imageLevels[size_t(index)].empty())
        return uploadTexture(ctx, base, srgb);
    const auto& chain = scene.imageLevels[size_t(index)];
    auto fail = [&](size_t k, const std::string& what) {
        throw vk::VulkanError(VK_ERROR_FORMAT_NOT_SUPPORTED, (scene.sourcePath.empty() ? std::string("scene") : scene.sourcePath) +
                                                                 ": image " + std::to_string(index) + " mip level " +
                                                                 std::to_string(k) + ": " + what);
    };
    const uint32_t w0 = uint32_t(chain[0].width), h0 = uint32_t(chain[0].height);
    if (chain.size() > vk::mipCount(w0, h0))
        fail(chain.size() - 1, "the chain has " + std::to_string(chain.size()) + " levels, a " + std::to_string(w0) + "x" +
                                   std::to_string(h0) + " image at most " + std::to_string(vk::mipCount(w0, h0)));
    std::vector<std::vector<uint8_t>> levels;
    VkFormat format = VK_FORMAT_UNDEFINED;
    for (size_t k = 0; k < chain.size(); ++k) {
        const ImageData& l = chain[k];
        const uint32_t ew = std::max(1u, w0 >> k), eh = std::max(1u, h0 >> k);
        if (uint32_t(l.width) != ew || uint32_t(l.height) != eh)
            fail(k, "is " + std::to_string(l.width) + "x" + std::to_string(l.height) + ", expected " + std::to_string(ew) + "x" +
                        std::to_string(eh));
        if (l.type != chain[0].type || l.channels != chain[0].channels) fail(k, "pixel type or channel count differs from level 0");
        auto [f, bytes] = toRgba(l, srgb);
        format = f;
        levels.push_back(std::move(bytes));
    }
    vk::Image out = vk::createImage(ctx, w0, h0, format, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                    uint32_t(levels.size()));
    vk::uploadImageLevels(ctx, out, levels);
    return out;
}

vk::Image solidTexture(vk::Context& ctx, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    ImageData img(1, 1, 4, PixelType::U8);
    img.bytes = {r, g, b, a};
    return uploadTexture(ctx, img, false);
}

VkSamplerAddressMode wrapMode(asset::Wrap w) {
    switch (w) {
    case asset::Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case asset::Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    }
}

// Trilinear filtering, and anisotropic filtering up to `maxAnisotropy` (clamped to the device limit)
// where the device has the samplerAnisotropy feature (Vulkan 1.3 §16.3 "Texel Anisotropic Filtering").
vk::UniqueSampler createSampler(vk::Context& ctx, const asset::Sampler& s, float maxAnisotropy = 16.0f) {
    VkPhysicalDeviceFeatures f;
    vkGetPhysicalDeviceFeatures(ctx.physicalDevice(), &f);
    VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    ci.magFilter = s.magFilter == asset::Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    ci.minFilter = s.minFilter == asset::Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
    ci.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR; // trilinear
    ci.addressModeU = wrapMode(s.wrapS);
    ci.addressModeV = wrapMode(s.wrapT);
    ci.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    ci.maxLod = s.mipmaps ? VK_LOD_CLAMP_NONE : 0.0f;
    ci.anisotropyEnable = f.samplerAnisotropy && s.mipmaps && maxAnisotropy > 1.0f;
    ci.maxAnisotropy = ci.anisotropyEnable ? std::min(maxAnisotropy, ctx.properties().limits.maxSamplerAnisotropy) : 1.0f;
    VkSampler sampler;
    VK_CHECK(vkCreateSampler(ctx.device(), &ci, nullptr, &sampler));
    return vk::UniqueSampler(ctx.device(), sampler);
}

gpu::MaterialUniforms materialUniforms(const asset::Material& m, bool parallax) {
    gpu::MaterialUniforms u{};
    const bool sg = m.workflow == asset::Workflow::SpecularGlossiness;
    u.baseColorFactor = sg ? m.diffuseFactor : m.baseColorFactor;
    u.emissive = glm::vec4(m.emissiveFactor, m.alphaCutoff);
    u.params = glm::vec4(m.metallicFactor, m.roughnessFactor, m.normalTexture.scale, m.occlusionTexture.scale);
    u.specular = glm::vec4(m.specularColorFactor, m.specularFactor);
    u.flags = glm::vec4(sg ? 1.0f : 0.0f, float(int(m.alphaMode)), m.unlit ? 1.0f : 0.0f, m.ior);
    u.specGloss = glm::vec4(m.specularFactorSG, m.glossinessFactor);
    const bool pom = parallax && m.heightTexture.valid() && m.heightScaleMm != 0.0f;
    u.height = glm::vec4(m.heightScaleMm, m.heightOffsetMm, pom ? 1.0f : 0.0f, 0.0f);
    const bool attenuates = std::isfinite(m.attenuationDistanceMm) && m.attenuationDistanceMm > 0.0f;
    u.transmission = glm::vec4(std::clamp(m.diffuseTransmissionFactor, 0.0f, 1.0f), std::max(m.thicknessFactor, 0.0f),
                               attenuates ? m.attenuationDistanceMm : 0.0f, 0.0f);
    u.transmissionColor = glm::vec4(m.diffuseTransmissionColorFactor, 0.0f);
    u.attenuationColor = glm::vec4(m.attenuationColor, 0.0f);
    const auto slots = slotsOf(m);
    for (int s = 0; s < gpu::kTextureSlots; ++s) {
        const asset::TextureRef& r = *slots[s].ref;
        const glm::mat3 t = r.transform.matrix(); // column-major: t[col][row]
        const int set = r.transform.texCoord.value_or(r.texCoord);
        u.uvTransform[2 * s] = glm::vec4(t[0][0], t[1][0], t[2][0], float(set));
        u.uvTransform[2 * s + 1] = glm::vec4(t[0][1], t[1][1], t[2][1], r.valid() ? 1.0f : 0.0f);
    }
    return u;
}

} // namespace

void SceneRenderer::Impl::upload(const asset::Scene& scene) {
    white = solidTexture(ctx, 255, 255, 255, 255);
    flatNormal = solidTexture(ctx, 128, 128, 255, 255);
    asset::Sampler clamp;
    clamp.wrapS = clamp.wrapT = asset::Wrap::ClampToEdge;
    clampSampler = createSampler(ctx, clamp);
    asset::Sampler latLong; // equirectangular maps wrap around in longitude, not in latitude
    latLong.wrapS = asset::Wrap::Repeat;
    latLong.wrapT = asset::Wrap::ClampToEdge;
    envSampler = createSampler(ctx, latLong);
    {
        VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
        ci.magFilter = ci.minFilter = VK_FILTER_LINEAR; // 2x2 hardware PCF per tap
        ci.addressModeU = ci.addressModeV = ci.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
        ci.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
        ci.compareEnable = VK_TRUE;
        ci.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
        VkSampler sampler;
        VK_CHECK(vkCreateSampler(ctx.device(), &ci, nullptr, &sampler));
        shadowSampler = vk::UniqueSampler(ctx.device(), sampler);
    }
    {
        ShadowArray shadows = createShadowArray(ctx, kDepthFormat); // shadow_caster.h
        shadowMap = std::move(shadows.array);
        shadowLayers = std::move(shadows.layers);
    }
    for (const auto& s : scene.samplers) samplers.push_back(createSampler(ctx, s, uploadSettings.maxAnisotropy));
    samplers.push_back(createSampler(ctx, asset::Sampler{}, uploadSettings.maxAnisotropy));

    // Environment: the lat-long map (level 0, for the background), its GGX-prefiltered cube (specular,
    // environment.h) and, below, the DFG table. Without a map, 1x1 black stand-ins.
    if (environment.mode == gpu::kEnvMap) {
        envMap = vk::createImage(ctx, uint32_t(environment.map.width), uint32_t(environment.map.height), VK_FORMAT_R16G16B16A16_SFLOAT,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        vk::uploadImageLevels(ctx, envMap, {toRgba(environment.map, false).second});
        envCube = uploadCubeMap(ctx, environment.cube);
    } else {
        envMap = solidTexture(ctx, 0, 0, 0, 255);
        ImageData black(1, 1, 4, PixelType::F32);
        black.set(0, 0, 3, 1.0f);
        envCube = uploadCubeMap(ctx, {{black, black, black, black, black, black}});
    }
    {
        constexpr int kDfgSize = 64;
        const auto table = dfgTable(kDfgSize, 1024);
        std::vector<uint16_t> half(table.size() * 2);
        for (size_t i = 0; i < table.size(); ++i) {
            half[2 * i] = glm::packHalf1x16(table[i].x);
            half[2 * i + 1] = glm::packHalf1x16(table[i].y);
        }
        dfgLut = vk::createImage(ctx, kDfgSize, kDfgSize, VK_FORMAT_R16G16_SFLOAT,
                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        vk::uploadImage(ctx, dfgLut, half.data(), half.size() * 2);
    }

    // Materials: the scene's, then a default for primitives without one. glTF's own default (white,
    // fully metallic, rough) suits no scan; a matte plaster grey shows a bare scan's shape best.
    std::vector<asset::Material> mats = scene.materials;
    asset::Material def;
    def.name = "default";
    def.baseColorFactor = glm::vec4(kDefaultAlbedo, kDefaultAlbedo, kDefaultAlbedo, 1.0f);
    def.metallicFactor = 0.0f;
    def.roughnessFactor = 0.6f;
    mats.push_back(def);
    createLayouts(mats.size());

    for (const auto& m : mats) {
        GpuMaterial gm;
        const auto u = materialUniforms(m, uploadSettings.parallax);
        gm.uniforms = vk::createBufferWithData(ctx, &u, sizeof u, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
        gm.blend = m.alphaMode == asset::AlphaMode::Blend;
        // subsurfaceMaterial (shaders/subsurface.glsl) on the same uniforms:
        anySubsurface |= (u.transmission.x > 0.0f || u.transmission.y > 0.0f) && !gm.blend;
        gm.doubleSided = m.doubleSided;
        VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
        ai.descriptorPool = pool;
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = materialLayout.ptr();
        VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &ai, &gm.set));
        VkDescriptorBufferInfo bi{gm.uniforms.buffer, 0, sizeof u};
        std::array<VkDescriptorImageInfo, gpu::kTextureSlots> ii{};
        const auto slots = slotsOf(m);
        for (int s = 0; s < gpu::kTextureSlots; ++s) {
            const asset::TextureRef& r = *slots[s].ref;
            VkImageView view = s == gpu::kSlotNormal ? flatNormal.view.get() : white.view.get();
            VkSampler sampler = samplers.back();
            if (r.valid()) {
                const asset::Texture& t = scene.textures[size_t(r.texture)];
                const auto key = std::make_pair(t.image, slots[s].srgb);
                auto it = textures.find(key);
                if (it == textures.end() && !scene.images[size_t(t.image)].empty())
                    it = textures.emplace(key, uploadSceneImage(ctx, scene, t.image, slots[s].srgb)).first;
                if (it != textures.end()) view = it->second.view;
                if (t.sampler >= 0) sampler = samplers[size_t(t.sampler)];
            }
            ii[s] = {sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
        }
        VkWriteDescriptorSet w[2]{{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
        w[0].dstSet = gm.set;
        w[0].dstBinding = 0;
        w[0].descriptorCount = 1;
        w[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        w[0].pBufferInfo = &bi;
        w[1].dstSet = gm.set;
        w[1].dstBinding = 1;
        w[1].descriptorCount = gpu::kTextureSlots;
        w[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        w[1].pImageInfo = ii.data();
        vkUpdateDescriptorSets(ctx.device(), 2, w, 0, nullptr);
        materials.push_back(std::move(gm));
    }

    // Geometry: one interleaved vertex buffer and one index buffer per primitive.
    for (const auto& mesh : scene.meshes) {
        std::vector<GpuPrimitive> prims;
        for (const auto& p : mesh.primitives) {
            const size_t n = p.positions.size();
            if (n == 0 || p.indices.empty()) {
                prims.emplace_back();
                continue;
            }
            const int matIndex = p.material >= 0 ? p.material : int(mats.size()) - 1;
            const std::vector<glm::vec3> normals = p.normals.size() == n ? p.normals : asset::computeVertexNormals(p.positions, p.indices);
            std::vector<glm::vec4> tangents = p.tangents;
            const asset::Material& mat = mats[size_t(matIndex)];
            if (tangents.size() != n) {
                const auto& uvs = mat.normalTexture.texCoord == 1 && p.uv1.size() == n ? p.uv1 : p.uv0;
                tangents = uvs.size() == n ? computeTangents(p.positions, normals, uvs, p.indices)
                                           : std::vector<glm::vec4>(n, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
            }
            std::vector<Vertex> verts(n);
            for (size_t i = 0; i < n; ++i) {
                verts[i].position = p.positions[i];
                verts[i].normal = normals[i];
                verts[i].tangent = tangents[i];
                verts[i].uv0 = p.uv0.size() == n ? p.uv0[i] : glm::vec2(0.0f);
                verts[i].uv1 = p.uv1.size() == n ? p.uv1[i] : glm::vec2(0.0f);
                verts[i].color = p.colors.size() == n ? p.colors[i] : glm::vec4(1.0f);
            }
            GpuPrimitive gp;
            gp.vertices = vk::createBufferWithData(ctx, verts.data(), verts.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
            gp.indices = vk::createBufferWithData(ctx, p.indices.data(), p.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
            gp.indexCount = uint32_t(p.indices.size());
            gp.material = matIndex;
            prims.push_back(std::move(gp));
        }
        meshes.push_back(std::move(prims));
    }

    // Draw list and the file's lights, from the flattened node hierarchy.
    for (const auto& inst : asset::flatten(scene)) {
        const asset::Node& node = scene.nodes[size_t(inst.node)];
        const glm::mat4 world = glm::scale(glm::mat4(1.0f), glm::vec3(kMmToMetres)) * inst.world;
        if (node.mesh >= 0)
            for (const auto& gp : meshes[size_t(node.mesh)])
                if (gp.indexCount) {
                    gpu::DrawPush push{};
                    push.model = world;
                    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(world)));
                    for (int c = 0; c < 3; ++c) push.normalCol[c] = glm::vec4(nm[c], 0.0f);
                    draws.push_back({&gp, push});
                }
        if (node.light >= 0 && sceneLights.size() < size_t(gpu::kMaxLights)) {
            const asset::Light& l = scene.lights[size_t(node.light)];
            gpu::GpuLight g{};
            const glm::vec3 pos(world[3]);
            const glm::vec3 dir = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
            const int type = l.type == asset::Light::Type::Directional ? gpu::kLightDirectional
                             : l.type == asset::Light::Type::Point     ? gpu::kLightPoint
                                                                       : gpu::kLightSpot;
            g.positionType = glm::vec4(pos, float(type));
            g.directionRange = glm::vec4(dir, l.range ? *l.range * kMmToMetres : 0.0f);
            g.colorIntensity = glm::vec4(l.color, l.intensity);
            // KHR_lights_punctual: angular attenuation from the cone angles.
            const float cosOuter = std::cos(l.outerConeAngle), cosInner = std::cos(l.innerConeAngle);
            const float scale = 1.0f / std::max(0.001f, cosInner - cosOuter);
            g.spot = glm::vec4(scale, -cosOuter * scale, l.outerConeAngle, 0.0f); // z: the shadow frustum
            sceneLights.push_back(g);
        }
    }
}

void SceneRenderer::Impl::createLayouts(size_t materialCount) {
    VkDevice d = ctx.device();
    auto makeLayout = [&](std::vector<VkDescriptorSetLayoutBinding> b) {
        VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        ci.bindingCount = uint32_t(b.size());
        ci.pBindings = b.data();
        VkDescriptorSetLayout l;
        VK_CHECK(vkCreateDescriptorSetLayout(d, &ci, nullptr, &l));
        return vk::UniqueDescriptorSetLayout(d, l);
    };
    const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    frameLayout = makeLayout({{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, vf, nullptr},
                              {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                              {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                              {3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                              {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
    materialLayout = makeLayout({{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
                                 {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, uint32_t(gpu::kTextureSlots), VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});
    tonemapLayout = makeLayout({{0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}});

    const uint32_t sets = uint32_t(materialCount) + 1;
    VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, sets},
                                     {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, uint32_t(materialCount) * gpu::kTextureSlots + 4}};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.maxSets = sets;
    pci.poolSizeCount = 2;
    pci.pPoolSizes = sizes;
    VkDescriptorPool p;
    VK_CHECK(vkCreateDescriptorPool(d, &pci, nullptr, &p));
    pool = vk::UniqueDescriptorPool(d, p);

    frameUniforms = vk::createBuffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = frameLayout.ptr();
    VK_CHECK(vkAllocateDescriptorSets(d, &ai, &frameSet));
    VkDescriptorBufferInfo bi{frameUniforms.buffer, 0, sizeof(gpu::FrameUniforms)};
    VkDescriptorImageInfo env{envSampler, envMap.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo dfg{clampSampler, dfgLut.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo shadowInfo{shadowSampler, shadowMap.view, VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL};
    VkDescriptorImageInfo cube{clampSampler, envCube.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet w[5]{};
    for (int i = 0; i < 5; ++i) {
        w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        w[i].dstSet = frameSet;
        w[i].dstBinding = uint32_t(i);
        w[i].descriptorCount = 1;
        w[i].descriptorType = i == 0 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    }
    w[0].pBufferInfo = &bi;
    w[1].pImageInfo = &env;
    w[2].pImageInfo = &dfg;
    w[3].pImageInfo = &shadowInfo;
    w[4].pImageInfo = &cube;
    vkUpdateDescriptorSets(d, 5, w, 0, nullptr);
}

} // namespace vitrine::render
