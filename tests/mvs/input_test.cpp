// Bad input to estimateDepthMaps is refused with a message naming the view and the problem, and the
// sparse-point helpers (selectSourceViews, depthRangesFromSparse) on a known camera layout.
#include "mvs_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace vitrine::pipeline::mvs;
using namespace vitrine::test::mvs;

namespace {

std::vector<View> twoViews() {
    std::vector<View> v;
    v.push_back(lookAt({0, 0, 0}, {0, 0, -1000}, 64, 48, 32));
    v.push_back(lookAt({100, 0, 0}, {0, 0, -1000}, 64, 48, 32));
    for (View& x : v) {
        x.image.assign(48 * 32, 0.5f);
        x.depthMin = 500;
        x.depthMax = 1500;
    }
    v[1].name = "b.jpg";
    return v;
}

std::string failure(const std::vector<View>& v, const std::vector<std::vector<SourceView>>& s, const MvsSettings& st = {}) {
    auto r = estimateDepthMaps(v, s, st);
    return r.ok() ? std::string("(accepted)") : r.message();
}

const std::vector<std::vector<SourceView>> kSources = {{{1, 1}}, {{0, 1}}};

} // namespace

TEST(MvsInput, refusesBadViewsAndSources) {
    EXPECT_TRUE(estimateDepthMaps(twoViews(), kSources).ok()); // the baseline input is good
    auto v = twoViews();
    EXPECT_NE(failure(v, {{{1, 1}}}).find("2 views but 1 source lists"), std::string::npos);
    v = twoViews();
    v[1].image.resize(10);
    EXPECT_NE(failure(v, kSources).find("view 1 (b.jpg): image has 10 samples"), std::string::npos) << failure(v, kSources);
    v = twoViews();
    v[0].image.clear();
    v[0].width = 0;
    EXPECT_NE(failure(v, kSources).find("view 0: image is 0x32"), std::string::npos) << failure(v, kSources);
    v = twoViews();
    v[0].image[5] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(failure(v, kSources).find("NaN or infinite sample"), std::string::npos);
    v = twoViews();
    v[1].fx = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(failure(v, kSources).find("view 1 (b.jpg): focal length"), std::string::npos);
    v = twoViews();
    v[0].R[4] = std::numeric_limits<double>::infinity();
    EXPECT_NE(failure(v, kSources).find("rotation has a NaN"), std::string::npos);
    v = twoViews();
    v[0].R[0] = 2;
    EXPECT_NE(failure(v, kSources).find("R is not a rotation"), std::string::npos);
    v = twoViews();
    v[0].t[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(failure(v, kSources).find("translation"), std::string::npos);
    v = twoViews();
    v[0].depthMax = 100;
    EXPECT_NE(failure(v, kSources).find("depth range"), std::string::npos);
    v = twoViews();
    EXPECT_NE(failure(v, {{{1, 1}}, {}}).find("view 1 (b.jpg): no source views"), std::string::npos);
    EXPECT_NE(failure(v, {{{5, 1}}, {{0, 1}}}).find("source view 5 is out of range"), std::string::npos);
    EXPECT_NE(failure(v, {{{0, 1}}, {{0, 1}}}).find("lists itself"), std::string::npos);
    EXPECT_NE(failure(v, {{{1, 1}, {1, 2}}, {{0, 1}}}).find("listed twice"), std::string::npos);
    EXPECT_NE(failure({}, {}).find("no views"), std::string::npos);
    MvsSettings s;
    s.windowRadius = 10;
    s.windowStep = 1;
    EXPECT_NE(failure(v, kSources, s).find("samples, more than"), std::string::npos);
    s = {};
    s.iterations = 0;
    EXPECT_NE(failure(v, kSources, s).find("iterations"), std::string::npos);
    s = {};
    s.threads = -1;
    EXPECT_NE(failure(v, kSources, s).find("threads"), std::string::npos);
}

TEST(MvsInput, flatImagesGiveEmptyMapsNotGarbage) {
    // No texture, no NCC: every pixel is invalid, none is made up.
    auto maps = estimateDepthMaps(twoViews(), kSources);
    ASSERT_TRUE(maps.ok());
    for (const DepthMap& m : maps->maps)
        for (float z : m.depth) ASSERT_EQ(z, 0.0f);
}

TEST(MvsViewSelection, scoresBySharedPointsAndAngle) {
    // Five cameras on a line looking at a cloud of points 1 m away: view 0 at x = 0, the others at
    // x = 5, 60, 120 mm, and view 4 far off, sharing no point with view 0.
    std::vector<View> views;
    for (double x : {0.0, 5.0, 60.0, 120.0, 3000.0}) views.push_back(lookAt({x, 0, 0}, {x, 0, -1000}, 500, 64, 48));
    std::vector<SparsePoint> points;
    for (int i = 0; i < 200; ++i) {
        SparsePoint p;
        p.position = {double(i % 20) * 10.0 - 100.0, double(i / 20) * 10.0 - 50.0, -900.0 - double(i % 7) * 30.0};
        p.views = {0, 1, 2, 3};
        points.push_back(p);
        SparsePoint q;
        q.position = {3000.0 + double(i % 20), double(i / 20), -1000.0};
        q.views = {4};
        if (i < 5) q.views.push_back(3); // a few only: under minSharedPoints
        points.push_back(q);
    }
    auto sel = selectSourceViews(views, points);
    ASSERT_TRUE(sel.ok()) << sel.message();
    const auto& s0 = (*sel)[0];
    // View 1 (0.3 deg) is under the minimum angle; views 2 and 3 qualify, the wider first (angle
    // 3.4 deg scores less than 6.8 deg, which saturates at the 5 deg "good" angle).
    ASSERT_EQ(s0.size(), 2u);
    EXPECT_EQ(s0[0].view, 3);
    EXPECT_EQ(s0[1].view, 2);
    EXPECT_NEAR(s0[0].score, 200.0, 1e-9);
    EXPECT_LT(s0[1].score, 200.0);
    EXPECT_GT(s0[1].score, 60.0);
    EXPECT_TRUE((*sel)[4].empty());

    std::vector<View> ranged = views;
    ASSERT_TRUE(depthRangesFromSparse(ranged, points).ok());
    // View 0 sees z in [900, 1080]: the range is [0.75 * 900, 1.25 * 1080].
    EXPECT_NEAR(ranged[0].depthMin, 675.0, 1e-6);
    EXPECT_NEAR(ranged[0].depthMax, 1350.0, 1e-6);

    auto badPoint = points;
    badPoint[0].views.push_back(9);
    auto r = selectSourceViews(views, badPoint);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("sparse point 0: view 9 out of range"), std::string::npos) << r.message();
    std::vector<SparsePoint> none;
    auto r2 = depthRangesFromSparse(ranged, none);
    ASSERT_FALSE(r2.ok());
    EXPECT_NE(r2.message().find("view 0: observes no sparse point"), std::string::npos);
}
