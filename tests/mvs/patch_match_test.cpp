// PatchMatch stereo on rendered analytic scenes (docs/mvs.md, "Measured"): a slanted plane (two views)
// and a sphere before a wall (three views). Depth error is reported as the disparity error it makes for
// the reference-to-source baseline, f B |1/z - 1/z_true| in px.
#include "mvs_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

using namespace vitrine::pipeline::mvs;
using namespace vitrine::test::mvs;

namespace {

void setRanges(std::vector<View>& views, const Scene& scene) {
    for (size_t i = 0; i < views.size(); ++i) {
        const Truth t = truthFor(scene, views, int(i));
        float lo = 1e30f, hi = 0;
        for (float z : t.depth)
            if (z > 0) lo = std::min(lo, z), hi = std::max(hi, z);
        views[i].depthMin = 0.75 * lo;
        views[i].depthMax = 1.25 * hi;
    }
}

double distance(const Vec3& a, const Vec3& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

void print(const char* what, const Accuracy& a) {
    std::printf("%-22s median %.3f px, p90 %.3f px, normal median %.2f deg p90 %.2f deg, completeness %.3f (%d/%d), "
                ">1px %.4f\n",
                what, a.medianPx, a.p90Px, a.medianNormalDeg, a.p90NormalDeg, a.completeness, a.valid, a.covisible, a.outliers);
}

struct PlaneSetup {
    Scene scene;
    std::vector<View> views;
    std::vector<std::vector<SourceView>> sources;
};

PlaneSetup planeSetup(int w, int h) {
    PlaneSetup p;
    p.scene.planes.push_back({{0, 0, -1000}, {0.35, 0.2, 1.0}}); // tilted about 22 deg
    p.scene.texturePeriod = 80;
    const double f = 1.0 * w;
    p.views.push_back(lookAt({0, 0, 0}, {0, 0, -1000}, f, w, h));
    p.views.push_back(lookAt({120, 10, 0}, {0, 0, -1000}, f, w, h));
    render(p.scene, p.views[0], 1);
    render(p.scene, p.views[1], 2);
    setRanges(p.views, p.scene);
    p.sources = {{{1, 1.0}}, {{0, 1.0}}};
    return p;
}

} // namespace

TEST(MvsPatchMatch, slantedPlaneTwoViews) {
    PlaneSetup p = planeSetup(200, 150);
    auto maps = estimateDepthMaps(p.views, p.sources);
    ASSERT_TRUE(maps.ok()) << maps.message();
    ASSERT_EQ(maps->maps.size(), 2u);
    const double baseline = distance(cameraCentre(p.views[0]), cameraCentre(p.views[1]));
    for (int v = 0; v < 2; ++v) {
        const DepthMap& m = maps->maps[size_t(v)];
        ASSERT_EQ(m.width, 200);
        ASSERT_EQ(m.height, 150);
        const Accuracy a = measure(m, truthFor(p.scene, p.views, v), p.views[size_t(v)].fx, baseline);
        print(v == 0 ? "plane view 0:" : "plane view 1:", a);
        EXPECT_LE(a.medianPx, 0.2);
        EXPECT_LE(a.p90Px, 0.6);
        EXPECT_LE(a.medianNormalDeg, 5.0);
        EXPECT_GE(a.completeness, 0.85);
        EXPECT_LE(a.outliers, 0.02);
        // Normals are unit and face the camera; invalid pixels are all zero.
        for (size_t i = 0; i < m.depth.size(); ++i) {
            const float* n = &m.normal[3 * i];
            if (m.depth[i] > 0) {
                const double ray[3] = {(double(i % 200) - m.cx) / m.fx, (double(i / 200) - m.cy) / m.fy, 1.0};
                ASSERT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-4);
                ASSERT_LT(n[0] * ray[0] + n[1] * ray[1] + n[2] * ray[2], 0.0);
                ASSERT_LE(m.cost[i], 2.0f);
            } else {
                ASSERT_EQ(n[0], 0.0f);
                ASSERT_EQ(n[2], 0.0f);
            }
        }
    }
}

