// Material features of issue 3, rendered headless on lavapipe with the validation layer on: mip chains
// from the file, anisotropic filtering, parallax occlusion mapping with self-shadows, normal mapping,
// and diffuse transmission through a thin slab. Scenes are built in code (asset::Scene).
#include "golden.h"
#include "render_fixture.h"
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/renderer/scene_renderer.h"
#include "vitrine/tangents.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace vitrine;
using namespace vitrine::render;

namespace {

class MaterialFeatures : public test::RenderFixture {};

constexpr float kPi = std::numbers::pi_v<float>;

// A square in the XZ plane facing +Y, side `size` mm, uv (0,0) at its far-left corner (-X, -Z).
asset::Primitive floorPlane(float size) {
    asset::Primitive p;
    const float h = 0.5f * size;
    p.positions = {{-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}};
    p.normals.assign(4, glm::vec3(0, 1, 0));
    p.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    p.indices = {0, 1, 2, 0, 2, 3};
    return p;
}

// Adds an image (and a texture with the default sampler) to the scene; returns the texture index.
int addTexture(asset::Scene& s, ImageData img) {
    s.images.push_back(std::move(img));
    asset::Texture t;
    t.image = int(s.images.size()) - 1;
    s.textures.push_back(t);
    return int(s.textures.size()) - 1;
}

ImageData solid(int w, int h, glm::vec3 c) {
    ImageData img(w, h, 4, PixelType::U8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < 3; ++k) img.set(x, y, k, c[k]);
            img.set(x, y, 3, 1.0f);
        }
    return img;
}

asset::Material unlitTextured(int texture) {
    asset::Material m;
    m.unlit = true;
    m.baseColorTexture.texture = texture;
    return m;
}

// An orthographic camera tilted by `tiltRad` about +X from looking straight down -Z: it looks along
// (0, sin t, -cos t) at the origin from 1000 mm away; screen up is (0, cos t, sin t).
void addTiltedOrthoCamera(asset::Scene& s, float ymag, float tiltRad) {
    asset::Camera cam;
    cam.type = asset::Camera::Type::Orthographic;
    cam.xmag = cam.ymag = ymag;
    cam.znear = 1.0f;
    cam.zfar = 5000.0f;
    s.cameras.push_back(cam);
    asset::Node node;
    node.camera = int(s.cameras.size()) - 1;
    node.local = glm::translate(glm::mat4(1.0f), glm::vec3(0, -1000.0f * std::sin(tiltRad), 1000.0f * std::cos(tiltRad))) *
                 glm::rotate(glm::mat4(1.0f), tiltRad, glm::vec3(1, 0, 0));
    s.nodes.push_back(node);
    s.roots.push_back(int(s.nodes.size()) - 1);
}

RenderSettings fileCamera(int w, int h) {
    RenderSettings r;
    r.width = w;
    r.height = h;
    r.camera.kind = CameraSpec::Kind::Gltf;
    r.environment.kind = EnvironmentSpec::Kind::None;
    return r;
}

double linear(const ImageData& img, int x, int y, int c) { return colour::srgbDecode(img.get(x, y, c)); }

} // namespace

