// White furnace (Heitz's test, as used by Filament and Karis): spheres of albedo 1 in a uniform white
// environment must neither gain energy (no pixel brighter than the environment) nor lose much of it.
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace vitrine;

TEST(WhiteFurnace, albedoOneSpheresStayWithinThreePercentBelowTheEnvironment) {
    // Row 0: dielectric (F0 = 0.04, white diffuse); row 1: metal (F0 = 1). Roughness 0 .. 1.
    constexpr int kColumns = 6;
    asset::Scene scene;
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < kColumns; ++i)
            test::addObject(scene, test::uvSphere(40.0f, glm::vec3(-250.0f + 100.0f * float(i), row ? -50.0f : 50.0f, 0), 64, 128),
                            test::pbr(glm::vec3(1.0f), float(row), float(i) / float(kColumns - 1)));
    test::addOrthoCamera(scene, 100.0f);
    render::RenderSettings s;
    s.width = 600;
    s.height = 200;
    s.camera.kind = render::CameraSpec::Kind::Gltf;
    s.environment.kind = render::EnvironmentSpec::Kind::Uniform;
    s.environment.radiance = glm::vec3(1.0f);
    s.format = render::OutputFormat::Exr; // linear radiance, no clamp: gains above 1 stay visible
    int validation = -1;
    auto img = render::renderOffscreen(scene, s, &validation);
    ASSERT_TRUE(img.ok()) << img.message();
    EXPECT_EQ(validation, 0);
    ASSERT_NEAR(img->get(0, 0, 0), 1.0f, 1e-6f); // the environment itself

    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < kColumns; ++i) {
            const int cx = 50 + 100 * i, cy = row ? 150 : 50;
            double sum = 0, lo = 1e9, hi = 0;
            int n = 0;
            for (int y = cy - 39; y <= cy + 39; ++y)
                for (int x = cx - 39; x <= cx + 39; ++x) {
                    if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > 38 * 38) continue; // inside the silhouette
                    for (int c = 0; c < 3; ++c) {
                        const double v = img->get(x, y, c);
                        sum += v, lo = std::min(lo, v), hi = std::max(hi, v), ++n;
                    }
                }
            const double mean = sum / n;
            std::printf("%s roughness %.1f: radiance mean %.4f min %.4f max %.4f\n", row ? "metal     " : "dielectric",
                        double(i) / (kColumns - 1), mean, lo, hi);
            EXPECT_LE(hi, 1.0 + 2e-3) << "energy gain, row " << row << " sphere " << i;
            EXPECT_GE(mean, 0.97) << "energy loss, row " << row << " sphere " << i;
            EXPECT_GE(lo, 0.90) << "row " << row << " sphere " << i;
        }
}
