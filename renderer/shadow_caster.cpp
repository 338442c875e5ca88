// The shadow-casting lights, their projections and the shadow depth array (shadow_caster.h).
#include "shadow_caster.h"

#include "vitrine/renderer/vk_check.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vitrine::render {

namespace {

constexpr float kPi = 3.14159265f;

float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// Illuminance (lux, times the colour's luminance) of light l at point p, without the spot cone: a spot
// aimed past the centre still lights (and shadows) part of the scene. KHR_lights_punctual range window.
float illuminanceAt(const gpu::GpuLight& l, glm::vec3 p, float radius) {
    const float e = l.colorIntensity.w * luminance(glm::vec3(l.colorIntensity));
    if (int(l.positionType.w) == gpu::kLightDirectional) return e;
    const glm::vec3 d = glm::vec3(l.positionType) - p;
    const float d2 = std::max(glm::dot(d, d), 1e-4f * radius * radius);
    float w = 1.0f;
    if (const float range = l.directionRange.w; range > 0.0f) {
        const float r = d2 / (range * range);
        w = std::clamp(1.0f - r * r, 0.0f, 1.0f);
        w *= w;
    }
    return e * w / d2;
}

// Perspective layer from pos looking along dir with the given half angle (Williams 1978 with a projective
// light frustum); near and far bracket the bounding sphere.
glm::mat4 perspectiveLayer(glm::vec3 pos, glm::vec3 dir, float halfAngle, glm::vec3 centre, float radius) {
    const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const float dist = glm::length(centre - pos);
    const float far = dist + radius;
    const float near = std::max(dist - radius, far * 1e-3f);
    return glm::perspectiveRH_ZO(2.0f * halfAngle, 1.0f, near, far) * glm::lookAt(pos, pos + dir, up);
}

} // namespace

void setupShadowCaster(gpu::FrameUniforms& u, const std::vector<gpu::GpuLight>& lights, size_t n, const SceneFraming& framing) {
    u.counts.y = -1;
    u.counts.w = 0;
    if (framing.bounds.empty()) return;
    const glm::vec3 centre = framing.bounds.center() * kMmToMetres;
    const float radius = std::max(0.5f * framing.bounds.diagonal() * kMmToMetres, 1e-6f);
    n = std::min(n, lights.size());
    std::vector<float> e(n);
    for (size_t i = 0; i < n; ++i) e[i] = illuminanceAt(lights[i], centre, radius);
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return e[a] > e[b]; });

    const float size = float(gpu::kShadowMapSize);
    int casters = 0, layer = 0;
    for (size_t i : order) {
        if (casters == gpu::kMaxShadowCasters) break;
        if (!(e[i] > 0.0f)) break;
        const gpu::GpuLight& l = lights[i];
        const int type = int(l.positionType.w);
        const glm::vec3 pos = glm::vec3(l.positionType);
        const float dist = glm::length(centre - pos);
        const bool cube = type == gpu::kLightPoint && dist <= 1.02f * radius;
        const int need = cube ? 6 : 1;
        if (layer + need > gpu::kMaxShadowLayers) continue;
        gpu::GpuShadow& s = u.shadows[casters];
        s.index = glm::ivec4(int(i), layer, 0, 0);
        if (type == gpu::kLightDirectional) {
            const glm::vec3 dir = glm::vec3(l.directionRange);
            const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
            const glm::mat4 view = glm::lookAt(centre - dir * (2.0f * radius), centre, up);
            u.shadowViewProj[layer] = glm::orthoRH_ZO(-radius, radius, -radius, radius, 0.0f, 4.0f * radius) * view;
            s.params = glm::vec4(2.0f * radius / size, 2.5f, 0.5f, 1.0f / size);
            s.light = glm::vec4(0.0f, 0.0f, 0.0f, float(gpu::kShadowOrtho));
        } else if (cube) {
            // Six faces; each a little wider than 90 degrees (tan = 1 / (1 - 16 / size), 8 texels on each
            // side) so that a lookup near a face's edge, plus its PCF disc, stays inside that face.
            const float tanHalf = 1.0f / (1.0f - 16.0f / size);
            const float far = dist + radius, near = far * 1e-3f;
            const glm::mat4 proj = glm::perspectiveRH_ZO(2.0f * std::atan(tanHalf), 1.0f, near, far);
            const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
            for (int f = 0; f < 6; ++f) {
                const glm::vec3 up = f == 2 || f == 3 ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
                u.shadowViewProj[layer + f] = proj * glm::lookAt(pos, pos + axes[f], up);
            }
            s.params = glm::vec4(2.0f * tanHalf / size, 2.5f, 0.5f, 1.0f / size);
            s.light = glm::vec4(pos, float(gpu::kShadowCube));
        } else {
            // Spot: its outer cone. Point outside the bounding sphere: the cone that just holds the sphere
            // (half angle asin(radius / distance)); every shadow the scene can cast lies inside it.
            glm::vec3 dir;
            float halfAngle;
            if (type == gpu::kLightSpot) {
                dir = glm::vec3(l.directionRange);
                halfAngle = l.spot.z;
            } else {
                dir = (centre - pos) / dist;
                halfAngle = std::asin(std::min(radius / dist, 1.0f));
            }
            halfAngle = std::clamp(halfAngle, 0.01f, 85.0f * kPi / 180.0f);
            u.shadowViewProj[layer] = perspectiveLayer(pos, dir, halfAngle, centre, radius);
            // Texel size at unit distance from the light; the shader scales it by the receiver's distance.
            s.params = glm::vec4(2.0f * std::tan(halfAngle) / size, 2.5f, 0.5f, 1.0f / size);
            s.light = glm::vec4(pos, float(gpu::kShadowPerspective));
        }
        if (casters == 0) u.counts.y = int(i);
        ++casters;
        layer += need;
    }
    u.counts.w = casters;
}

int shadowLayersUsed(const gpu::FrameUniforms& u) {
    int layers = 0;
    for (int c = 0; c < u.counts.w; ++c)
        layers = std::max(layers, u.shadows[c].index.y + (int(u.shadows[c].light.w) == gpu::kShadowCube ? 6 : 1));
    return layers;
}

ShadowArray createShadowArray(vk::Context& ctx, VkFormat format) {
    const VkDevice d = ctx.device();
    const uint32_t side = uint32_t(gpu::kShadowMapSize), count = uint32_t(gpu::kMaxShadowLayers);
    ShadowArray out;
    out.array = vk::createImage(ctx, side, side, format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, 1,
                                VK_IMAGE_ASPECT_DEPTH_BIT, VK_SAMPLE_COUNT_1_BIT, {count, 0, VK_IMAGE_VIEW_TYPE_2D_ARRAY});
    const VkImage image = out.array.image;
    // One 2D view per layer, for rendering into it (the array view above is what the shader samples).
    for (uint32_t k = 0; k < count; ++k) {
        VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vci.image = image;
        vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vci.format = format;
        vci.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, k, 1};
        VkImageView view;
        VK_CHECK(vkCreateImageView(d, &vci, nullptr, &view));
        out.layers.emplace_back(d, view);
    }
    return out;
}

} // namespace vitrine::render
