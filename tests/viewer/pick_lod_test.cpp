// CPU picking for double-tap framing and the package's level-of-detail discovery (no window).
#include "testsupport.h"

#include "vitrine/renderer/lod_set.h"
#include "vitrine/renderer/pick.h"
#include "vitrine/renderer/window.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {
// Two unit-ish squares (mm): one at z = 0 spanning [-10, 10]^2, one at z = -50, under a node that
// translates everything by (100, 0, 0) mm.
asset::Scene twoSquares() {
    asset::Primitive p;
    p.positions = {{-10, -10, 0}, {10, -10, 0}, {10, 10, 0}, {-10, 10, 0},
                   {-10, -10, -50}, {10, -10, -50}, {10, 10, -50}, {-10, 10, -50}};
    p.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    asset::Scene s = asset::sceneFromPrimitive(p, "squares", "squares");
    s.nodes[0].local = glm::translate(glm::mat4(1.0f), glm::vec3(100, 0, 0));
    return s;
}
} // namespace

TEST(ViewerPick, nearestHitAlongTheRayInWorldMillimetres) {
    const render::ScenePicker picker(twoSquares());
    EXPECT_EQ(picker.triangleCount(), 4u);
    const auto hit = picker.pick({103, 4, 200}, {0, 0, -3}); // direction need not be unit
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->x, 103.0f, 1e-4f);
    EXPECT_NEAR(hit->y, 4.0f, 1e-4f);
    EXPECT_NEAR(hit->z, 0.0f, 1e-4f); // the front square, not the one behind
    const auto back = picker.pick({103, 4, -20}, {0, 0, -1});
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->z, -50.0f, 1e-4f);
    EXPECT_FALSE(picker.pick({3, 4, 200}, {0, 0, -1})) << "the node's 100 mm translation is applied";
    EXPECT_FALSE(picker.pick({103, 4, 200}, {0, 0, 1})) << "nothing behind the origin";
    EXPECT_FALSE(picker.pick({103, 4, 200}, {0, 0, 0}));
    EXPECT_FALSE(picker.pick({103, 4, 200}, {NAN, 0, -1}));
}

TEST(ViewerLods, findsThePackageLevelsAndDeviationMaps) {
    const fs::path dir = test::scratchDir("viewer_lods");
    fs::create_directories(dir / "derived");
    for (const char* f : {"master.glb", "derived/low.glb", "derived/low_deviation.glb"}) std::ofstream(dir / f) << "x";
    for (const fs::path& model : {dir, dir / "master.glb"}) {
        auto set = render::findLods(model);
        ASSERT_TRUE(set) << set.message();
        EXPECT_TRUE(set->has(render::Lod::Master));
        EXPECT_FALSE(set->has(render::Lod::Mid));
        EXPECT_TRUE(set->has(render::Lod::Low));
        EXPECT_EQ(set->deviation[size_t(render::Lod::Low)], dir / "derived/low_deviation.glb");
        EXPECT_TRUE(set->deviation[size_t(render::Lod::Master)].empty()); // no master_deviation.glb yet
        EXPECT_EQ(set->lighter(render::Lod::Master), render::Lod::Low);
        EXPECT_FALSE(set->lighter(render::Lod::Low));
    }
    std::ofstream(dir / "master_deviation.glb") << "x";
    auto withMasterMap = render::findLods(dir);
    ASSERT_TRUE(withMasterMap);
    EXPECT_EQ(withMasterMap->deviation[size_t(render::Lod::Master)], dir / "master_deviation.glb");
    std::ofstream(dir / "other.glb") << "x";
    auto single = render::findLods(dir / "other.glb");
    ASSERT_TRUE(single);
    EXPECT_FALSE(single->has(render::Lod::Low)) << "only master.glb looks for derived/";
    auto missing = render::findLods(dir / "nope.glb");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.message().find("nope.glb"), std::string::npos);
    fs::remove(dir / "master.glb");
    auto noMaster = render::findLods(dir);
    ASSERT_FALSE(noMaster);
    EXPECT_NE(noMaster.message().find("master.glb"), std::string::npos);
    EXPECT_EQ(render::parseLod("mid"), render::Lod::Mid);
    EXPECT_FALSE(render::parseLod("medium"));
}

// The quad-dominant level (derived/quad.glb, as vitrine process writes it) is listed with its map, and
// opened by name; the automatic switch to a lighter level never picks it (it is another kind of surface).
TEST(ViewerLods, findsTheQuadLevelButNeverSwitchesToIt) {
    const fs::path dir = test::scratchDir("viewer_lods_quad");
    fs::create_directories(dir / "derived");
    for (const char* f : {"master.glb", "derived/quad.glb", "derived/quad_deviation.glb"}) std::ofstream(dir / f) << "x";
    auto set = render::findLods(dir);
    ASSERT_TRUE(set) << set.message();
    EXPECT_EQ(set->files[size_t(render::Lod::Quad)], dir / "derived/quad.glb");
    EXPECT_EQ(set->deviation[size_t(render::Lod::Quad)], dir / "derived/quad_deviation.glb");
    EXPECT_FALSE(set->lighter(render::Lod::Master)) << "no mid or low: quad is not a lighter master";
    EXPECT_EQ(render::parseLod("quad"), render::Lod::Quad);
    EXPECT_STREQ(render::lodName(render::Lod::Quad), "quad");
}

// The viewer's default window is shrunk to the monitor's work area, keeping its shape.
TEST(ViewerWindowSize, fitInsideKeepsTheShapeAndNeverGrows) {
    using P = std::pair<int, int>;
    EXPECT_EQ(render::fitInside({1280, 720}, {1280, 752}), (P{1280, 720})); // a 1280x800 laptop, less its panel
    EXPECT_EQ(render::fitInside({1280, 720}, {1024, 720}), (P{1024, 576}));
    EXPECT_EQ(render::fitInside({1280, 720}, {1280, 360}), (P{640, 360}));
    EXPECT_EQ(render::fitInside({640, 480}, {1920, 1080}), (P{640, 480}));
    EXPECT_EQ(render::fitInside({640, 480}, {0, 0}), (P{640, 480})) << "no work area: as given";
}