TEST(MvsPatchMatch, sphereBeforeWallThreeViews) {
    Scene scene;
    scene.planes.push_back({{0, 0, -1300}, {0, 0, 1}});
    scene.spheres.push_back({{0, 0, -900}, 200});
    scene.texturePeriod = 80;
    const int w = 200, h = 150;
    const double f = 200;
    std::vector<View> views;
    views.push_back(lookAt({0, 0, 0}, {0, 0, -900}, f, w, h));
    views.push_back(lookAt({-110, 0, 0}, {0, 0, -900}, f, w, h));
    views.push_back(lookAt({110, 0, 0}, {0, 0, -900}, f, w, h));
    for (size_t i = 0; i < views.size(); ++i) render(scene, views[i], 10 + unsigned(i));
    setRanges(views, scene);
    std::vector<std::vector<SourceView>> sources = {{{1, 1}, {2, 1}}, {{0, 1}, {2, 0.5}}, {{0, 1}, {1, 0.5}}};
    auto maps = estimateDepthMaps(views, sources);
    ASSERT_TRUE(maps.ok()) << maps.message();
    const Truth truth = truthFor(scene, views, 0);
    const double baseline = 110;
    const Accuracy sphere = measure(maps->maps[0], truth, f, baseline, 1);
    const Accuracy wall = measure(maps->maps[0], truth, f, baseline, 0);
    print("sphere (ref view):", sphere);
    print("wall (ref view):", wall);
    EXPECT_LE(sphere.medianPx, 0.25);
    EXPECT_LE(sphere.p90Px, 0.8);
    EXPECT_LE(sphere.medianNormalDeg, 8.0);
    EXPECT_GE(sphere.completeness, 0.85);
    EXPECT_LE(sphere.outliers, 0.03);
    EXPECT_LE(wall.medianPx, 0.25);
    EXPECT_GE(wall.completeness, 0.7);
    EXPECT_LE(wall.outliers, 0.05);
}

