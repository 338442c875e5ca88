// frame_bench: how long one 1920x1080 frame takes for a 100k-triangle model carrying all four of the
// package's maps (diffuse, normal, height with parallax occlusion mapping, gloss; docs/architecture.md), broken
// down by pass with GPU timestamp queries (Vulkan 1.3 §18.5 "Timestamp Queries"), and the same scene
// with KHR_materials_unlit as the floor: the cost of the shading model itself is the ratio.
// A third run repeats the PBR scene with anisotropic filtering off (RenderSettings::maxAnisotropy 1).
// Usage: frame_bench [frames (default 5)]. Prints medians over the frames after one warm-up frame.
#include "vitrine/renderer/scene_renderer.h"
#include "vitrine/renderer/vk_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

using namespace vitrine;
using namespace vitrine::render;

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A UV sphere of radius 100 mm with rings x segments x 2 triangles (224 x 224 x 2 = 100,352).
asset::Primitive sphere(int rings, int segments) {
    asset::Primitive p;
    for (int i = 0; i <= rings; ++i) {
        const float theta = kPi * float(i) / float(rings);
        for (int j = 0; j <= segments; ++j) {
            const float phi = 2.0f * kPi * float(j) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
            p.positions.push_back(100.0f * n);
            p.normals.push_back(n);
            p.uv0.emplace_back(float(j) / float(segments), float(i) / float(rings));
        }
    }
    const int row = segments + 1;
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const uint32_t a = uint32_t(i * row + j), b = a + 1, d = a + uint32_t(row), e = d + 1;
            p.indices.insert(p.indices.end(), {a, d, b, b, d, e});
        }
    return p;
}

// Procedural 1024 x 512 maps: bumps of height h(u, v), their normals, a coloured diffuse, a gloss pattern.
int addMap(asset::Scene& s, int channels, PixelType type, auto texel) {
    constexpr int kW = 1024, kH = 512;
    ImageData img(kW, kH, channels, type);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const glm::vec4 v = texel((x + 0.5f) / kW, (y + 0.5f) / kH);
            for (int c = 0; c < channels; ++c) img.set(x, y, c, v[c]);
        }
    s.images.push_back(std::move(img));
    asset::Texture t;
    t.image = int(s.images.size()) - 1;
    s.textures.push_back(t);
    return int(s.textures.size()) - 1;
}

float bump(float u, float v) { return 0.5f + 0.25f * std::sin(2 * kPi * 32 * u) + 0.25f * std::sin(2 * kPi * 16 * v); }

asset::Scene benchScene(bool unlit) {
    asset::Scene s;
    asset::Material m;
    m.workflow = asset::Workflow::SpecularGlossiness;
    m.unlit = unlit;
    m.diffuseTexture.texture = addMap(s, 4, PixelType::U8, [](float u, float v) {
        return glm::vec4(0.5f + 0.4f * std::sin(20 * u), 0.4f + 0.3f * std::cos(13 * v), 0.3f, 1.0f);
    });
    m.normalTexture.texture = addMap(s, 4, PixelType::U8, [](float u, float v) {
        const float du = 0.25f * 2 * kPi * 32 * std::cos(2 * kPi * 32 * u) / 628.0f * 2.0f; // dh/dx in mm per mm
        const float dv = 0.25f * 2 * kPi * 16 * std::cos(2 * kPi * 16 * v) / 314.0f * 2.0f;
        const glm::vec3 n = glm::normalize(glm::vec3(-du, dv, 1.0f));
        return glm::vec4(n * 0.5f + 0.5f, 1.0f);
    });
    m.heightTexture.texture = addMap(s, 1, PixelType::U16, [](float u, float v) { return glm::vec4(bump(u, v)); });
    m.heightScaleMm = 2.0f;
    m.heightOffsetMm = -2.0f;
    m.specularGlossinessTexture.texture = addMap(s, 4, PixelType::U8, [](float u, float v) {
        return glm::vec4(0.04f, 0.04f, 0.04f, 0.3f + 0.5f * bump(u, v));
    });
    m.specularFactorSG = glm::vec3(1.0f);
    m.glossinessFactor = 1.0f;
    s.materials.push_back(m);
    asset::Primitive p = sphere(224, 224);
    p.material = 0;
    asset::Mesh mesh;
    mesh.primitives.push_back(std::move(p));
    s.meshes.push_back(std::move(mesh));
    asset::Node node;
    node.mesh = 0;
    s.nodes.push_back(node);
    s.roots.push_back(0);
    return s;
}

