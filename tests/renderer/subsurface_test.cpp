// Screen-space subsurface scattering (shaders/sss.frag.glsl, shaders/subsurface.glsl), headless on
// lavapipe with the validation layer on: the pass only redistributes diffuse light, widens a sharp
// shadow edge on marble as the Burley profile predicts, leaves materials that do not scatter bit for
// bit unchanged, and goldens of a side-lit marble sphere with and without it.
#include "golden.h"
#include "render_fixture.h"
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

using namespace vitrine;
using namespace vitrine::render;

namespace {

class Subsurface : public test::RenderFixture {};

constexpr double kPi = std::numbers::pi;

RenderSettings fileCamera(int w, int h, bool subsurface) {
    RenderSettings r;
    r.width = w;
    r.height = h;
    r.camera.kind = CameraSpec::Kind::Gltf;
    r.environment.kind = EnvironmentSpec::Kind::None;
    r.format = OutputFormat::Exr;
    r.subsurface = subsurface;
    return r;
}

// Marble-like: Lambertian albedo 0.8, KHR_materials_volume thickness 10 mm (so it scatters) and the
// diffuse mean free path `mfpMm` as its attenuationDistance (subsurface.glsl).
asset::Material marble(float mfpMm) {
    asset::Material m = test::lambertian(glm::vec3(0.8f));
    m.thicknessFactor = 10.0f;
    m.attenuationDistanceMm = mfpMm;
    return m;
}

double meanOf(const ImageData& img, int c) {
    double sum = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) sum += img.get(x, y, c);
    return sum / (double(img.width) * img.height);
}

// A 400 mm marble floor at z = 0 facing the orthographic camera (half-height 30 mm), lit by pi lux
// travelling along (1, 0, -1)/sqrt 2; an occluder quad at z = 40 mm over x <= -40 mm (out of view)
// casts a straight shadow edge along x = 0.
asset::Scene shadowEdgeScene(float mfpMm) {
    asset::Scene s;
    test::addObject(s, test::quad(400.0f, glm::vec3(0)), marble(mfpMm));
    asset::Primitive occ = test::quad(200.0f, glm::vec3(-140.0f, 0.0f, 40.0f));
    test::addObject(s, std::move(occ), test::lambertian(glm::vec3(0.5f)));
    test::addOrthoCamera(s, 30.0f);
    return s;
}

RenderSettings edgeSettings(bool subsurface) {
    RenderSettings r = fileCamera(256, 256, subsurface);
    r.lights.push_back({glm::normalize(glm::vec3(1, 0, -1)), float(kPi), glm::vec3(1)});
    return r;
}

// 10-90 % width (px) of the rising edge in green along the middle row, from linearly interpolated
// crossings; lo/hi: the levels far left (shadow) and far right (lit).
double edgeWidth(const ImageData& img) {
    const int y = img.height / 2;
    const double lo = img.get(8, y, 1), hi = img.get(img.width - 9, y, 1);
    auto crossing = [&](double level) {
        const double v = lo + level * (hi - lo);
        for (int x = 1; x < img.width; ++x) {
            const double a = img.get(x - 1, y, 1), b = img.get(x, y, 1);
            if (a < v && b >= v) return x - 1 + (v - a) / (b - a);
        }
        return -1.0;
    };
    return crossing(0.9) - crossing(0.1);
}

// The Burley profile's edge: 10-90 % width in units of d. The edge spread is the integral of the
// line-spread function p(u) = (K0(|u|) + K0(|u|/3)) / (4 pi) (sss.frag.glsl), symmetric about 0, so
// the width is 2 u90 with integral_0^u90 p = 0.4. Midpoint rule on a fine grid (K0 from libstdc++).
double burleyEdgeWidthInD() {
    const double du = 1e-4;
    double integral = 0;
    for (double u = du / 2;; u += du) {
        integral += du * (std::cyl_bessel_k(0.0, u) + std::cyl_bessel_k(0.0, u / 3.0)) / (4.0 * kPi);
        if (integral >= 0.4) return 2.0 * u;
    }
}

} // namespace

TEST_F(Subsurface, passOnlyRedistributesLight) {
    // Uniformly lit flat translucent quad (60 % of the view, black around it), and the marble floor
    // with a shadow edge: the image mean is the same with and without the pass (bound 0.5 %).
    asset::Scene quadScene;
    test::addObject(quadScene, test::quad(60.0f, glm::vec3(0)), marble(3.0f));
    test::addOrthoCamera(quadScene, 50.0f);
    RenderSettings r = fileCamera(128, 128, true);
    r.lights.push_back({glm::vec3(0, 0, -1), float(kPi), glm::vec3(1)});
    RenderSettings off = r;
    off.subsurface = false;
    const ImageData a = render(quadScene, r), b = render(quadScene, off);
    const ImageData e1 = render(shadowEdgeScene(1.5f), edgeSettings(true)), e0 = render(shadowEdgeScene(1.5f), edgeSettings(false));
    ASSERT_FALSE(a.empty() || b.empty() || e1.empty() || e0.empty());
    for (int c = 0; c < 3; ++c) {
        const double ma = meanOf(a, c), mb = meanOf(b, c), ea = meanOf(e1, c), eb = meanOf(e0, c);
        std::printf("channel %d: quad mean %.6f on, %.6f off; shadow edge mean %.6f on, %.6f off\n", c, ma, mb, ea, eb);
        EXPECT_NEAR(ma, mb, 0.005 * mb);
        EXPECT_NEAR(ea, eb, 0.005 * eb);
    }
    // Well inside the uniformly lit quad nothing changes: 0.8 * pi lux / pi.
    EXPECT_NEAR(a.get(64, 64, 1), 0.8, 0.002);
}

