// Headless renders on lavapipe with the validation layer on: exact radiometry checks, golden images,
// determinism and error handling. Any validation message fails the test (see RenderTest::TearDown).
#include "golden.h"
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/gltf_reader.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/renderer/environment.h"
#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace vitrine;
using namespace vitrine::render;

namespace {

class RenderTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto c = vk::Context::create();
        ASSERT_TRUE(c.ok()) << c.message();
        s_ctx = std::move(*c);
    }
    static void TearDownTestSuite() { s_ctx.reset(); }
    void SetUp() override { ASSERT_TRUE(s_ctx); m_before = s_ctx->validationMessages(); }
    void TearDown() override {
        if (!s_ctx) return;
        EXPECT_EQ(s_ctx->validationMessages(), m_before) << "the Vulkan validation layer reported messages (see stderr)";
    }

    static ImageData render(const asset::Scene& scene, const RenderSettings& s) {
        auto r = SceneRenderer::create(*s_ctx, scene, s);
        EXPECT_TRUE(r.ok()) << r.message();
        if (!r) return {};
        auto img = (*r)->renderToImage(s);
        EXPECT_TRUE(img.ok()) << img.message();
        return img ? std::move(*img) : ImageData{};
    }

    static std::unique_ptr<vk::Context> s_ctx;
    int m_before = 0;
};
std::unique_ptr<vk::Context> RenderTest::s_ctx;

int u8(const ImageData& img, int x, int y, int c) { return img.bytes[(size_t(y) * img.width + x) * img.channels + c]; }
int expected8(double linear) { return int(std::lround(colour::srgbEncode(std::clamp(linear, 0.0, 1.0)) * 255.0)); }

// Four Lambertian quads side by side, seen by an orthographic camera, lit head-on by a directional light.
asset::Scene patches(const std::vector<float>& albedos) {
    asset::Scene s;
    for (size_t i = 0; i < albedos.size(); ++i)
        test::addObject(s, test::quad(100.0f, glm::vec3(-150.0f + 100.0f * float(i), 0, 0)), test::lambertian(glm::vec3(albedos[i])));
    test::addOrthoCamera(s, 50.0f);
    return s;
}

RenderSettings headOn(int w, int h, float lux = 3.14159265f) {
    RenderSettings r;
    r.width = w;
    r.height = h;
    r.camera.kind = CameraSpec::Kind::Gltf;
    r.environment.kind = EnvironmentSpec::Kind::None;
    r.lights.push_back({glm::vec3(0, 0, -1), lux, glm::vec3(1)});
    return r;
}

asset::Scene materialGrid() {
    asset::Scene s;
    for (int m = 0; m < 2; ++m)
        for (int i = 0; i < 5; ++i) {
            const float rough = 0.05f + 0.2375f * float(i);
            const glm::vec3 base = m ? glm::vec3(0.95f, 0.64f, 0.54f) : glm::vec3(0.8f, 0.1f, 0.1f); // copper / red plastic
            test::addObject(s, test::uvSphere(40.0f, glm::vec3(-200.0f + 100.0f * float(i), m ? -50.0f : 50.0f, 0)),
                            test::pbr(base, float(m), rough));
        }
    return s;
}

RenderSettings studio(int w, int h) {
    RenderSettings r;
    r.width = w;
    r.height = h;
    r.camera.kind = CameraSpec::Kind::Orbit;
    r.camera.azimuthDeg = 0;
    r.camera.elevationDeg = 0;
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.3f);
    r.lights.push_back({glm::normalize(glm::vec3(-0.4f, -0.5f, -1.0f)), 3.0f, glm::vec3(1)});
    return r;
}

} // namespace

TEST_F(RenderTest, contextRunsVulkan13WithValidation) {
    EXPECT_TRUE(s_ctx->validationEnabled());
    EXPECT_GE(s_ctx->properties().apiVersion, VK_API_VERSION_1_3);
    std::printf("device: %s\n", s_ctx->deviceName().c_str());
}

