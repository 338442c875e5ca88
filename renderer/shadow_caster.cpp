// The shadow-casting light and its shadow map projection (shadow_caster.h).
#include "shadow_caster.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace vitrine::render {

void setupShadowCaster(gpu::FrameUniforms& u, const std::vector<gpu::GpuLight>& lights, size_t n, const SceneFraming& framing) {
    auto brightest = [&](int type) {
        int best = -1;
        for (size_t i = 0; i < n; ++i)
            if (int(lights[i].positionType.w) == type && (best < 0 || lights[i].colorIntensity.w > lights[size_t(best)].colorIntensity.w))
                best = int(i);
        return best;
    };
    int caster = brightest(gpu::kLightDirectional);
    if (caster < 0) caster = brightest(gpu::kLightSpot);
    const glm::vec3 centre = framing.bounds.center() * kMmToMetres;
    const float radius = std::max(0.5f * framing.bounds.diagonal() * kMmToMetres, 1e-6f);
    float halfAngle = 0.0f;
    glm::vec3 dir(0.0f);
    if (caster >= 0) {
        dir = glm::vec3(lights[size_t(caster)].directionRange);
        halfAngle = lights[size_t(caster)].spot.z;
    } else if (!framing.bounds.empty()) {
        // A point light outside the scene's bounding sphere: one perspective map from the light over
        // the cone that just holds the sphere (half angle asin(radius / distance)), as for a spot light.
        // Every shadow the scene can cast lies inside that cone. A point light inside the sphere casts none.
        const int point = brightest(gpu::kLightPoint);
        if (point >= 0) {
            const glm::vec3 toCentre = centre - glm::vec3(lights[size_t(point)].positionType);
            const float dist = glm::length(toCentre);
            if (dist > 1.02f * radius) {
                caster = point;
                dir = toCentre / dist;
                halfAngle = std::asin(radius / dist);
            }
        }
    }
    u.counts.y = caster;
    if (caster < 0 || framing.bounds.empty()) return;
    const gpu::GpuLight& l = lights[size_t(caster)];
    const glm::vec3 up = std::abs(dir.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const float size = float(gpu::kShadowMapSize);
    if (int(l.positionType.w) == gpu::kLightDirectional) {
        const glm::mat4 view = glm::lookAt(centre - dir * (2.0f * radius), centre, up);
        const glm::mat4 proj = glm::orthoRH_ZO(-radius, radius, -radius, radius, 0.0f, 4.0f * radius);
        u.shadowViewProj = proj * view;
        u.shadowParams = glm::vec4(2.0f * radius / size, 2.5f, 0.5f, 1.0f / size);
        u.shadowLight = glm::vec4(0.0f);
        return;
    }
    // Spot (or point, above): a perspective map from the light (Williams 1978 with a projective light frustum).
    const glm::vec3 pos = glm::vec3(l.positionType);
    halfAngle = std::clamp(halfAngle, 0.01f, 85.0f * 3.14159265f / 180.0f);
    const float dist = glm::length(centre - pos);
    const float far = dist + radius;
    const float near = std::max(dist - radius, far * 1e-3f);
    const glm::mat4 view = glm::lookAt(pos, pos + dir, up);
    const glm::mat4 proj = glm::perspectiveRH_ZO(2.0f * halfAngle, 1.0f, near, far);
    u.shadowViewProj = proj * view;
    // Texel size at unit distance from the light; the shader scales it by the receiver's distance.
    u.shadowParams = glm::vec4(2.0f * std::tan(halfAngle) / size, 2.5f, 0.5f, 1.0f / size);
    u.shadowLight = glm::vec4(pos, 1.0f);
}

} // namespace vitrine::render