TEST_F(Subsurface, shadowEdgeWidensWithTheMeanFreePath) {
    // Camera: 256 px over 60 mm. d = l / s(A), s(0.8) = 1.9 - 0.8 = 1.1 [CB15]; the edge's 10-90 %
    // width is w_u * d pixels, combined in quadrature with the shadow map's own soft edge (without the pass).
    const double pxPerMm = 256.0 / 60.0, s = 1.9 - 0.8, wu = burleyEdgeWidthInD();
    const double w0 = edgeWidth(render(shadowEdgeScene(0.5f), edgeSettings(false)));
    const auto dir = test::scratchDir("subsurface");
    double widths[2];
    const float mfps[2] = {0.5f, 1.5f};
    for (int k = 0; k < 2; ++k) {
        const ImageData img = render(shadowEdgeScene(mfps[k]), edgeSettings(true));
        ASSERT_FALSE(img.empty());
        (void)writeImage(dir / ("edge_mfp" + std::to_string(k) + ".exr"), img);
        widths[k] = edgeWidth(img);
        const double d = mfps[k] / s * pxPerMm;
        const double expected = std::sqrt(wu * wu * d * d + w0 * w0);
        std::printf("mfp %.1f mm: d %.2f px, 10-90 %% edge width %.2f px (without the pass %.2f px; Burley %.2f d -> expected %.2f px)\n",
                    mfps[k], d, widths[k], w0, wu, expected);
        EXPECT_NEAR(widths[k], expected, 0.15 * expected);
    }
    EXPECT_GT(widths[1], 2.0 * widths[0]);
    EXPECT_GT(widths[0], w0 + 1.0);
}

TEST_F(Subsurface, materialsThatDoNotScatterAreBitIdentical) {
    // An opaque sphere beside a marble one: with the pass on and off, every pixel left of the marble
    // sphere's silhouette (x < 40 % of the width, the opaque sphere and the background) is identical;
    // a scene without scattering materials is identical everywhere.
    asset::Scene s;
    test::addObject(s, test::uvSphere(20.0f, glm::vec3(-25, 0, 0)), test::pbr(glm::vec3(0.7f, 0.5f, 0.3f), 0.0f, 0.4f));
    test::addObject(s, test::uvSphere(20.0f, glm::vec3(25, 0, 0)), marble(2.0f));
    test::addOrthoCamera(s, 30.0f);
    RenderSettings r = fileCamera(160, 96, true);
    r.format = OutputFormat::Png16;
    r.environment.kind = EnvironmentSpec::Kind::Studio;
    r.lights.push_back({glm::normalize(glm::vec3(-1, -0.3f, -0.5f)), float(kPi), glm::vec3(1)});
    RenderSettings off = r;
    off.subsurface = false;
    const ImageData on = render(s, r), no = render(s, off);
    ASSERT_FALSE(on.empty() || no.empty());
    size_t differ = 0, differRight = 0;
    for (int y = 0; y < on.height; ++y)
        for (int x = 0; x < on.width; ++x)
            for (int c = 0; c < 3; ++c)
                if (on.get(x, y, c) != no.get(x, y, c)) (x < on.width * 2 / 5 ? differ : differRight)++;
    EXPECT_EQ(differ, 0u) << "pixels of the opaque sphere or background changed";
    EXPECT_GT(differRight, 100u) << "the marble sphere did not change at all";

    asset::Scene opaque = s;
    opaque.materials[1] = test::lambertian(glm::vec3(0.8f));
    const ImageData a = render(opaque, r), b = render(opaque, off);
    ASSERT_EQ(a.bytes.size(), b.bytes.size());
    EXPECT_EQ(std::memcmp(a.bytes.data(), b.bytes.data(), a.bytes.size()), 0);
}

TEST_F(Subsurface, goldensOfASideLitMarbleSphere) {
    // A 30 mm marble sphere (default mean free path, 5.6 mm) lit from its right side (pi lux) under a
    // dim studio environment; with the pass the terminator softens and light bleeds into the shadow.
    asset::Scene s;
    asset::Material m = test::pbr(glm::vec3(0.85f, 0.84f, 0.8f), 0.0f, 0.35f);
    m.diffuseTransmissionFactor = 0.2f;
    m.thicknessFactor = 20.0f;
    test::addObject(s, test::uvSphere(30.0f, glm::vec3(0)), m);
    test::addOrthoCamera(s, 40.0f);
    RenderSettings r = fileCamera(200, 200, true);
    r.format = OutputFormat::Png8;
    r.environment.kind = EnvironmentSpec::Kind::Studio;
    r.environment.intensity = 0.15f;
    r.lights.push_back({glm::normalize(glm::vec3(-1, -0.2f, -0.15f)), float(kPi), glm::vec3(1)});
    RenderSettings off = r;
    off.subsurface = false;
    const ImageData with = render(s, r), without = render(s, off);
    ASSERT_FALSE(with.empty() || without.empty());
    EXPECT_TRUE(test::matchesGolden("marble_sphere_sss", with));
    EXPECT_TRUE(test::matchesGolden("marble_sphere_no_sss", without));
}