TEST_F(RenderTest, whiteLambertianLitHeadOnByPiLuxHasRadianceOne) {
    // docs/architecture.md: a white Lambertian surface lit head-on by pi lux has radiance 1.0 -> 255 in calibrated png8,
    // and every other albedo gives exactly the IEC 61966-2-1 encoding of itself.
    const std::vector<float> albedos{1.0f, 0.18f, 0.5f, 0.03f};
    const ImageData img = render(patches(albedos), headOn(64, 16));
    ASSERT_EQ(img.width, 64);
    for (size_t i = 0; i < albedos.size(); ++i)
        for (int y = 2; y < 14; ++y)
            for (int x = int(i) * 16 + 2; x < int(i) * 16 + 14; ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_EQ(u8(img, x, y, c), expected8(albedos[i])) << "albedo " << albedos[i] << " at " << x << "," << y;
}

TEST_F(RenderTest, oneStopOfExposureDoublesTheRadiance) {
    RenderSettings s = headOn(64, 16);
    s.exposureStops = 1.0f;
    const ImageData img = render(patches({0.1f, 0.2f, 0.4f, 0.7f}), s);
    EXPECT_EQ(u8(img, 8, 8, 0), expected8(0.2));
    EXPECT_EQ(u8(img, 24, 8, 1), expected8(0.4));
    EXPECT_EQ(u8(img, 40, 8, 2), expected8(0.8));
    EXPECT_EQ(u8(img, 56, 8, 0), 255); // 1.4 clamps in calibrated mode
}

TEST_F(RenderTest, physicalCameraExposureFollowsEv100) {
    // f/4, 1/60 s, ISO 200: EV100 = log2(16 * 60) - 1 = 8.907; full scale at 1.2 * 2^EV100 = 576 cd/m².
    RenderSettings s = headOn(64, 16, 3.14159265f * 400.0f); // white patch: 400 cd/m²
    s.physicalCamera = PhysicalCamera{4.0f, 1.0f / 60.0f, 200.0f};
    EXPECT_NEAR(s.physicalCamera->ev100(), std::log2(16.0 * 60.0) - 1.0, 1e-5);
    const ImageData img = render(patches({1.0f, 0.5f, 0.25f, 0.1f}), s);
    const double scale = 1.0 / (1.2 * std::exp2(std::log2(16.0 * 60.0) - 1.0));
    EXPECT_NEAR(u8(img, 8, 8, 0), expected8(400.0 * scale), 1);
    EXPECT_NEAR(u8(img, 24, 8, 0), expected8(200.0 * scale), 1);
}

TEST_F(RenderTest, directionalLightCastsTheOccludersShadow) {
    // A 40 mm quad 100 mm above a grey floor, light travelling along (0.5, 0, -1): the shadow falls
    // 50 mm to +X. Seen from above (orthographic): shadowed floor is black (no ambient), lit floor has
    // radiance albedo * cos(theta) = 0.5 / sqrt(1.25).
    asset::Scene s;
    test::addObject(s, test::quad(400.0f, glm::vec3(0)), test::lambertian(glm::vec3(0.5f)));
    test::addObject(s, test::quad(40.0f, glm::vec3(0, 0, 100.0f)), test::lambertian(glm::vec3(0.9f)));
    test::addOrthoCamera(s, 100.0f);
    RenderSettings r = headOn(200, 200);
    r.lights[0].direction = glm::vec3(0.5f, 0.0f, -1.0f);
    const ImageData img = render(s, r); // 1 px per mm, x from -100 to 100
    EXPECT_LE(u8(img, 150, 100, 1), 2) << "inside the shadow";
    EXPECT_NEAR(u8(img, 40, 100, 1), expected8(0.5 / std::sqrt(1.25)), 1) << "lit floor";
    EXPECT_NEAR(u8(img, 150, 40, 1), expected8(0.5 / std::sqrt(1.25)), 1) << "beside the shadow";
}

TEST_F(RenderTest, lambertianSphereInUniformEnvironmentReflectsAlbedoTimesRadiance) {
    asset::Scene s;
    test::addObject(s, test::uvSphere(50.0f, glm::vec3(0)), test::lambertian(glm::vec3(0.6f)));
    RenderSettings r;
    r.width = r.height = 64;
    r.camera.kind = CameraSpec::Kind::Orbit;
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.5f);
    const ImageData img = render(s, r);
    // Irradiance of a uniform environment is pi * L on every normal, so radiance = albedo * L everywhere.
    for (auto [x, y] : {std::pair{32, 32}, {24, 30}, {40, 36}, {32, 20}})
        EXPECT_NEAR(u8(img, x, y, 1), expected8(0.3), 1) << x << "," << y;
    EXPECT_EQ(u8(img, 0, 0, 0), expected8(0.5)); // background = environment
}