TEST_F(MaterialFeatures, fileMipChainIsUsedAtADistance) {
    // Level 0 is red, every smaller level of the file's chain green. Far away (minified, LOD >= 1) the
    // quad must be green: the renderer sampled the file's levels. Generated mips of the red level 0
    // stay red; close up (magnified) the file's chain shows level 0.
    auto scene = [](bool withChain) {
        asset::Scene s;
        const int tex = addTexture(s, solid(64, 64, {1, 0, 0}));
        if (withChain) {
            s.imageLevels.resize(1);
            s.imageLevels[0].push_back(s.images[0]);
            for (int w = 32; w >= 1; w /= 2) s.imageLevels[0].push_back(solid(w, w, {0, 1, 0}));
        }
        test::addObject(s, test::quad(100.0f, glm::vec3(0)), unlitTextured(tex));
        return s;
    };
    auto withCamera = [](asset::Scene s, float ymag) {
        test::addOrthoCamera(s, ymag);
        return s;
    };
    const RenderSettings r = fileCamera(64, 64);
    const ImageData far = render(withCamera(scene(true), 200.0f), r); // 100 mm = 16 px: 4 texels per pixel
    const ImageData near = render(withCamera(scene(true), 40.0f), r); // 100 mm = 80 px
    const ImageData generated = render(withCamera(scene(false), 200.0f), r);
    ASSERT_FALSE(far.empty());
    EXPECT_LE(far.get(32, 32, 0), 1.0f / 255.0f) << "far: red left from level 0";
    EXPECT_GE(far.get(32, 32, 1), 254.0f / 255.0f) << "far: the file's level 1 and below are green";
    EXPECT_GE(near.get(32, 32, 0), 254.0f / 255.0f) << "near: level 0";
    EXPECT_LE(near.get(32, 32, 1), 1.0f / 255.0f);
    EXPECT_GE(generated.get(32, 32, 0), 254.0f / 255.0f) << "generated mips of a red image are red";
}

TEST_F(MaterialFeatures, rejectsAMipChainWhoseSizesDoNotHalve) {
    asset::Scene s;
    s.sourcePath = "broken.gltf";
    const int tex = addTexture(s, solid(64, 64, {1, 0, 0}));
    s.imageLevels = {{s.images[0], solid(30, 32, {0, 1, 0})}};
    test::addObject(s, test::quad(100.0f, glm::vec3(0)), unlitTextured(tex));
    test::addOrthoCamera(s, 60.0f);
    auto r = SceneRenderer::create(*context(), s, fileCamera(16, 16));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("broken.gltf"), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("mip level 1"), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("30x32, expected 32x32"), std::string::npos) << r.message();
}

namespace {

// RMS contrast (standard deviation over mean of linear green) in rows [y0, y1), columns [x0, x1).
double rmsContrast(const ImageData& img, int x0, int x1, int y0, int y1) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const double v = linear(img, x, y, 1);
            sum += v, sum2 += v * v, ++n;
        }
    const double mean = sum / n;
    return std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / std::max(mean, 1e-9);
}

asset::Scene grazingChecker() {
    // A 2000 mm floor with a 512-texel checker of 8-texel squares (16 mm), seen from 60 mm above.
    asset::Scene s;
    ImageData img(512, 512, 4, PixelType::U8);
    for (int y = 0; y < 512; ++y)
        for (int x = 0; x < 512; ++x) {
            const float v = ((x / 8 + y / 8) % 2) ? 0.9f : 0.1f;
            for (int k = 0; k < 3; ++k) img.set(x, y, k, v);
            img.set(x, y, 3, 1.0f);
        }
    test::addObject(s, floorPlane(2000.0f), unlitTextured(addTexture(s, std::move(img))));
    return s;
}

RenderSettings grazingView(float anisotropy) {
    RenderSettings r;
    r.width = 256;
    r.height = 128;
    r.camera.kind = CameraSpec::Kind::Orbit;
    r.camera.azimuthDeg = 0;
    r.camera.elevationDeg = 6;
    r.camera.distanceMm = 600.0f;
    r.camera.targetMm = glm::vec3(0, 0, 0);
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.0f);
    r.maxAnisotropy = anisotropy;
    return r;
}

} // namespace

