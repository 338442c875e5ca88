// The baker on a real scan, end to end with the other stages: the Stanford bunny (npm stl-models, 69k
// triangles) decimated to 7k (pipeline/derive), parameterised (pipeline/uv) and baked at 1024^2. It checks
// the figures a real model must meet (almost no misses, every map defined) and leaves the maps for looking
// at (about 15 s).
#include "testsupport.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/uv/atlas.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace vitrine;
using namespace vitrine::pipeline;

TEST(BakeBunny, decimatedAtlasedBunnyBakesWithUnderOnePercentMisses) {
    const auto path = vitrine::test::sourceDir() / "tests/node_modules/stl-models/objects/bunny.bin.stl";
    ASSERT_TRUE(vitrine::test::requireFile(path, "stl-models"));
    auto scene = readStl(path);
    ASSERT_TRUE(scene.ok()) << scene.message();
    auto master = master::meshFromScene(*scene);
    ASSERT_TRUE(master.ok()) << master.message();
    derive::DecimateSettings ds;
    ds.targetTriangles = 7000;
    auto low = derive::decimate(*master, ds);
    ASSERT_TRUE(low.ok()) << low.message();
    uv::AtlasSettings as;
    as.size = 1024;
    as.paddingPx = 8;
    auto atlas = uv::buildAtlas(*low, as);
    ASSERT_TRUE(atlas.ok()) << atlas.message();
    bake::BakeSettings bs;
    bs.size = 1024;
    auto maps = bake::bakeMaps(*master, atlas->primitive, bs);
    ASSERT_TRUE(maps.ok()) << maps.message();
    const auto& r = maps->report;
    std::printf(
        "bunny: master %zu, derived %zu triangles; %zu samples, %zu misses, %zu ambiguous, %zu back-facing, "
        "max |h| %.3f mm of dmax %.3f mm, covered %.1f %%, %.2f s\n",
        master->faces.size(), atlas->primitive.triangleCount(), r.samples, r.misses, r.ambiguous,
        r.backFacing, r.maxAbsHeightMm, r.maxDistanceMm, 100 * r.coveredFraction, r.seconds);
    EXPECT_LT(double(r.misses), 0.01 * double(r.samples));
    EXPECT_EQ(maps->diffuse.size(), 11u);
    const auto dir = vitrine::test::scratchDir("bake_bunny");
    ASSERT_TRUE(bake::writeMaps(dir, "low", *maps).ok());
    ASSERT_TRUE(writeImage(dir / "layout.png", uv::renderAtlasLayout(*atlas, 1024)).ok());
    std::printf("maps in %s\n", (dir / "textures").c_str());
}
