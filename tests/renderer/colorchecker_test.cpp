// Calibrated output reproduces measured colour: a ColorChecker Classic rendered head-on in calibrated
// mode returns the reference colours (issue: "proof that the output is colour-calibrated").
// The two sides share no conversion: the patches' base colours come from the reference CIELAB by this
// file's own Lab -> XYZ -> linear sRGB (published constants, below), the rendered pixels go back to CIELAB
// through the project's colour.h, and each is judged by CIEDE2000 (colour.h; tests/importer/colour_test.cpp
// checks it against all 34 pairs of Sharma, Wu & Dalal 2005) against the reference CIELAB as read from
// colorchecker_refs.csv. A wrong white point, adaptation or matrix on either side therefore shows.
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::colour;

namespace {

// D50 white and the Bradford-adapted matrices between CIE XYZ (D50) and linear sRGB (D65 primaries and
// white) as Lindbloom publishes them ("RGB/XYZ Matrices", brucelindbloom.com, sRGB with the Bradford
// adaptation to D50); the pair are each other's inverse to 1e-7.
constexpr double kD50[3] = {0.96422, 1.0, 0.82521};
constexpr double kXyzD50ToSrgb[3][3] = {{3.1338561, -1.6168667, -0.4906146}, {-0.9787684, 1.9161415, 0.0334540}, {0.0719453, -0.2289914, 1.4052427}};
constexpr double kSrgbToXyzD50[3][3] = {{0.4360747, 0.3850649, 0.1430804}, {0.2225045, 0.7168786, 0.0606169}, {0.0139322, 0.0971045, 0.7141733}};

Vec3 mul(const double (&m)[3][3], const Vec3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// CIE 15:2004 §8.2.1, with its inverse: f(t) = t^(1/3) above (6/29)^3, else t / (3 (6/29)^2) + 4/29.
constexpr double kDelta = 6.0 / 29.0;
double labF(double t) { return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0; }
double labFInv(double f) { return f > kDelta ? f * f * f : 3 * kDelta * kDelta * (f - 4.0 / 29.0); }

Vec3 labD50ToLinearSrgbHere(const Vec3& lab) {
    const double fy = (lab[0] + 16) / 116, fx = fy + lab[1] / 500, fz = fy - lab[2] / 200;
    return mul(kXyzD50ToSrgb, {labFInv(fx) * kD50[0], labFInv(fy) * kD50[1], labFInv(fz) * kD50[2]});
}

Vec3 linearSrgbToLabD50Here(const Vec3& rgb) {
    const Vec3 xyz = mul(kSrgbToXyzD50, rgb);
    const double fx = labF(xyz[0] / kD50[0]), fy = labF(xyz[1] / kD50[1]), fz = labF(xyz[2] / kD50[2]);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

} // namespace

TEST(ColorChecker, calibratedRenderReproducesXRite2014ReferenceWithinHalfDeltaE00) {
    const auto csvPath = test::sharedDataDir() / "colorchecker_refs.csv";
    ASSERT_TRUE(std::filesystem::is_regular_file(csvPath)) << "missing reference data " << csvPath
                                                           << " (the repository's data/colour folder)";
    const auto csv = test::readCsv(csvPath);
    std::vector<Vec3> refs;
    std::vector<std::string> names;
    for (const auto& r : csv.rows)
        if (r.size() >= 5 && r[4] == "X-Rite_after_Nov2014_D50") refs.push_back({std::stod(r[1]), std::stod(r[2]), std::stod(r[3])}), names.push_back(r[0]);
    ASSERT_EQ(refs.size(), 24u);

    // 24 flat Lambertian patches (KHR_materials_specular specularFactor = 0), 6 x 4, 40 mm pitch.
    asset::Scene scene;
    std::vector<bool> clipped(24, false);
    std::vector<Vec3> clippedLab(24);
    for (int i = 0; i < 24; ++i) {
        Vec3 rgb = labD50ToLinearSrgbHere(refs[size_t(i)]);
        for (double& c : rgb)
            if (c < 0 || c > 1) clipped[size_t(i)] = true, c = std::clamp(c, 0.0, 1.0);
        // A patch outside the sRGB gamut is judged against the colour it was clipped to.
        clippedLab[size_t(i)] = linearSrgbToLabD50Here(rgb);
        const float x = -100.0f + 40.0f * float(i % 6), y = 60.0f - 40.0f * float(i / 6);
        test::addObject(scene, test::quad(36.0f, glm::vec3(x, y, 0)),
                        test::lambertian(glm::vec3(float(rgb[0]), float(rgb[1]), float(rgb[2]))));
    }
    // Of the 24, only cyan (patch 18, a* -29.7, b* -28.3) lies outside sRGB: its red is -0.044.
    EXPECT_EQ(std::count(clipped.begin(), clipped.end(), true), 1);
    EXPECT_TRUE(clipped[17]) << names[17];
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
    int inGamut = 0;
    for (int i = 0; i < 24; ++i) {
        const int px = 20 + 40 * (i % 6), py = 20 + 40 * (i / 6); // patch centres in pixels (1 px per mm)
        const Vec3 encoded{img->get(px, py, 0), img->get(px, py, 1), img->get(px, py, 2)};
        const Vec3 measured = linearSrgbToLabD50(srgbDecode(encoded));
        if (clipped[size_t(i)]) {
            const double de = deltaE2000(measured, clippedLab[size_t(i)]);
            std::printf("patch %2d %-22s dE00 %.3f from its sRGB-clipped colour (%.3f from the reference, the clipping)\n", i + 1,
                        names[size_t(i)].c_str(), de, deltaE2000(measured, refs[size_t(i)]));
            EXPECT_LT(de, 1.0) << "patch " << i + 1 << " " << names[size_t(i)];
            continue;
        }
        const double de = deltaE2000(measured, refs[size_t(i)]);
        sum += de, ++inGamut;
        worst = std::max(worst, de);
        std::printf("patch %2d %-22s dE00 %.3f\n", i + 1, names[size_t(i)].c_str(), de);
        EXPECT_LT(de, 1.0) << "patch " << i + 1 << " " << names[size_t(i)];
    }
    std::printf("ColorChecker X-Rite 2014, calibrated png8, %d patches in sRGB vs colorchecker_refs.csv: mean dE00 %.3f, max %.3f\n",
                inGamut, sum / inGamut, worst);
    EXPECT_LT(sum / inGamut, 0.5);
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
