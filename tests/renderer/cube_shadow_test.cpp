// Point lights inside the scene's bounds cast through a cube of six perspective faces, and up to four
// lights cast at once, each into its own layers of the shadow array (renderer/shadow_caster.h).
// Radiance checks read the linear EXR output: a white Lambertian surface lit head-on by pi lux has
// radiance 1, so the grey floor (albedo 0.5, roughness 1, no specular) shows 0.5 E / pi times Burley's
// retro-reflection factor (brdf.glsl; 1 + (F_D90 - 1)(1 - cos)^5 for the top view, below 0.5 % here).
#include "golden.h"
#include "render_fixture.h"
#include "scenes.h"

#include "vitrine/colour.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::render;

namespace {

constexpr double kPi = 3.14159265358979;

class CubeShadow : public test::RenderFixture {};

void addLight(asset::Scene& s, const asset::Light& l, glm::vec3 posMm) {
    s.lights.push_back(l);
    asset::Node n;
    n.light = int(s.lights.size()) - 1;
    n.local = glm::translate(glm::mat4(1.0f), posMm); // spot lights shine along local -Z (down)
    s.nodes.push_back(n);
    s.roots.push_back(int(s.nodes.size()) - 1);
}

// A 400 mm grey floor (z = 0) and a 40 mm occluder quad 40 mm above it centred at the origin.
asset::Scene floorAndOccluder(float occluderZ) {
    asset::Scene s;
    test::addObject(s, test::quad(400.0f, glm::vec3(0)), test::lambertian(glm::vec3(0.5f)));
    test::addObject(s, test::quad(40.0f, glm::vec3(0, 0, occluderZ)), test::lambertian(glm::vec3(0.9f)));
    test::addOrthoCamera(s, 100.0f);
    return s;
}

RenderSettings topView(bool linear) {
    RenderSettings r;
    r.width = r.height = 200; // 1 px per mm, x from -100 to 100, y from 100 (top) to -100
    r.camera.kind = CameraSpec::Kind::Gltf;
    r.environment.kind = EnvironmentSpec::Kind::None;
    if (linear) r.format = OutputFormat::Exr;
    return r;
}

// Pixel of the floor point (x, y) mm in the top view (pixel centres at half-millimetres).
int px(double xMm) { return int(std::floor(xMm + 100.0)); }
int py(double yMm) { return int(std::floor(100.0 - yMm)); }
double radiance(const ImageData& img, double xMm, double yMm) { return img.get(px(xMm), py(yMm), 1); }
// The floor point at pixel centre: the analytic radiance under a point light of cd candela at lightMm.
double pointRadianceAt(double xMm, double yMm, glm::dvec3 lightMm, double cd) {
    const glm::dvec3 p(xMm * 1e-3, yMm * 1e-3, 0.0);
    const glm::dvec3 d = lightMm * 1e-3 - p;
    const double cosT = d.z / glm::length(d), E = cd * cosT / glm::dot(d, d);
    const double LoH2 = 0.5 * (1.0 + cosT), fd90 = 0.5 + 2.0 * LoH2; // V = +Z, roughness 1
    return 0.5 * E / kPi * (1.0 + (fd90 - 1.0) * std::pow(1.0 - cosT, 5.0));
}
double pointRadiance(double xMm, double yMm, glm::dvec3 lightMm, double cd) {
    return pointRadianceAt(px(xMm) - 99.5, 99.5 - py(yMm), lightMm, cd);
}
double directionalRadiance(glm::dvec3 dir, double lux) {
    const double cosT = -dir.z / glm::length(dir);
    const double LoH2 = 0.5 * (1.0 + cosT), fd90 = 0.5 + 2.0 * LoH2;
    return 0.5 * lux * cosT / kPi * (1.0 + (fd90 - 1.0) * std::pow(1.0 - cosT, 5.0));
}
// Display value (0..255) of a linear radiance with the calibrated sRGB output.
double display(double L) { return colour::srgbEncode(std::clamp(L, 0.0, 1.0)) * 255.0; }

// The point light at (40, 0, 80) mm: inside the bounding sphere (radius about 283 mm around z = 20 mm).
// The occluder x in [-20, 20] at z = 40 projects onto the floor as 40 + 2 (x - 40): x in [-80, 0],
// y in [-40, 40]. The shadow spans the cube's -Z face (|x - 40| < 80) and its -X face (x < -40).
constexpr glm::dvec3 kInsideLight(40.0, 0.0, 80.0);

asset::Scene insideScene(float cd) {
    asset::Scene s = floorAndOccluder(40.0f);
    asset::Light l;
    l.type = asset::Light::Type::Point;
    l.intensity = cd;
    addLight(s, l, glm::vec3(kInsideLight));
    return s;
}

} // namespace