TEST(MvsPatchMatch, identicalForOneAndTwoThreads) {
    PlaneSetup p = planeSetup(128, 96);
    MvsSettings s;
    s.threads = 1;
    auto a = estimateDepthMaps(p.views, p.sources, s);
    s.threads = 2;
    auto b = estimateDepthMaps(p.views, p.sources, s);
    ASSERT_TRUE(a.ok() && b.ok());
    int valid = 0;
    for (size_t v = 0; v < 2; ++v) {
        const DepthMap &ma = a->maps[v], &mb = b->maps[v];
        ASSERT_EQ(ma.depth.size(), mb.depth.size());
        EXPECT_EQ(std::memcmp(ma.depth.data(), mb.depth.data(), ma.depth.size() * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(ma.normal.data(), mb.normal.data(), ma.normal.size() * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(ma.cost.data(), mb.cost.data(), ma.cost.size() * sizeof(float)), 0);
        for (float z : ma.depth) valid += z > 0;
    }
    EXPECT_GT(valid, 128 * 96); // most of both maps: the comparison is not of two empty maps
    // Another seed gives another (equally good) result: the random numbers are really used.
    s.seed = 7;
    auto c = estimateDepthMaps(p.views, p.sources, s);
    ASSERT_TRUE(c.ok());
    EXPECT_NE(std::memcmp(a->maps[0].depth.data(), c->maps[0].depth.data(), a->maps[0].depth.size() * sizeof(float)), 0);
}

TEST(MvsPatchMatch, downscalesAboveMaxImageSize) {
    PlaneSetup p = planeSetup(240, 180);
    MvsSettings s;
    s.maxImageSize = 120;
    auto maps = estimateDepthMaps(p.views, p.sources, s);
    ASSERT_TRUE(maps.ok()) << maps.message();
    const DepthMap& m = maps->maps[0];
    EXPECT_EQ(m.width, 120);
    EXPECT_EQ(m.height, 90);
    EXPECT_NEAR(m.fx, 120.0, 1e-9);
    EXPECT_NEAR(m.cx, (119.5 + 0.5) * 0.5 - 0.5, 1e-9);
    // Truth at the working resolution: the same cameras with the scaled intrinsics.
    std::vector<View> small = p.views;
    for (View& v : small) {
        v.width = 120;
        v.height = 90;
        v.fx = v.fy = m.fx;
        v.cx = m.cx;
        v.cy = m.cy;
    }
    const double baseline = distance(cameraCentre(p.views[0]), cameraCentre(p.views[1]));
    const Accuracy a = measure(m, truthFor(p.scene, small, 0), m.fx, baseline);
    print("plane at half size:", a);
    EXPECT_LE(a.medianPx, 0.25);
    EXPECT_GE(a.completeness, 0.8);
}

TEST(MvsPatchMatch, sourceExposureDoesNotMatter) {
    // NCC is invariant to gain and offset: a source photographed darker and with a lifted black
    // (0.6 g + 0.1) matches as well as the original. A cost on raw grey-level differences would not.
    PlaneSetup p = planeSetup(160, 120);
    for (float& g : p.views[1].image) g = 0.6f * g + 0.1f;
    auto maps = estimateDepthMaps(p.views, p.sources);
    ASSERT_TRUE(maps.ok()) << maps.message();
    const double baseline = distance(cameraCentre(p.views[0]), cameraCentre(p.views[1]));
    const Accuracy a = measure(maps->maps[0], truthFor(p.scene, p.views, 0), p.views[0].fx, baseline);
    print("plane, darker source:", a);
    EXPECT_LE(a.medianPx, 0.2);
    EXPECT_GE(a.completeness, 0.85);
    EXPECT_LE(a.outliers, 0.02);
}

TEST(MvsPatchMatch, perPixelSourceSubsetsOnFiveViews) {
    // Five views of the plane, four sources each, perPixelSources 3: from the second sweep on, each
    // pixel scores its candidates on its own three best sources. The result must stay as accurate as
    // scoring all four, and byte-identical across thread counts (the subsets are per pixel). Fewer
    // sweeps than the default keep the test short.
    Scene scene;
    scene.planes.push_back({{0, 0, -1000}, {0.35, 0.2, 1.0}});
    scene.texturePeriod = 80;
    const int w = 96, h = 72;
    std::vector<View> views;
    const double xs[5] = {0, 60, -60, 120, -120};
    for (int i = 0; i < 5; ++i) {
        views.push_back(lookAt({xs[i], 15.0 * (i % 2), 0}, {0, 0, -1000}, w, w, h));
        render(scene, views.back(), 40u + unsigned(i));
    }
    setRanges(views, scene);
    std::vector<std::vector<SourceView>> sources(5);
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            if (j != i) sources[size_t(i)].push_back({j, 1.0 / (1.0 + std::abs(xs[i] - xs[j]))});
    MvsSettings s;
    s.iterations = 3;
    s.geometricIterations = 1;
    s.perPixelSources = 3;
    s.threads = 1;
    auto one = estimateDepthMaps(views, sources, s);
    s.threads = 2;
    auto two = estimateDepthMaps(views, sources, s);
    s.perPixelSources = 0;
    auto all = estimateDepthMaps(views, sources, s);
    ASSERT_TRUE(one.ok() && two.ok() && all.ok());
    for (size_t v = 0; v < 5; ++v) {
        EXPECT_EQ(std::memcmp(one->maps[v].depth.data(), two->maps[v].depth.data(), one->maps[v].depth.size() * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(one->maps[v].normal.data(), two->maps[v].normal.data(), one->maps[v].normal.size() * sizeof(float)), 0);
    }
    EXPECT_NE(std::memcmp(one->maps[0].depth.data(), all->maps[0].depth.data(), one->maps[0].depth.size() * sizeof(float)), 0)
        << "the subsets changed nothing: are they used?";
    const Truth truth = truthFor(scene, views, 0);
    const Accuracy sub = measure(one->maps[0], truth, w, 60), full = measure(all->maps[0], truth, w, 60);
    print("5 views, subsets:", sub);
    print("5 views, all sources:", full);
    EXPECT_LE(sub.medianPx, 0.2);
    EXPECT_GE(sub.completeness, 0.85);
    EXPECT_LE(sub.outliers, 0.02);
    EXPECT_LE(sub.medianPx, 1.5 * full.medianPx + 0.01);
    EXPECT_GE(sub.completeness, full.completeness - 0.03);
}
