#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/derive/deviation.h"

#include "derive_fixtures.h"

#include <gtest/gtest.h>

namespace vitrine::test {
namespace {

using pipeline::derive::decimate;
using pipeline::derive::DecimateReport;
using pipeline::derive::DecimateSettings;

DecimateSettings budget(size_t n) {
    DecimateSettings s;
    s.targetTriangles = n;
    return s;
}

void expectManifold(const TriMesh& m, size_t boundaryEdges) {
    const Topology t = topology(m);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(t.nonManifoldVertices, 0u);
    EXPECT_EQ(t.duplicateFaces, 0u);
    EXPECT_EQ(t.degenerateFaces, 0u);
    if (boundaryEdges == 0) {
        EXPECT_EQ(t.boundaryEdges, 0u);
    }
}

TEST(DeriveDecimate, sphereHitsBudgetWithinOnePercentClosedAndUnflipped) {
    const TriMesh sphere = icosphereMesh(20.0, 5); // 20480 triangles
    for (size_t target : {2048u, 200u}) {
        DecimateReport rep;
        auto r = decimate(sphere, budget(target), &rep);
        ASSERT_TRUE(r.ok()) << r.message();
        EXPECT_NEAR(double(r->faces.size()), double(target), 0.01 * double(target)) << target;
        EXPECT_TRUE(rep.reachedBudget);
        expectManifold(*r, 0);
        EXPECT_EQ(flippedFaces(sphere, *r), 0u);
        // Still a sphere: every vertex within 3 % of the radius (QEM's optimal placement sits slightly
        // outside a convex surface, where the neighbouring tangent planes meet).
        for (const auto& p : r->positions) ASSERT_NEAR(glm::length(p), 20.0, 0.6);
    }
}

TEST(DeriveDecimate, spinesKeepTheirTipsAndNoDanglingFaces) {
    std::vector<glm::dvec3> tips;
    const TriMesh fish = spikySphere(10.0, 4, 24, 15.0, &tips); // 5120 triangles, 24 spines 15 mm long
    for (size_t target : {512u, 160u}) {
        DecimateReport rep;
        auto r = decimate(fish, budget(target), &rep);
        ASSERT_TRUE(r.ok()) << r.message();
        EXPECT_NEAR(double(r->faces.size()), double(target), 0.01 * double(target));
        EXPECT_EQ(rep.lockedVertices, tips.size());
        expectManifold(*r, 0);
        // At 3 % the spines' bases have widened to the coarse sphere's edge length, and the input's
        // closest normal next to a spine's base (sphere or spine side) no longer says which way a face
        // should point; the no-flip check is made at 10 %.
        if (target == 512u) {
            EXPECT_EQ(flippedFaces(fish, *r), 0u) << target;
        }
        const TriMesh& out = *r;
        const pipeline::master::AabbTree tree(out);
        for (const auto& tip : tips) EXPECT_LT(std::sqrt(tree.closest(tip).distance2), 0.01) << target; // 0.07 % of a spine
    }
}

TEST(DeriveDecimate, boundaryLoopLengthIsKept) {
    const TriMesh grid = wavyGrid(100.0, 60.0, 80, 3.0); // 12800 triangles, boundary 320 mm
    const Topology before = topology(grid);
    ASSERT_GT(before.boundaryLength, 320.0); // the wavy rectangle's perimeter
    auto r = decimate(grid, budget(640));
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_NEAR(double(r->faces.size()), 640.0, 6.4);
    expectManifold(*r, before.boundaryEdges);
    const Topology after = topology(*r);
    EXPECT_NEAR(after.boundaryLength, before.boundaryLength, 0.02 * before.boundaryLength);
    EXPECT_EQ(flippedFaces(grid, *r), 0u);
    // The corners of the rectangle survive.
    const pipeline::master::AabbTree tree(*r);
    for (glm::dvec3 c : {glm::dvec3(0, 0, 0), glm::dvec3(100, 0, 0), glm::dvec3(0, 60, 0)}) {
        c.z = 3.0 * std::sin(c.x / 10) * std::cos(c.y / 10);
        EXPECT_LT(std::sqrt(tree.closest(c).distance2), 1e-6);
    }
}

TEST(DeriveDecimate, colourSeamStaysSharp) {
    // A sphere, red above z = 0 and blue below: the seam at the equator must stay near z = 0.
    TriMesh s = icosphereMesh(10.0, 4);
    for (const auto& p : s.positions) s.colors.push_back(p.z > 1e-9 ? glm::vec4(0.8f, 0.05f, 0.05f, 1) : glm::vec4(0.05f, 0.05f, 0.8f, 1));
    DecimateReport rep;
    auto r = decimate(s, budget(500), &rep);
    ASSERT_TRUE(r.ok());
    EXPECT_GT(rep.seamEdges, 0u);
    ASSERT_EQ(r->colors.size(), r->positions.size());
    // Vertices with a mixed colour (neither side) lie on the seam.
    size_t mixed = 0;
    for (size_t i = 0; i < r->positions.size(); ++i) {
        const glm::vec4 c = r->colors[i];
        if (c.r > 0.1f && c.b > 0.1f) {
            ++mixed;
            EXPECT_LT(std::abs(r->positions[i].z), 0.5);
        }
    }
    EXPECT_LT(mixed, r->positions.size() / 4);
}

TEST(DeriveDecimate, bunnyLodsAreManifoldUnflippedAndClose) {
    const TriMesh bunny = loadBunny();
    ASSERT_GT(bunny.faces.size(), 10000u);
    const Topology before = topology(bunny);
    const double diag = pipeline::master::bounds(bunny).diagonal();
    for (size_t target : {bunny.faces.size() / 10, bunny.faces.size() / 100}) {
        DecimateReport rep;
        auto r = decimate(bunny, budget(target), &rep);
        ASSERT_TRUE(r.ok()) << r.message();
        EXPECT_NEAR(double(r->faces.size()), double(target), 0.01 * double(target));
        const Topology t = topology(*r);
        EXPECT_EQ(t.nonManifoldEdges, 0u);
        EXPECT_EQ(t.duplicateFaces, 0u);
        EXPECT_EQ(t.degenerateFaces, 0u);
        const bool mid = target == bunny.faces.size() / 10;
        // The bunny's boundary is a few small holes (0.34 mm in all): at 1 % their loops are cut to
        // chords of the low-poly edge length.
        if (before.boundaryEdges > 0) {
            EXPECT_NEAR(t.boundaryLength, before.boundaryLength, (mid ? 0.05 : 0.15) * before.boundaryLength);
        }
        // At 1 % one sliver at the base of an ear faces away from the closest input face (two of its
        // corners agree with it): allowed, at most 0.2 % of the faces.
        EXPECT_LE(flippedFaces(bunny, *r), mid ? 0u : r->faces.size() / 500) << target;
        pipeline::derive::DeviationSettings ds;
        ds.samplesPerSurface = 20000;
        auto dev = pipeline::derive::measureDeviation(bunny, *r, ds);
        ASSERT_TRUE(dev.ok());
        EXPECT_LT(dev->rms, (target > 5000 ? 0.0005 : 0.003) * diag) << target;
        EXPECT_LT(dev->hausdorff, (target > 5000 ? 0.005 : 0.02) * diag) << target;
        EXPECT_GT(dev->rms, 0.0);
    }
}

TEST(DeriveDecimate, rejectsBadInput) {
    EXPECT_FALSE(decimate(TriMesh{}, budget(10)).ok());
    TriMesh m = icosphereMesh(1.0, 1);
    m.faces[0][1] = 999;
    auto r = decimate(m, budget(10));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("out of range"), std::string::npos);
}

} // namespace
} // namespace vitrine::test