TEST_F(CubeShadow, pointLightInsideTheBoundsShadowsTheFloorUnderTheOccluder) {
    const double cd = 0.02;
    const ImageData img = render(insideScene(float(cd)), topView(true));
    ASSERT_FALSE(img.empty());
    // Shadow: every pixel along y = 0 and y = +-30 from x = -75 to -25 mm (across the -X / -Z face seam at
    // x = -40), at most 2/255 displayed.
    double worst = 0.0;
    for (double y : {0.0, 30.0, -30.0})
        for (double x = -75.0; x <= -25.0; x += 1.0) worst = std::max(worst, display(radiance(img, x, y)));
    std::printf("shadow under the occluder: brightest of 153 pixels %.2f / 255 (bound 2)\n", worst);
    EXPECT_LE(worst, 2.0);
    // Lit floor on the -Z, +X, +Y, -Y and -X faces: I cos(theta) / d^2 within 1 %.
    const glm::dvec2 lit[] = {{60, 0}, {40, 50}, {95, -30}, {40, 90}, {10, -85}, {-60, 60}, {-85, -50}};
    for (glm::dvec2 p : lit) {
        const double got = radiance(img, p.x, p.y), want = pointRadiance(p.x, p.y, kInsideLight, cd);
        std::printf("lit floor at (%+4.0f, %+4.0f) mm: radiance %.5f, analytic %.5f (%+.2f %%)\n", p.x, p.y, got, want,
                    100.0 * (got / want - 1.0));
        EXPECT_NEAR(got / want, 1.0, 0.01) << "at " << p.x << ", " << p.y;
    }
    // Every floor pixel away from the shadow and its penumbra (4 mm margin) and from the occluder: no
    // acne and no seam between the cube's faces (their edges cross the floor at |x - 40| = 80 and |y| = 80).
    double worstRatio = 0.0;
    int off = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const double xm = x - 99.5, ym = 99.5 - y;
            if (xm > -84 && xm < 4 && std::abs(ym) < 44) continue;
            if (std::abs(xm) < 22 && std::abs(ym) < 22) continue; // the occluder
            const double r = img.get(x, y, 1) / pointRadiance(xm, ym, kInsideLight, cd);
            worstRatio = std::max(worstRatio, std::abs(r - 1.0));
            off += std::abs(r - 1.0) > 0.01;
        }
    std::printf("lit floor, all pixels outside the shadow: largest deviation %.3f %%, %d pixels beyond 1 %%\n", 100.0 * worstRatio, off);
    EXPECT_EQ(off, 0);
}

TEST_F(CubeShadow, upsideDownSceneGivesTheMirroredImage) {
    // The whole scene (floor, occluder, lamp, camera) turned by 180 degrees about x: the floor becomes a
    // ceiling lit from below, the shadow moves from the cube's -Z face to +Z (and +Y and -Y swap), and the
    // image must be the first one mirrored top to bottom (outside the penumbra, whose pixels see the
    // faces' texel grids mirrored).
    const double cd = 0.02;
    const ImageData a = render(insideScene(float(cd)), topView(true));
    asset::Scene s = insideScene(float(cd));
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 3.14159265f, glm::vec3(1, 0, 0));
    for (int root : s.roots) s.nodes[size_t(root)].local = turn * s.nodes[size_t(root)].local;
    const ImageData b = render(s, topView(true));
    ASSERT_FALSE(a.empty());
    ASSERT_FALSE(b.empty());
    double worst = 0.0, darkest = 0.0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            // Penumbra pixels (within 2 mm of the shadow's outline) differ by the faces' texel grids, mirrored.
            const double xm = x - 99.5, ym = 99.5 - y;
            const bool nearSide = std::abs(std::abs(ym) - 40.0) < 2.0 && xm > -82.0 && xm < 2.0;
            const bool nearEnd = std::abs(xm + 79.0) < 3.0 && std::abs(ym) < 42.0; // moved ~2 mm by the normal offset
            if (nearSide || nearEnd) continue;
            const double va = a.get(x, y, 1), vb = b.get(x, a.height - 1 - y, 1);
            const double d = std::abs(va - vb) / std::max(va, 1e-3);
            worst = std::max(worst, d);
        }
    for (double x = -75.0; x <= -25.0; x += 1.0) darkest = std::max(darkest, display(b.get(px(x), py(0.0), 1)));
    std::printf("upside down: largest relative difference to the mirrored image %.4f; shadow at most %.2f / 255\n", worst, darkest);
    EXPECT_LE(darkest, 2.0);
    EXPECT_LT(worst, 0.01);
}

TEST_F(CubeShadow, pointShadowInsideMatchesGolden) {
    RenderSettings r = topView(false);
    r.width = r.height = 160;
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.02f);
    EXPECT_TRUE(test::matchesGolden("point_shadow_inside", render(insideScene(0.012f), r)));
}

namespace {

// Two casters: a directional key travelling along kKeyDir (its shadow of the occluder at z = 100 mm
// falls 50 mm towards +x: x in [30, 70]) and a spot straight down from (100, 0, 500) mm (the shadow x in
// [-50, 0], visible beyond the occluder for x < -20).
const glm::dvec3 kKeyDir(1.0, 0.0, -2.0);
constexpr glm::dvec3 kSpotPos(100.0, 0.0, 500.0);

asset::Scene twoLightScene(float spotCd) {
    asset::Scene s = floorAndOccluder(100.0f);
    asset::Light l;
    l.type = asset::Light::Type::Spot;
    l.intensity = spotCd;
    l.innerConeAngle = glm::radians(30.0f);
    l.outerConeAngle = glm::radians(40.0f);
    addLight(s, l, glm::vec3(kSpotPos));
    return s;
}

RenderSettings withKey(RenderSettings r, float lux) {
    r.lights.push_back({glm::normalize(glm::vec3(kKeyDir)), lux, glm::vec3(1)});
    return r;
}

} // namespace