TEST_F(MaterialFeatures, anisotropicFilteringKeepsContrastOfAGrazingChecker) {
    const asset::Scene s = grazingChecker();
    const ImageData aniso = render(s, grazingView(16.0f)), iso = render(s, grazingView(1.0f));
    ASSERT_FALSE(aniso.empty());
    const auto dir = test::scratchDir("anisotropy"); // for looking at
    (void)writeImage(dir / "aniso16.png", aniso);
    (void)writeImage(dir / "trilinear.png", iso);
    // Rows just below the horizon, where one pixel covers many texels along the view and few across.
    int horizon = 0;
    while (horizon < iso.height && linear(iso, 128, horizon, 1) < 1e-4) ++horizon;
    ASSERT_LT(horizon, iso.height - 20) << "the floor is not in view";
    const int y0 = horizon + 2, y1 = horizon + 8;
    const double ca = rmsContrast(aniso, 32, 224, y0, y1), ci = rmsContrast(iso, 32, 224, y0, y1);
    std::printf("far rows %d..%d: RMS contrast anisotropic 16x %.3f, trilinear %.3f, ratio %.2f\n", y0, y1, ca, ci,
                ca / std::max(ci, 1e-9));
    EXPECT_GE(ca, 0.05) << "anisotropic filtering should resolve the far checks";
    EXPECT_GE(ca, 3.0 * ci) << "anisotropic filtering should keep at least three times the contrast of trilinear";
    // Near the camera both filters resolve the checker alike.
    const double na = rmsContrast(aniso, 32, 224, aniso.height - 20, aniso.height), ni = rmsContrast(iso, 32, 224, iso.height - 20, iso.height);
    EXPECT_NEAR(na, ni, 0.15 * ni);
}

namespace {

// A 100 mm quad (XY, facing +Z) whose base colour is white with a dark horizontal stripe at v = 0.5,
// and a height map of constant R = 0 with offset -depth, scale +depth: the whole surface lies `depth` mm
// below the rendered quad.
asset::Scene recessedStripe(float depth, bool lit) {
    asset::Scene s;
    ImageData colourMap(64, 64, 4, PixelType::U8);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float v = (y == 31 || y == 32) ? 0.0f : 1.0f;
            for (int k = 0; k < 3; ++k) colourMap.set(x, y, k, v);
            colourMap.set(x, y, 3, 1.0f);
        }
    const int colourTex = addTexture(s, std::move(colourMap));
    ImageData height(8, 8, 1, PixelType::U8); // all zero
    const int heightTex = addTexture(s, std::move(height));
    asset::Material m = lit ? test::lambertian(glm::vec3(1.0f)) : asset::Material{};
    m.unlit = !lit;
    m.baseColorTexture.texture = colourTex;
    m.heightTexture.texture = heightTex;
    m.heightScaleMm = depth;
    m.heightOffsetMm = -depth;
    test::addObject(s, test::quad(100.0f, glm::vec3(0)), m);
    return s;
}

// Row centroid of darkness (1 - linear green) in column x, rows [y0, y1).
double darkCentroid(const ImageData& img, int x, int y0, int y1) {
    double w = 0, wy = 0;
    for (int y = y0; y < y1; ++y) {
        const double d = 1.0 - linear(img, x, y, 1);
        w += d, wy += d * y;
    }
    return w > 0 ? wy / w : -1.0;
}

} // namespace

TEST_F(MaterialFeatures, parallaxMovesTheApparentPositionByDepthTimesSinTilt) {
    // Seen by an orthographic camera tilted by t from the normal, a point `depth` mm below the quad
    // appears depth * sin(t) lower on screen than the same uv on the quad (see addTiltedOrthoCamera).
    const float depth = 10.0f, tilt = 45.0f * kPi / 180.0f, ymag = 50.0f;
    asset::Scene s = recessedStripe(depth, false);
    addTiltedOrthoCamera(s, ymag, tilt);
    RenderSettings on = fileCamera(128, 128), off = on;
    off.parallax = false;
    const ImageData a = render(s, on), b = render(s, off);
    ASSERT_FALSE(a.empty());
    const double pxPerMm = 128.0 / (2.0 * ymag);
    const double expected = depth * std::sin(tilt) * pxPerMm;
    for (int x : {40, 64, 88}) {
        const double ya = darkCentroid(a, x, 30, 100), yb = darkCentroid(b, x, 30, 100);
        std::printf("column %d: stripe at row %.2f with parallax, %.2f without: moved %.2f px (expected %.2f)\n", x, ya, yb,
                    ya - yb, expected);
        EXPECT_NEAR(yb, 63.5, 0.6) << "without parallax the stripe is at the quad's centre";
        EXPECT_NEAR(ya - yb, expected, 0.5);
    }
}

