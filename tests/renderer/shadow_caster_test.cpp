// Which lights cast (renderer/shadow_caster.h): up to four, the brightest by illuminance at the centre of
// the bounds first, as long as their layers fit in the shadow array (a cube takes six).
#include "../../renderer/shadow_caster.h"

#include <gtest/gtest.h>

using namespace vitrine;
using namespace vitrine::render;

namespace {

// Bounds: a 400 x 400 x 40 mm box centred at the origin (radius about 284 mm).
SceneFraming box() {
    SceneFraming f;
    f.bounds.min = glm::vec3(-200.0f, -200.0f, -20.0f);
    f.bounds.max = glm::vec3(200.0f, 200.0f, 20.0f);
    return f;
}

gpu::GpuLight directional(float lux) {
    gpu::GpuLight l{};
    l.positionType = glm::vec4(0, 0, 0, float(gpu::kLightDirectional));
    l.directionRange = glm::vec4(0, 0, -1, 0);
    l.colorIntensity = glm::vec4(1, 1, 1, lux);
    return l;
}

gpu::GpuLight point(glm::vec3 posM, float cd) {
    gpu::GpuLight l{};
    l.positionType = glm::vec4(posM, float(gpu::kLightPoint));
    l.colorIntensity = glm::vec4(1, 1, 1, cd);
    return l;
}

} // namespace

TEST(ShadowCaster, theFourBrightestByIlluminanceAtTheCentreCast) {
    // Illuminance at the centre: 1, 5, 3, 0.5 lux directional; a point of 0.1 cd 0.1 m away = 10 lux.
    std::vector<gpu::GpuLight> lights = {directional(1.0f), directional(5.0f), directional(3.0f), directional(0.5f),
                                         point(glm::vec3(0, 0, 0.1f), 0.1f)};
    gpu::FrameUniforms u{};
    setupShadowCaster(u, lights, lights.size(), box());
    ASSERT_EQ(u.counts.w, 4);
    EXPECT_EQ(u.counts.y, 4) << "the brightest caster (it steers the parallax self-shadow)";
    const int order[4] = {4, 1, 2, 0};
    for (int c = 0; c < 4; ++c) EXPECT_EQ(u.shadows[c].index.x, order[c]) << "caster " << c;
    // The point light is inside the bounds: a cube in layers 0-5; the directional lights one layer each.
    EXPECT_EQ(int(u.shadows[0].light.w), gpu::kShadowCube);
    EXPECT_EQ(u.shadows[0].index.y, 0);
    for (int c = 1; c < 4; ++c) {
        EXPECT_EQ(int(u.shadows[c].light.w), gpu::kShadowOrtho);
        EXPECT_EQ(u.shadows[c].index.y, 5 + c);
    }
    EXPECT_EQ(shadowLayersUsed(u), 9);
}

TEST(ShadowCaster, aCubeThatDoesNotFitIsSkippedAndALaterSmallerOneStillCasts) {
    // By illuminance at the centre: a point inside (cube, 30 lux), a directional (20 lux, one layer),
    // a second point inside (20 / 1.25 = 16 lux: its cube would need layers 7-12 of 0-11, skipped), a
    // point outside the bounds (1 lux, one perspective layer: fits) and a dim point inside (skipped).
    std::vector<gpu::GpuLight> lights = {point(glm::vec3(0, 0, 0.1f), 0.3f), directional(20.0f),
                                         point(glm::vec3(0.05f, 0, 0.1f), 0.2f), point(glm::vec3(0, 0, 1.0f), 1.0f),
                                         point(glm::vec3(0, 0.1f, 0.1f), 0.005f)};
    gpu::FrameUniforms u{};
    setupShadowCaster(u, lights, lights.size(), box());
    ASSERT_EQ(u.counts.w, 3);
    EXPECT_EQ(u.shadows[0].index.x, 0);
    EXPECT_EQ(int(u.shadows[0].light.w), gpu::kShadowCube);
    EXPECT_EQ(u.shadows[1].index.x, 1);
    EXPECT_EQ(u.shadows[1].index.y, 6);
    EXPECT_EQ(u.shadows[2].index.x, 3) << "the second cube does not fit; the outside light does";
    EXPECT_EQ(int(u.shadows[2].light.w), gpu::kShadowPerspective);
    EXPECT_EQ(u.shadows[2].index.y, 7);
    EXPECT_EQ(shadowLayersUsed(u), 8);
}

TEST(ShadowCaster, emptyBoundsOrNoLightCastNothing) {
    gpu::FrameUniforms u{};
    std::vector<gpu::GpuLight> lights = {directional(1.0f)};
    setupShadowCaster(u, lights, lights.size(), SceneFraming{});
    EXPECT_EQ(u.counts.w, 0);
    EXPECT_EQ(u.counts.y, -1);
    lights[0].colorIntensity.w = 0.0f;
    setupShadowCaster(u, lights, lights.size(), box());
    EXPECT_EQ(u.counts.w, 0);
    EXPECT_EQ(shadowLayersUsed(u), 0);
}
