#pragma once
// The floor-and-occluder shadow scenes of the spot and point light tests: a 200 x 200 mm floor at z = 0
// under a 40 mm occluder, seen from straight above at 1 px per mm, lit by a light 500 mm over (100, 0).
#include "vitrine/colour.h"
#include "vitrine/renderer/render_settings.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vitrine::test {

inline render::RenderSettings floorTopView() {
    render::RenderSettings r;
    r.width = r.height = 200; // 1 px per mm, x from -100 to 100, y from 100 (top) to -100
    r.camera.kind = render::CameraSpec::Kind::Gltf;
    r.environment.kind = render::EnvironmentSpec::Kind::None;
    return r;
}

inline int greenU8(const ImageData& img, int x, int y) { return img.bytes[(size_t(y) * img.width + x) * img.channels + 1]; }

// The occluder's span x in [-20, 20] mm projects from the light at (100, 0, 500) mm onto the floor as
// 100 + (x - 100) * 500 / 400: [-50, 0]. Inside it the floor is black; outside it is lit by I cos(theta) / d^2
// (a Lambertian floor of albedo 0.5, calibrated output).
inline void expectOccluderShadow(const ImageData& img, float candela) {
    auto litFloor = [&](float xMm, float yMm) {
        const glm::vec3 p(xMm * 1e-3f, yMm * 1e-3f, 0.0f), light(0.1f, 0.0f, 0.5f);
        const glm::vec3 d = light - p;
        const double E = candela * (d.z / glm::length(d)) / glm::dot(d, d);
        return int(std::lround(colour::srgbEncode(std::clamp(0.5 * E / 3.14159265, 0.0, 1.0)) * 255.0));
    };
    const int shadowed = greenU8(img, 100 - 35, 100), lit = greenU8(img, 100 + 70, 100), litFar = greenU8(img, 100 - 70, 100);
    std::printf("floor at x = -35 mm (shadow) %d, x = +70 mm %d (analytic %d), x = -70 mm %d (analytic %d)\n", shadowed, lit,
                litFloor(70, 0), litFar, litFloor(-70, 0));
    EXPECT_LE(shadowed, 2) << "inside the shadow";
    EXPECT_NEAR(lit, litFloor(70, 0), 1);
    EXPECT_NEAR(litFar, litFloor(-70, 0), 1) << "lit floor beyond the shadow";
    EXPECT_NEAR(greenU8(img, 100 - 35, 100 - 40), litFloor(-35, 40), 1) << "beside the shadow";
}

} // namespace vitrine::test