namespace {

// Height field of a 4 x 4 grid of domes (cosine bumps) on a 128-texel map, 0..1.
float domes(float u, float v) {
    const float fu = u * 4.0f - std::floor(u * 4.0f) - 0.5f, fv = v * 4.0f - std::floor(v * 4.0f) - 0.5f;
    const float r = std::sqrt(fu * fu + fv * fv) / 0.42f;
    return r < 1.0f ? 0.5f + 0.5f * std::cos(kPi * r) : 0.0f;
}

// Tangent-space normal map of height(u, v) * scaleMm on test::quad(sizeMm) (u along +X, v along -Y),
// by central differences, in the tangent frame the renderer uses: T = +X and B = cross(N, T) * w from
// vitrine::computeTangents, whose sign along world Y decides the map's green channel.
ImageData normalMapOf(float (*height)(float, float), int n, float scaleMm, float sizeMm) {
    const asset::Primitive q = test::quad(sizeMm, glm::vec3(0));
    const glm::vec4 t = computeTangents(q.positions, q.normals, q.uv0, q.indices)[0];
    const float bY = (glm::cross(glm::vec3(0, 0, 1), glm::vec3(t)) * t.w).y; // +1 or -1
    ImageData img(n, n, 4, PixelType::U8);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const float u = (float(x) + 0.5f) / float(n), v = (float(y) + 0.5f) / float(n), d = 1.0f / float(n);
            const float dhdx = (height(u + d, v) - height(u - d, v)) * scaleMm / (2.0f * d * sizeMm);
            const float dhdy = -(height(u, v + d) - height(u, v - d)) * scaleMm / (2.0f * d * sizeMm);
            const glm::vec3 nrm = glm::normalize(glm::vec3(-dhdx, -dhdy * bY, 1.0f));
            for (int k = 0; k < 3; ++k) img.set(x, y, k, 0.5f * nrm[k] + 0.5f);
            img.set(x, y, 3, 1.0f);
        }
    return img;
}

ImageData heightMapOf(float (*height)(float, float), int n) {
    ImageData img(n, n, 1, PixelType::U16);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) img.set(x, y, 0, height((float(x) + 0.5f) / float(n), (float(y) + 0.5f) / float(n)));
    return img;
}

asset::Scene bumpyPlane(bool withHeight) {
    asset::Scene s;
    const float scaleMm = 6.0f, size = 100.0f;
    asset::Material m = test::pbr(glm::vec3(0.75f, 0.7f, 0.62f), 0.0f, 0.5f);
    m.normalTexture.texture = addTexture(s, normalMapOf(domes, 128, scaleMm, size));
    if (withHeight) {
        m.heightTexture.texture = addTexture(s, heightMapOf(domes, 128));
        m.heightScaleMm = scaleMm;
        m.heightOffsetMm = -scaleMm; // the dome tops touch the quad, the floor lies 6 mm below
    }
    test::addObject(s, test::quad(size, glm::vec3(0)), m);
    return s;
}

RenderSettings grazingLight(int w, int h) {
    RenderSettings r = fileCamera(w, h);
    // Light skimming the surface from the left at 15 degrees of elevation.
    const float e = 15.0f * kPi / 180.0f;
    r.lights.push_back({glm::normalize(glm::vec3(std::cos(e), 0.0f, -std::sin(e))), 3.0f * kPi, glm::vec3(1)});
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.05f);
    return r;
}

} // namespace

