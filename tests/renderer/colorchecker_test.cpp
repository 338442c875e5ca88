// Calibrated output reproduces measured colour: a ColorChecker Classic rendered head-on in calibrated
// mode returns the reference colours (issue: "proof that the output is colour-calibrated").
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::colour;

TEST(ColorChecker, calibratedRenderReproducesXRite2014ReferenceWithinHalfDeltaE00) {
    const auto csv = test::readCsv(test::sharedDataDir() / "colorchecker_refs.csv");
    std::vector<Vec3> refs;
    for (const auto& r : csv.rows)
        if (r.size() >= 5 && r[4] == "X-Rite_after_Nov2014_D50") refs.push_back({std::stod(r[1]), std::stod(r[2]), std::stod(r[3])});
    ASSERT_EQ(refs.size(), 24u);

    // 24 flat Lambertian patches (KHR_materials_specular specularFactor = 0), 6 x 4, 40 mm pitch.
    asset::Scene scene;
    std::vector<Vec3> expectedLab;
    for (int i = 0; i < 24; ++i) {
        Vec3 rgb = labD50ToLinearSrgb(refs[size_t(i)]);
        for (double& c : rgb) c = std::clamp(c, 0.0, 1.0); // a patch outside sRGB is compared with its clipped value
        expectedLab.push_back(linearSrgbToLabD50(rgb));
        const float x = -100.0f + 40.0f * float(i % 6), y = 60.0f - 40.0f * float(i / 6);
        test::addObject(scene, test::quad(36.0f, glm::vec3(x, y, 0)),
                        test::lambertian(glm::vec3(float(rgb[0]), float(rgb[1]), float(rgb[2]))));
    }
    test::addOrthoCamera(scene, 80.0f); // 240 x 160 mm seen at 3:2

    render::RenderSettings s;
    s.width = 240;
    s.height = 160;
    s.camera.kind = render::CameraSpec::Kind::Gltf;
    s.environment.kind = render::EnvironmentSpec::Kind::None;
    s.lights.push_back({glm::vec3(0, 0, -1), 3.14159265f, glm::vec3(1)}); // pi lux along the view direction
    s.exposureStops = 0;
    int validation = -1;
    auto img = render::renderOffscreen(scene, s, &validation);
    ASSERT_TRUE(img.ok()) << img.message();
    EXPECT_EQ(validation, 0);
    (void)writeImage(test::outputDir() / "colorchecker.png", *img);

    double sum = 0, worst = 0;
    for (int i = 0; i < 24; ++i) {
        const int px = 20 + 40 * (i % 6), py = 20 + 40 * (i / 6); // patch centres in pixels (1 px per mm)
        const Vec3 encoded{img->get(px, py, 0), img->get(px, py, 1), img->get(px, py, 2)};
        const double de = deltaE2000(linearSrgbToLabD50(srgbDecode(encoded)), expectedLab[size_t(i)]);
        sum += de;
        worst = std::max(worst, de);
        std::printf("patch %2d  dE00 %.3f\n", i + 1, de);
    }
    std::printf("ColorChecker X-Rite 2014, calibrated png8: mean dE00 %.3f, max %.3f\n", sum / 24, worst);
    EXPECT_LT(sum / 24, 0.5);
    EXPECT_LT(worst, 1.0);
}

TEST(DeviceSelection, forcedDeviceNameThatDoesNotExistIsAnErrorListingTheDevices) {
    setenv("VITRINE_DEVICE", "no-such-gpu-9000", 1);
    auto ctx = vk::Context::create();
    unsetenv("VITRINE_DEVICE");
    ASSERT_FALSE(ctx.ok());
    EXPECT_NE(ctx.message().find("no-such-gpu-9000"), std::string::npos) << ctx.message();
    EXPECT_NE(ctx.message().find("devices:"), std::string::npos) << ctx.message();
    setenv("VITRINE_DEVICE", "llvmpipe", 1);
    auto lvp = vk::Context::create();
    unsetenv("VITRINE_DEVICE");
    ASSERT_TRUE(lvp.ok()) << lvp.message();
    EXPECT_NE((*lvp)->deviceName().find("llvmpipe"), std::string::npos);
}
