// Parallax occlusion mapping in a UV atlas (shaders/parallax.glsl, "UV atlases"): a sphere whose uvs
// fill one chart in the middle of the map, surrounded by a contrasting (magenta) neighbour chart. Near
// the silhouette the view is grazing; without the fade and the offset bound the POM ray ran out of
// its chart and drew magenta speckles there.
#include "render_fixture.h"
#include "scenes.h"
#include "testsupport.h"

#include "vitrine/renderer/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

using namespace vitrine;
using namespace vitrine::render;

namespace {

class ParallaxAtlas : public test::RenderFixture {};

constexpr int kMap = 256;
constexpr float kChart0 = 0.25f, kChart1 = 0.75f; // the sphere's chart: uv in [0.25, 0.75]^2

constexpr int kDilate = 8;                        // texels of the chart's own values around it (as the baker's dilatePx)

// Inside the chart or its dilated ring (level-0 texels).
bool inChart(int x, int y) {
    const int lo = int(kChart0 * kMap) - kDilate, hi = int(kChart1 * kMap) + kDilate;
    return x >= lo && x < hi && y >= lo && y < hi;
}

int addImageTexture(asset::Scene& s, ImageData img) {
    s.images.push_back(std::move(img));
    asset::Texture t;
    t.image = int(s.images.size()) - 1;
    s.textures.push_back(t);
    return int(s.textures.size()) - 1;
}

asset::Scene atlasSphere() {
    asset::Scene s;
    asset::Primitive p = test::uvSphere(30.0f, glm::vec3(0));
    for (auto& uv : p.uv0) uv = glm::vec2(kChart0) + (kChart1 - kChart0) * uv;
    ImageData colour(kMap, kMap, 4, PixelType::U8), height(kMap, kMap, 1, PixelType::U16);
    for (int y = 0; y < kMap; ++y)
        for (int x = 0; x < kMap; ++x) {
            const float u = (float(x) + 0.5f) / kMap, v = (float(y) + 0.5f) / kMap;
            const bool chart = inChart(x, y);
            // A grey checker of 8-texel squares on the chart (so that the relief's shift shows).
            const glm::vec3 c = chart ? glm::vec3(((x / 8 + y / 8) % 2) ? 0.8f : 0.45f) : glm::vec3(1.0f, 0.0f, 1.0f);
            for (int k = 0; k < 3; ++k) colour.set(x, y, k, c[k]);
            colour.set(x, y, 3, 1.0f);
            // Inside: ripples 0..1; the neighbour chart is a plateau at 1 (the top of the relief).
            const float h = chart ? 0.5f + 0.5f * std::sin(40.0f * u) * std::sin(40.0f * v) : 1.0f;
            height.set(x, y, 0, h);
        }
    asset::Material m;
    m.unlit = true; // the base colour as it is (POM still displaces its uvs), on a black background
    m.baseColorTexture.texture = addImageTexture(s, std::move(colour));
    m.heightTexture.texture = addImageTexture(s, std::move(height));
    m.heightScaleMm = 3.0f;
    m.heightOffsetMm = -3.0f;
    test::addObject(s, std::move(p), m);
    return s;
}

bool magenta(const ImageData& img, int x, int y) {
    const float r = img.get(x, y, 0), g = img.get(x, y, 1), b = img.get(x, y, 2);
    return r > g + 0.15f && b > g + 0.15f;
}

} // namespace

TEST_F(ParallaxAtlas, noNeighbourChartColourNearTheSilhouette) {
    const asset::Scene s = atlasSphere();
    RenderSettings r;
    r.width = r.height = 240;
    r.camera.kind = CameraSpec::Kind::Orbit;
    r.camera.azimuthDeg = -35.0f;
    r.camera.elevationDeg = 20.0f;
    r.camera.distanceMm = 110.0f; // the 60 mm sphere fills about 3/4 of the view: about 1 level-0 texel per pixel
    r.environment.kind = EnvironmentSpec::Kind::None;
    // Trilinear: at the outermost silhouette pixels lavapipe's 16x anisotropic filter with the
    // explicit (undisplaced) gradients POM uses reads far along the huge major axis and shows the
    // neighbour chart even with the relief faded out (see docs/notes/issue2-3.md); that is the filter,
    // not the ray march, which is what this test checks.
    r.maxAnisotropy = 1.0f;
    RenderSettings flat = r;
    flat.parallax = false;
    const ImageData img = render(s, r), ref = render(s, flat);
    ASSERT_FALSE(img.empty() || ref.empty());
    (void)writeImage(test::scratchDir("parallax_atlas") / "sphere.png", img);
    // The sphere's pixels (without parallax: everything not black) and their distance to the background
    // (Chebyshev, by repeated erosion, up to kBand px).
    const int w = img.width, h = img.height, kBand = 12;
    std::vector<int> dist(size_t(w * h), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) dist[size_t(y * w + x)] = ref.get(x, y, 1) > 0.02f ? kBand + 1 : 0;
    for (int pass = 1; pass <= kBand; ++pass)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                int& d = dist[size_t(y * w + x)];
                if (d <= pass) continue;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int xx = x + dx, yy = y + dy;
                        const int n = (xx < 0 || yy < 0 || xx >= w || yy >= h) ? 0 : dist[size_t(yy * w + xx)];
                        if (n == pass - 1) d = pass;
                    }
            }
    int band = 0, speckles = 0, inside = 0, changed = 0, anywhere = 0, refMagenta = 0, refBand = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int d = dist[size_t(y * w + x)];
            if (d == 0) continue;
            ++inside;
            anywhere += magenta(img, x, y);
            refMagenta += magenta(ref, x, y);
            if (std::abs(img.get(x, y, 1) - ref.get(x, y, 1)) > 0.02f) ++changed;
            if (d <= kBand) {
                ++band;
                speckles += magenta(img, x, y);
                refBand += magenta(ref, x, y);
            }
        }
    std::printf("sphere %d px, %d within %d px of the silhouette: %d magenta (%d on the whole sphere); %d px changed by the relief; without POM %d magenta (%d in the band)\n",
                inside, band, kBand, speckles, anywhere, changed, refMagenta, refBand);
    ASSERT_GT(band, 500);
    // Without POM the mip chain itself blends the neighbour in at the pole (uvs converge): POM may add
    // no more than a couple of pixels to that.
    EXPECT_LE(speckles, refBand + 2) << "the relief's rays reached the neighbour chart near the silhouette";
    EXPECT_LE(anywhere, refMagenta + 2) << "the seam (the chart's border) shows the neighbour chart";
    EXPECT_GT(changed, inside / 10) << "the relief should still show away from the silhouette";
}