TEST_F(MaterialFeatures, parallaxSelfShadowsAtGrazingLight) {
    // The same domes with and without the height map: parallax occlusion mapping adds the domes'
    // shadows on the floor beside them (self-shadowing, Tatarchuk 2006 §4), so the floor between the
    // domes on their far side from the light gets darker, while lit dome flanks stay as bright.
    asset::Scene pom = bumpyPlane(true), flat = bumpyPlane(false);
    test::addOrthoCamera(pom, 50.0f);
    test::addOrthoCamera(flat, 50.0f);
    const RenderSettings r = grazingLight(128, 128);
    const ImageData a = render(pom, r), b = render(flat, r);
    ASSERT_FALSE(a.empty());
    // Head-on camera: no parallax shift. Floor texel just right of a dome (away from the light, which
    // travels along +X): dome centre at u = 0.375 (x = 48 px), radius 0.105 (13.4 px); sample at +16 px.
    double shadowed = 0, unshadowed = 0;
    for (int y = 44; y < 52; ++y) {
        shadowed += linear(a, 48 + 16, y, 1);
        unshadowed += linear(b, 48 + 16, y, 1);
    }
    std::printf("floor beside a dome, away from the light: %.4f with POM self-shadow, %.4f without\n", shadowed / 8, unshadowed / 8);
    EXPECT_LT(shadowed, 0.5 * unshadowed);
    // The lit flank facing the light (left of the centre) is not shadowed.
    EXPECT_NEAR(linear(a, 48 - 8, 48, 1), linear(b, 48 - 8, 48, 1), 0.1 * linear(b, 48 - 8, 48, 1));
}

TEST_F(MaterialFeatures, parallaxDomesMatchGolden) {
    asset::Scene s = bumpyPlane(true);
    addTiltedOrthoCamera(s, 55.0f, 40.0f * kPi / 180.0f);
    EXPECT_TRUE(test::matchesGolden("parallax_domes", render(s, grazingLight(192, 160))));
}

namespace {

// Ridges running around a sphere (along u), as a tangent-space normal map: n tilts along +-Y, and
// along +-X in a ripple on the upper half.
ImageData ridgeNormals(int w, int h, int ridges, float slope) {
    ImageData img(w, h, 4, PixelType::U8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = (float(y) + 0.5f) / float(h), u = (float(x) + 0.5f) / float(w);
            // Latitude ridges, and a gentle ripple along the meridians in the upper half only.
            const float ripple = v < 0.5f ? 0.3f * slope * std::sin(2.0f * kPi * 24.0f * u) : 0.0f;
            const glm::vec3 n = glm::normalize(glm::vec3(ripple, slope * std::sin(2.0f * kPi * float(ridges) * v), 1.0f));
            for (int k = 0; k < 3; ++k) img.set(x, y, k, 0.5f * n[k] + 0.5f);
            img.set(x, y, 3, 1.0f);
        }
    return img;
}

} // namespace

TEST_F(MaterialFeatures, normalMappedSphereMatchesGolden) {
    // Tangents come from vitrine::computeTangents (the primitive has none); grazing light from the upper right.
    asset::Scene s;
    asset::Material m = test::pbr(glm::vec3(0.8f, 0.78f, 0.74f), 0.0f, 0.35f);
    m.normalTexture.texture = addTexture(s, ridgeNormals(256, 128, 10, 0.8f));
    test::addObject(s, test::uvSphere(45.0f, glm::vec3(0), 64, 128), m);
    test::addOrthoCamera(s, 50.0f);
    RenderSettings r = fileCamera(160, 160);
    r.lights.push_back({glm::normalize(glm::vec3(-1.0f, -0.8f, -0.3f)), 3.0f, glm::vec3(1)});
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.04f);
    EXPECT_TRUE(test::matchesGolden("normal_map_sphere", render(s, r)));
}