struct Timing {
    double wallMs = 0, shadowMs = 0, sceneMs = 0, outputMs = 0, gpuMs = 0;
    size_t triangles = 0;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

Result<Timing> measure(vk::Context& ctx, const asset::Scene& scene, int frames, float anisotropy = 16.0f) {
    RenderSettings settings;
    settings.maxAnisotropy = anisotropy;
    settings.width = 1920;
    settings.height = 1080;
    settings.camera.kind = CameraSpec::Kind::Orbit;
    settings.camera.elevationDeg = 20.0f;
    settings.environment.kind = EnvironmentSpec::Kind::Uniform;
    settings.environment.radiance = glm::vec3(0.3f);
    settings.lights.push_back({glm::normalize(glm::vec3(0.5f, -0.6f, -1.0f)), kPi, glm::vec3(1.0f)});
    auto renderer = SceneRenderer::create(ctx, scene, settings);
    if (!renderer) return renderer.error();
    const VkExtent2D extent{1920, 1080};
    auto frame = (*renderer)->createFrame(extent);
    if (!frame) return frame.error();
    try {
        vk::Image out = vk::createImage(ctx, extent.width, extent.height, VK_FORMAT_R8G8B8A8_UNORM,
                                        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
        RenderTarget target;
        target.image = out.image;
        target.view = out.view;
        target.extent = extent;
        VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qci.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qci.queryCount = 4;
        VkQueryPool rawPool;
        VK_CHECK(vkCreateQueryPool(ctx.device(), &qci, nullptr, &rawPool));
        const double tickMs = double(ctx.properties().limits.timestampPeriod) * 1e-6;
        std::vector<double> wall, shadow, scenePass, output, gpu;
        Timing t;
        for (int i = 0; i <= frames; ++i) { // frame 0 warms up (pipeline caches, first-touch memory)
            FrameStats stats;
            stats.timestamps = rawPool;
            Result<void> recorded;
            const auto t0 = std::chrono::steady_clock::now();
            ctx.submitAndWait([&](VkCommandBuffer cmd) {
                vkCmdResetQueryPool(cmd, rawPool, 0, 4);
                recorded = (*renderer)->recordFrame(cmd, **frame, target, settings, &stats);
            });
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            if (!recorded) {
                vkDestroyQueryPool(ctx.device(), rawPool, nullptr);
                return recorded.error();
            }
            uint64_t ts[4];
            VK_CHECK(vkGetQueryPoolResults(ctx.device(), rawPool, 0, 4, sizeof ts, ts, sizeof(uint64_t),
                                           VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
            t.triangles = stats.triangles;
            if (i == 0) continue;
            wall.push_back(ms);
            shadow.push_back(double(ts[1] - ts[0]) * tickMs);
            scenePass.push_back(double(ts[2] - ts[1]) * tickMs);
            output.push_back(double(ts[3] - ts[2]) * tickMs);
            gpu.push_back(double(ts[3] - ts[0]) * tickMs);
        }
        vkDestroyQueryPool(ctx.device(), rawPool, nullptr);
        t.wallMs = median(wall), t.shadowMs = median(shadow), t.sceneMs = median(scenePass), t.outputMs = median(output);
        t.gpuMs = median(gpu);
        return t;
    } catch (const vk::VulkanError& e) {
        return makeError(std::string("frame_bench: ") + e.what());
    }
}

} // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::atoi(argv[1]) : 5;
    if (frames < 1) {
        std::fprintf(stderr, "usage: frame_bench [frames >= 1]\n");
        return 2;
    }
    auto ctx = vk::Context::create();
    if (!ctx) {
        std::fprintf(stderr, "frame_bench: %s\n", ctx.message().c_str());
        return 1;
    }
    std::printf("device: %s, 1920x1080, MSAA 4x where supported, median of %d frames after one warm-up\n",
                (*ctx)->deviceName().c_str(), frames);
    auto lit = measure(**ctx, benchScene(false), frames);
    auto unlit = measure(**ctx, benchScene(true), frames);
    auto trilinear = measure(**ctx, benchScene(false), frames, 1.0f);
    for (auto* r : {&lit, &unlit, &trilinear})
        if (!*r) {
            std::fprintf(stderr, "frame_bench: %s\n", r->message().c_str());
            return 1;
        }
    auto row = [](const char* name, const Timing& t) {
        std::printf("%-34s %zu triangles: frame %8.1f ms wall, GPU %8.1f ms = shadow %7.1f + scene %8.1f + output %6.1f ms\n", name,
                    t.triangles, t.wallMs, t.gpuMs, t.shadowMs, t.sceneMs, t.outputMs);
    };
    row("PBR, 4 maps (diffuse/normal/height/gloss)", *lit);
    row("unlit (KHR_materials_unlit) floor", *unlit);
    row("PBR, 4 maps, trilinear (no aniso)", *trilinear);
    std::printf("ratio PBR / unlit: frame %.2f, scene pass %.2f\n", lit->wallMs / unlit->wallMs, lit->sceneMs / unlit->sceneMs);
    return 0;
}