TEST_F(RenderTest, toneMappersDifferOnlyWhereTheyShould) {
    // Radiances 0.3, 0.9, 1.8 and 3.0.
    const asset::Scene s = patches({0.1f, 0.3f, 0.6f, 1.0f});
    RenderSettings cal = headOn(64, 16, 3.14159265f * 3.0f);
    RenderSettings neutral = cal, aces = cal;
    neutral.toneMapping = ToneMapping::Neutral;
    aces.toneMapping = ToneMapping::Aces;
    const ImageData a = render(s, cal), b = render(s, neutral), c = render(s, aces);
    EXPECT_EQ(u8(a, 40, 8, 0), 255);             // 1.8 and 3.0 clip in calibrated mode
    EXPECT_EQ(u8(a, 56, 8, 0), 255);
    EXPECT_LT(u8(b, 56, 8, 0), 255);             // PBR Neutral compresses highlights...
    EXPECT_GT(u8(b, 56, 8, 0), u8(b, 40, 8, 0)); // ...monotonically
    EXPECT_NEAR(u8(a, 8, 8, 0), u8(b, 8, 8, 0), 12); // mid-tones change little (its 0.04 offset)
    EXPECT_LT(u8(c, 56, 8, 0), 255);
    EXPECT_GT(u8(c, 56, 8, 0), u8(c, 40, 8, 0));
}

TEST_F(RenderTest, rendersAreByteIdenticalAcrossRuns) {
    const asset::Scene s = materialGrid();
    const ImageData a = render(s, studio(160, 80)), b = render(s, studio(160, 80));
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a.bytes, b.bytes);
}

TEST_F(RenderTest, materialGridMatchesGolden) {
    RenderSettings r = studio(320, 160);
    r.camera.distanceMm = 600.0f; // closer than the automatic framing: the spheres fill the frame
    EXPECT_TRUE(test::matchesGolden("material_grid", render(materialGrid(), r)));
}

TEST_F(RenderTest, texturedBoxMatchesGolden) {
    const std::filesystem::path file = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
    ASSERT_TRUE(test::requireFile(file, "assimp-testmodels"));
    auto scene = readGltf(file);
    ASSERT_TRUE(scene.ok()) << scene.message();
    RenderSettings r = studio(200, 150);
    r.camera.azimuthDeg = 35;
    r.camera.elevationDeg = 25;
    EXPECT_TRUE(test::matchesGolden("box_textured", render(*scene, r)));
}

TEST_F(RenderTest, specGlossBoxMatchesGolden) {
    const std::filesystem::path file = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf";
    ASSERT_TRUE(test::requireFile(file, "assimp-testmodels"));
    auto scene = readGltf(file);
    ASSERT_TRUE(scene.ok()) << scene.message();
    RenderSettings r = studio(200, 150);
    r.camera.azimuthDeg = -35;
    r.camera.elevationDeg = 25;
    EXPECT_TRUE(test::matchesGolden("box_specgloss", render(*scene, r)));
}

TEST_F(RenderTest, bunnySampleWithDefaultLightingMatchesGolden) {
    MeshReadOptions metres; // the Stanford bunny is in metres (assets/README.md)
    metres.unitToMm = 1000.0;
    auto scene = readScene(test::sourceDir() / "assets" / "bunny" / "bunny.stl", metres);
    ASSERT_TRUE(scene.ok()) << scene.message();
    RenderSettings r; // the defaults a user gets: studio light, file camera or orbit
    r.width = 240;
    r.height = 180;
    EXPECT_TRUE(test::matchesGolden("bunny_default", render(*scene, r)));
}

TEST_F(RenderTest, equirectangularEnvironmentMatchesGolden) {
    // A small synthetic sky: blue above, warm ground below, a bright sun patch; written as EXR.
    ImageData sky(64, 32, 3, PixelType::F32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            const float t = float(y) / 31.0f;
            glm::vec3 c = t < 0.5f ? glm::mix(glm::vec3(0.2f, 0.4f, 0.9f), glm::vec3(0.8f), t * 2.0f)
                                   : glm::mix(glm::vec3(0.5f, 0.35f, 0.2f), glm::vec3(0.1f, 0.08f, 0.05f), (t - 0.5f) * 2.0f);
            if (std::abs(x - 40) < 3 && std::abs(y - 8) < 3) c = glm::vec3(40.0f);
            for (int k = 0; k < 3; ++k) sky.set(x, y, k, c[k]);
        }
    const auto path = test::scratchDir("envmap") / "sky.exr";
    ASSERT_TRUE(writeImage(path, sky).ok());
    asset::Scene s;
    test::addObject(s, test::uvSphere(40.0f, glm::vec3(-50, 0, 0)), test::pbr(glm::vec3(0.9f), 1.0f, 0.2f));
    test::addObject(s, test::uvSphere(40.0f, glm::vec3(50, 0, 0)), test::pbr(glm::vec3(0.7f), 0.0f, 0.6f));
    RenderSettings r;
    r.width = 200;
    r.height = 120;
    r.camera.kind = CameraSpec::Kind::Orbit;
    r.camera.elevationDeg = 0;
    r.environment.kind = EnvironmentSpec::Kind::Map;
    r.environment.file = path;
    EXPECT_TRUE(test::matchesGolden("envmap_spheres", render(s, r)));
}