TEST_F(MaterialFeatures, diffuseTransmissionThroughAThinSlabMatchesBeerLambert) {
    // A thin marble slab facing the camera, lit only from behind (light travelling along +Z towards the
    // camera side, pi lux). Transmitted radiance = t * colour * (E / pi) * attenuationColour^(d / dist)
    // (KHR_materials_diffuse_transmission BTDF; KHR_materials_volume Beer-Lambert); specular 0 so that
    // no Fresnel term enters.
    asset::Scene s;
    asset::Material m = test::lambertian(glm::vec3(0.9f));
    m.diffuseTransmissionFactor = 0.6f;
    m.diffuseTransmissionColorFactor = glm::vec3(1.0f, 0.8f, 0.5f);
    m.thicknessFactor = 5.0f;
    m.attenuationDistanceMm = 10.0f;
    m.attenuationColor = glm::vec3(0.9f, 0.8f, 0.7f);
    test::addObject(s, test::quad(100.0f, glm::vec3(0)), m);
    test::addOrthoCamera(s, 60.0f);
    RenderSettings r = fileCamera(32, 32);
    r.format = OutputFormat::Exr;
    const float lux = kPi;
    r.lights.push_back({glm::vec3(0, 0, 1), lux, glm::vec3(1)});
    const ImageData img = render(s, r);
    ASSERT_FALSE(img.empty());
    for (int c = 0; c < 3; ++c) {
        const double expected = 0.6 * m.diffuseTransmissionColorFactor[c] * (lux / kPi) * std::pow(m.attenuationColor[c], 5.0 / 10.0);
        std::printf("channel %d: transmitted radiance %.5f, analytic %.5f\n", c, img.get(16, 16, c), expected);
        EXPECT_NEAR(img.get(16, 16, c), expected, 0.005 * expected);
    }
    // Without transmission the back-lit slab is black; lit from the front it reflects (1 - t) * albedo.
    asset::Scene opaque = s;
    opaque.materials[0].diffuseTransmissionFactor = 0.0f;
    EXPECT_LE(render(opaque, r).get(16, 16, 1), 1e-6f);
    r.lights[0].direction = glm::vec3(0, 0, -1);
    EXPECT_NEAR(render(s, r).get(16, 16, 1), 0.4 * 0.9, 0.004);

    // The textures multiply the factors: transmission A = 0.5, colour (sRGB) = linear 0.5 grey,
    // thickness G = 0.6 (3 mm of the 5).
    asset::Scene textured = s;
    asset::Material& t = textured.materials[0];
    ImageData a(4, 4, 4, PixelType::U8), c(4, 4, 4, PixelType::U8), d(4, 4, 4, PixelType::U8);
    const float grey = float(colour::srgbEncode(0.5));
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int k = 0; k < 4; ++k) {
                a.set(x, y, k, k == 3 ? 0.5f : 1.0f);
                c.set(x, y, k, k == 3 ? 1.0f : grey);
                d.set(x, y, k, k == 1 ? 0.6f : 1.0f);
            }
    t.diffuseTransmissionTexture.texture = addTexture(textured, a);
    t.diffuseTransmissionColorTexture.texture = addTexture(textured, c);
    t.thicknessTexture.texture = addTexture(textured, d);
    r.lights[0].direction = glm::vec3(0, 0, 1);
    const ImageData ti = render(textured, r);
    for (int ch = 0; ch < 3; ++ch) {
        // 8-bit textures: A and G quantised to k/255, the sRGB grey decodes to within 0.2 % of 0.5.
        const double ta = std::round(0.5 * 255.0) / 255.0, tg = std::round(0.6 * 255.0) / 255.0;
        const double expected = 0.6 * ta * m.diffuseTransmissionColorFactor[ch] * 0.5 *
                                std::pow(m.attenuationColor[ch], 5.0 * tg / 10.0);
        EXPECT_NEAR(ti.get(16, 16, ch), expected, 0.005 * expected) << "channel " << ch;
    }
}

