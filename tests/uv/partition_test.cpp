// Partition modes, the stretch bound's split-and-redo, and progress reporting (pipeline/uv, atlas.h).
#include "uv_checks.h"
#include "uv_meshes.h"

#include <gtest/gtest.h>

namespace vitrine::test {
namespace {

using pipeline::uv::AtlasSettings;
using pipeline::uv::buildAtlas;
using pipeline::uv::Partition;

void expectBasics(const TriMesh& m, const pipeline::uv::Atlas& a, const char* name) {
    const AtlasCheck c = checkAtlas(m, a);
    EXPECT_EQ(c.outside, 0u) << name;
    EXPECT_EQ(c.flipped, 0u) << name;
    EXPECT_EQ(c.overlaps, 0u) << name;
    EXPECT_GE(c.minGap, a.report.paddingPx) << name;
    EXPECT_EQ(c.nonDiskCharts, 0u) << name;
}

TEST(UvPartition, forcedModesGiveValidAtlases) {
    const TriMesh sphere = uvSphere(50, 3), cube = subdividedCube(100, 6);
    AtlasSettings geo;
    geo.partition = Partition::Geometric;
    auto a = buildAtlas(sphere, geo);
    ASSERT_TRUE(a) << a.message();
    EXPECT_EQ(a->report.partition, Partition::Geometric);
    EXPECT_EQ(a->report.charts, 6u); // one per dominant axis on a sphere
    expectBasics(sphere, *a, "sphere geometric");
    AtlasSettings org;
    org.partition = Partition::Organic;
    auto b = buildAtlas(cube, org);
    ASSERT_TRUE(b) << b.message();
    EXPECT_EQ(b->report.partition, Partition::Organic);
    EXPECT_GE(b->report.charts, 6u); // a 65-degree cone cannot span two cube sides
    expectBasics(cube, *b, "cube organic");
}

TEST(UvPartition, autoReadsDihedralStatistics) {
    auto cube = buildAtlas(subdividedCube(100, 6), {});
    auto sphere = buildAtlas(uvSphere(50, 3), {});
    ASSERT_TRUE(cube && sphere);
    EXPECT_GT(cube->report.sharpEdgeFraction, 0.05);
    EXPECT_GT(cube->report.flatEdgeFraction, 0.9);
    EXPECT_EQ(sphere->report.sharpEdgeFraction, 0.0);
    EXPECT_LT(sphere->report.flatEdgeFraction, 0.01);
}

// A stretch bound tighter than the wide-cone charts reach makes them split and redo: every resulting
// chart meets it, so the atlas's (area-weighted) L2 does too.
TEST(UvPartition, chartsOverTheStretchBoundAreSplit) {
    const TriMesh m = uvSphere(50, 4);
    AtlasSettings loose;
    loose.organicConeDeg = 85;
    loose.arapIterations = 0; // LSCM alone: ARAP would bring these caps under the bound
    auto a = buildAtlas(m, loose);
    ASSERT_TRUE(a) << a.message();
    AtlasSettings tight = loose;
    tight.maxChartStretch = 1.01;
    auto b = buildAtlas(m, tight);
    ASSERT_TRUE(b) << b.message();
    EXPECT_GT(a->report.stretchL2, 1.01);
    EXPECT_GT(b->report.splitsStretch, 0u);
    EXPECT_GT(b->report.charts, a->report.charts);
    EXPECT_LE(b->report.stretchL2, 1.01);
    expectBasics(m, *b, "sphere tight stretch");
}

// ARAP (Liu et al. 2008) after LSCM evens out the area scale: less area distortion and L2 stretch,
// no flips (checked in expectBasics), on the wide-cone sphere caps.
TEST(UvPartition, arapReducesAreaDistortion) {
    const TriMesh m = uvSphere(50, 4);
    AtlasSettings lscm;
    lscm.organicConeDeg = 85;
    lscm.arapIterations = 0;
    AtlasSettings arap = lscm;
    arap.arapIterations = 5;
    auto a = buildAtlas(m, lscm), b = buildAtlas(m, arap);
    ASSERT_TRUE(a && b);
    std::printf("[uv] sphere cone 85: LSCM area max %.3f mean %.4f L2 %.4f; ARAP (%zu charts kept) area max %.3f mean %.4f L2 %.4f\n",
                a->report.areaDistortionMax, a->report.areaDistortionMean, a->report.stretchL2, b->report.arapCharts,
                b->report.areaDistortionMax, b->report.areaDistortionMean, b->report.stretchL2);
    EXPECT_EQ(a->report.arapCharts, 0u);
    EXPECT_GT(b->report.arapCharts, 0u);
    EXPECT_LT(b->report.areaDistortionMean - 1, 0.8 * (a->report.areaDistortionMean - 1));
    EXPECT_LT(b->report.stretchL2, a->report.stretchL2);
    expectBasics(m, *b, "sphere arap");
}

TEST(UvPartition, progressRisesToOne) {
    std::vector<double> seen;
    auto a = buildAtlas(uvSphere(50, 3), {}, [&](std::string_view stage, double f) {
        EXPECT_EQ(stage, "uv");
        seen.push_back(f);
    });
    ASSERT_TRUE(a) << a.message();
    ASSERT_FALSE(seen.empty());
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

// Messy but valid input: two components, a fin (an edge shared by three faces), a zero-area face, an
// inconsistently oriented face and an unused vertex still give a valid atlas.
TEST(UvPartition, messyMeshesGiveValidAtlases) {
    TriMesh m = uvSphere(50, 2);
    TriMesh c = subdividedCube(40, 3);
    const auto base = std::uint32_t(m.positions.size());
    for (auto p : c.positions) m.positions.push_back(p + glm::dvec3(200, 0, 0));
    for (auto f : c.faces) m.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
    const auto& e = m.faces[0];
    m.positions.push_back((m.positions[e[0]] + m.positions[e[1]]) / 2.0 + glm::dvec3(0, 0, 30)); // fin tip
    m.faces.push_back({e[0], e[1], std::uint32_t(m.positions.size() - 1)});
    m.positions.push_back((m.positions[e[0]] + m.positions[e[2]]) / 2.0); // on an edge: a zero-area face
    m.faces.push_back({e[0], e[2], std::uint32_t(m.positions.size() - 1)});
    std::swap(m.faces[5][1], m.faces[5][2]); // one face flipped against its neighbours
    m.positions.push_back({1e3, 1e3, 1e3});  // unused
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    const AtlasCheck chk = checkAtlas(m, *a);
    EXPECT_EQ(chk.outside, 0u);
    EXPECT_EQ(chk.overlaps, 0u);
    EXPECT_GE(chk.minGap, a->report.paddingPx);
    // The flipped face is its own chart: in uv it is oriented like its 3D winding, like every face.
    EXPECT_EQ(chk.flipped, 0u);
    for (auto v : a->sourceVertex) EXPECT_NE(v, m.positions.size() - 1);
}

} // namespace
} // namespace vitrine::test