TEST_F(CubeShadow, directionalKeyAndSpotBothCast) {
    const double lux = 1.0, cd = 0.1;
    const ImageData img = render(twoLightScene(float(cd)), withKey(topView(true), float(lux)));
    ASSERT_FALSE(img.empty());
    const double key = directionalRadiance(kKeyDir, lux);
    struct Probe {
        double x, y;
        bool keyLit, spotLit;
        const char* what;
    };
    const Probe probes[] = {{50, 0, false, true, "key's shadow"},     {35, 10, false, true, "key's shadow"},
                            {-35, 0, true, false, "spot's shadow"},   {-45, -10, true, false, "spot's shadow"},
                            {-70, 50, true, true, "lit by both"},     {80, -60, true, true, "lit by both"}};
    for (const Probe& p : probes) {
        const double want = (p.keyLit ? key : 0.0) + (p.spotLit ? pointRadiance(p.x, p.y, kSpotPos, cd) : 0.0);
        const double got = radiance(img, p.x, p.y);
        std::printf("%-14s at (%+4.0f, %+4.0f) mm: radiance %.5f, analytic %.5f (%+.2f %%)\n", p.what, p.x, p.y, got, want,
                    100.0 * (got / want - 1.0));
        EXPECT_NEAR(got / want, 1.0, 0.01) << p.what << " at " << p.x << ", " << p.y;
    }
}

TEST_F(CubeShadow, twoLightShadowsMatchGolden) {
    RenderSettings r = withKey(topView(false), 1.2f);
    r.width = r.height = 160;
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.02f);
    EXPECT_TRUE(test::matchesGolden("two_light_shadows", render(twoLightScene(0.1f), r)));
}

TEST_F(CubeShadow, cubeShadowEdgeIsSoft) {
    // A close-up (8 mm across, 50 px/mm) of the shadow's far edge, geometrically at x = -80 mm on y = 0
    // (the cube's -X face). The PCF disc (radius 2.5 texels; a texel is 2 tan(half) / 2048 at 1 m, times
    // the light distance 144 mm) seen from the light is stretched on the floor by 1 / sin(elevation),
    // elevation atan(80 / 120): diameter D about 1.28 mm there. Hardware 2x2 PCF alone would give about
    // 0.2 mm (10-90 %); the Poisson disc must widen it, but not beyond D.
    const double cd = 0.02;
    asset::Scene s = insideScene(float(cd));
    for (asset::Node& n : s.nodes)
        if (n.camera >= 0) n.local[3] = glm::vec4(-80.0f, 0.0f, 1000.0f, 1.0f);
    s.cameras[0].xmag = s.cameras[0].ymag = 4.0f;
    RenderSettings r = topView(true);
    r.width = r.height = 400;
    const ImageData img = render(s, r);
    ASSERT_FALSE(img.empty());
    double x10 = 0, x50 = 0, x90 = 0;
    for (int x = 399; x >= 0; --x) { // from the shadow (right, x > -80) towards the lit floor (left)
        const double xm = -80.0 + (x + 0.5 - 200.0) / 50.0;
        const double f = img.get(x, 200, 1) / pointRadianceAt(xm, -0.01, kInsideLight, cd);
        if (f < 0.1) x10 = xm;
        if (f < 0.5) x50 = xm;
        if (f < 0.9) x90 = xm;
    }
    const double texel = 2.0 / (1.0 - 16.0 / 2048.0) / 2048.0 * 144.2; // mm across the light's view
    const double disc = 2.0 * 2.5 * texel / std::sin(std::atan(80.0 / 120.0));
    std::printf("cube shadow edge: 50 %% at x = %.2f mm (geometric -80), 10-90 %% width %.3f mm (PCF disc on the floor %.3f mm)\n",
                x50, x10 - x90, disc);
    EXPECT_GT(x10 - x90, 0.4) << "soft, wider than bilinear PCF alone";
    EXPECT_LT(x10 - x90, disc);
    // The normal offset (shadows.glsl, shadowLookupPoint) raises the lookup by d = texel (3.5 sin / cos^2
    // + 0.5); a point raised by d sees the occluder's edge 1.5 d further towards the light (120 / 80).
    const double cosT = 80.0 / std::hypot(120.0, 80.0), sinT = std::sqrt(1.0 - cosT * cosT);
    const double expected = -80.0 + 1.5 * texel * (3.5 * sinT / (cosT * cosT) + 0.5);
    std::printf("edge expected at %.2f mm with the normal offset\n", expected);
    EXPECT_NEAR(x50, expected, 0.3) << "edge where the geometry and the normal offset put it";
}