TEST_F(MaterialFeatures, prefilteredCubeKeepsTheMapsOrientation) {
    // A map whose -X half is red and +X half blue (u < 0.5 looks towards -X: environment.glsl), with green
    // in the upper hemisphere. A mirror sphere seen from +Z reflects +X on its right and +Y on its top, so
    // the cube's faces (Vulkan 1.3 §16.5.4) must put the same colours there as the lat-long background.
    ImageData map(64, 32, 3, PixelType::F32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            map.set(x, y, 0, x < 32 ? 0.8f : 0.0f);
            map.set(x, y, 1, y < 16 ? 0.8f : 0.0f);
            map.set(x, y, 2, x < 32 ? 0.0f : 0.8f);
        }
    const auto path = test::scratchDir("cube_orientation") / "map.exr";
    ASSERT_TRUE(writeImage(path, map).ok());
    asset::Scene s;
    test::addObject(s, test::uvSphere(40.0f, glm::vec3(0)), test::pbr(glm::vec3(1.0f), 1.0f, 0.0f));
    test::addOrthoCamera(s, 50.0f);
    RenderSettings r = fileCamera(100, 100);
    r.format = OutputFormat::Exr;
    r.environment.kind = EnvironmentSpec::Kind::Map;
    r.environment.file = path;
    const ImageData img = render(s, r);
    ASSERT_FALSE(img.empty());
    // Sphere pixels at 45 degrees from the centre: N = (+-0.5, +-0.5, 0.707) reflects R = 2 (N.V) N - V.
    auto at = [&](int dx, int dy) { return glm::vec3(img.get(50 + dx, 50 + dy, 0), img.get(50 + dx, 50 + dy, 1), img.get(50 + dx, 50 + dy, 2)); };
    const glm::vec3 rightTop = at(20, -20), leftBottom = at(-20, 20), leftTop = at(-20, -20), rightBottom = at(20, 20);
    std::printf("right-top %.2f %.2f %.2f, left-bottom %.2f %.2f %.2f\n", rightTop.x, rightTop.y, rightTop.z, leftBottom.x,
                leftBottom.y, leftBottom.z);
    EXPECT_GT(rightTop.z, 0.5f);
    EXPECT_GT(rightTop.y, 0.5f);
    EXPECT_LT(rightTop.x, 0.1f);
    EXPECT_GT(leftBottom.x, 0.5f);
    EXPECT_LT(leftBottom.y, 0.1f);
    EXPECT_LT(leftBottom.z, 0.1f);
    EXPECT_GT(leftTop.x, 0.5f);
    EXPECT_GT(leftTop.y, 0.5f);
    EXPECT_GT(rightBottom.z, 0.5f);
    EXPECT_LT(rightBottom.y, 0.1f);
}

namespace {

// Largest second difference |2 c(x) - c(x-1) - c(x+1)| (1/255 units, green) along column x, rows [y0, y1).
int columnCrease(const ImageData& img, int x, int y0, int y1) {
    int worst = 0;
    for (int y = y0; y < y1; ++y) {
        auto g = [&](int xx) { return int(img.bytes[(size_t(y) * img.width + xx) * img.channels + 1]); };
        worst = std::max(worst, std::abs(2 * g(x) - g(x - 1) - g(x + 1)));
    }
    return worst;
}

} // namespace

TEST_F(MaterialFeatures, environmentReflectionHasNoSeamBehindTheCamera) {
    // A map that varies with elevation only: a metal sphere (roughness 0.2) seen from +Z must reflect it
    // without a crease down its centre column, where the reflected directions cross +Z, the lat-long
    // map's wrap-around (the former lat-long prefiltered chain showed a bright streak there).
    ImageData map(64, 32, 3, PixelType::F32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c) map.set(x, y, c, 0.1f + 0.8f * float(31 - y) / 31.0f);
    const auto path = test::scratchDir("cube_seam") / "map.exr";
    ASSERT_TRUE(writeImage(path, map).ok());
    asset::Scene s;
    test::addObject(s, test::uvSphere(40.0f, glm::vec3(0), 64, 128), test::pbr(glm::vec3(0.9f), 1.0f, 0.2f));
    test::addOrthoCamera(s, 50.0f);
    RenderSettings r = fileCamera(101, 101);
    r.environment.kind = EnvironmentSpec::Kind::Map;
    r.environment.file = path;
    const ImageData img = render(s, r);
    ASSERT_FALSE(img.empty());
    const int crease = columnCrease(img, 50, 20, 81);
    std::printf("second difference across the centre column: %d/255\n", crease);
    EXPECT_LE(crease, 2);
}