TEST_F(RenderTest, constantEnvironmentMapLightsLikeTheUniformEnvironment) {
    // A map of constant radiance must give the same image as --env uniform: the SH projection, the GGX
    // prefilter's normalisation and the lat-long lookups all preserve a constant.
    ImageData flat(64, 32, 3, PixelType::F32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c) flat.set(x, y, c, c == 0 ? 0.6f : 0.4f);
    const auto path = test::scratchDir("flatenv") / "flat.exr";
    ASSERT_TRUE(writeImage(path, flat).ok());
    asset::Scene s = materialGrid();
    RenderSettings uniform = studio(160, 80);
    uniform.lights.clear();
    uniform.camera.distanceMm = 600.0f;
    uniform.environment.radiance = glm::vec3(0.6f, 0.4f, 0.4f);
    RenderSettings map = uniform;
    map.environment.kind = EnvironmentSpec::Kind::Map;
    map.environment.file = path;
    const ImageData a = render(s, uniform), b = render(s, map);
    const auto d = test::compareImages(a, b, 1);
    EXPECT_LE(d.maxDiff, 2) << "mean diff " << d.meanDiff;
    EXPECT_LT(d.meanDiff, 0.1);
}

TEST_F(RenderTest, studioEnvironmentIsNeutralAndMatchesGolden) {
    const ImageData env = studioEnvironment();
    for (int y = 0; y < env.height; y += 7)
        for (int x = 0; x < env.width; x += 5) {
            ASSERT_EQ(env.get(x, y, 0), env.get(x, y, 1));
            ASSERT_EQ(env.get(x, y, 1), env.get(x, y, 2));
        }
    RenderSettings r = studio(320, 160);
    r.lights.clear();
    r.camera.distanceMm = 600.0f;
    r.environment.kind = EnvironmentSpec::Kind::Studio;
    EXPECT_TRUE(test::matchesGolden("studio_spheres", render(materialGrid(), r)));
}

TEST_F(RenderTest, goldenToleranceCatchesATwoPercentColourChange) {
    // The image-test tolerance must notice a 2 % change of the shader's output radiance: scale the
    // golden's linear values by 0.98 and compare (see ImageTolerance for why the mean bound is needed).
    auto golden = readImage(test::sourceDir() / "tests" / "goldens" / "material_grid.png");
    ASSERT_TRUE(golden.ok()) << golden.message();
    ImageData shifted = *golden;
    for (int y = 0; y < shifted.height; ++y)
        for (int x = 0; x < shifted.width; ++x)
            for (int c = 0; c < shifted.channels; ++c)
                shifted.set(x, y, c, float(colour::srgbEncode(0.98 * colour::srgbDecode(golden->get(x, y, c)))));
    const test::ImageTolerance tol;
    const auto d = test::compareImages(shifted, *golden, tol.maxChannelDiff);
    EXPECT_TRUE(d.fractionOver > tol.maxFractionOver || d.meanDiff > tol.maxMeanDiff)
        << "a 2 % shift passes: " << d.fractionOver * 100 << " % of pixels over, mean diff " << d.meanDiff;
    // matchesGolden itself fails on it too; not in update mode, where it would write the shifted image.
    if (test::goldenUpdateMode() == test::GoldenUpdate::Off) EXPECT_FALSE(test::matchesGolden("material_grid", shifted));
}

TEST_F(RenderTest, reportsBadCameraSizeAndEnvironment) {
    asset::Scene s = patches({0.5f});
    RenderSettings r = headOn(16, 16);
    r.camera.gltfIndex = 3;
    auto sr = SceneRenderer::create(*s_ctx, s, r);
    ASSERT_TRUE(sr.ok());
    auto img = (*sr)->renderToImage(r);
    ASSERT_FALSE(img.ok());
    EXPECT_NE(img.message().find("no camera 3"), std::string::npos) << img.message();
    r.camera.gltfIndex = 0;
    r.width = 0;
    EXPECT_FALSE((*sr)->renderToImage(r).ok());
    RenderSettings e = headOn(16, 16);
    e.environment.kind = EnvironmentSpec::Kind::Map;
    e.environment.file = "/nonexistent/sky.hdr";
    auto bad = SceneRenderer::create(*s_ctx, s, e);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.message().find("/nonexistent/sky.hdr"), std::string::npos) << bad.message();
}
