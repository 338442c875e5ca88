// Repair: each step's count on meshes damaged in known ways.
#include "mesh_fixtures.h"
#include "vitrine/pipeline/master/repair.h"

#include <gtest/gtest.h>

using namespace vitrine;
using namespace vitrine::pipeline::master;

namespace {
using test::fromPrimitive;
void append(TriMesh& a, const TriMesh& b) {
    const auto base = std::uint32_t(a.positions.size());
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    for (auto f : b.faces) a.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}
// Unwelded copy: every face gets its own three corners (what an STL stores).
TriMesh soup(const TriMesh& m) {
    TriMesh s;
    for (auto& f : m.faces) {
        const auto base = std::uint32_t(s.positions.size());
        for (auto v : f) s.positions.push_back(m.positions[v]);
        s.faces.push_back({base, base + 1, base + 2});
    }
    return s;
}
} // namespace

TEST(Repair, cleanSphereIsUntouched) {
    TriMesh m = fromPrimitive(test::icosphere(10, 3));
    auto r = repairMesh(m);
    ASSERT_TRUE(r) << r.message();
    EXPECT_EQ(r->weldedVertices, 0u);
    EXPECT_EQ(r->degenerateFaces + r->duplicateFaces + r->nonManifoldEdges + r->nonManifoldVertexSplits + r->flippedFaces, 0u);
    EXPECT_EQ(r->componentsFound, 1u);
    EXPECT_EQ(r->holesFound, 0u);
    EXPECT_EQ(m.faces.size(), 1280u);
}

TEST(Repair, weldsSoupDropsDegenerateAndDuplicateFacesAndFlipsInconsistentOnes) {
    const TriMesh clean = fromPrimitive(test::icosphere(10, 2)); // 320 faces, 162 vertices
    TriMesh m = soup(clean);
    m.faces.push_back(m.faces[0]);                       // duplicate
    m.faces.push_back({m.faces[1][2], m.faces[1][1], m.faces[1][0]}); // duplicate, reversed
    m.faces.push_back({0, 0, 1});                        // repeated index
    m.positions.push_back(m.positions[0]);
    m.positions.push_back(m.positions[0] + glm::dvec3(1e-9, 0, 0));
    m.faces.push_back({0, std::uint32_t(m.positions.size() - 2), std::uint32_t(m.positions.size() - 1)}); // zero area
    for (int i = 10; i < 15; ++i) std::swap(m.faces[i][1], m.faces[i][2]); // five faces reversed
    auto r = repairMesh(m);
    ASSERT_TRUE(r) << r.message();
    EXPECT_EQ(r->weldedVertices, 320u * 3 - 162 + 1); // + the extra copy of vertex 0
    EXPECT_EQ(r->duplicateFaces, 2u);
    EXPECT_EQ(r->degenerateFaces, 2u);
    EXPECT_EQ(r->flippedFaces, 5u);
    EXPECT_EQ(m.faces.size(), 320u);
    EXPECT_EQ(m.positions.size(), 162u);
    EXPECT_GT(signedVolume(m), 0.0);
}

TEST(Repair, reversedClosedMeshIsTurnedOutward) {
    TriMesh m = fromPrimitive(test::icosphere(10, 2));
    for (auto& f : m.faces) std::swap(f[1], f[2]);
    auto r = repairMesh(m);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->flippedFaces, 320u);
    EXPECT_GT(signedVolume(m), 0.0);
}

TEST(Repair, removesSmallFloatersAndKeepsLargeParts) {
    TriMesh m = fromPrimitive(test::icosphere(50, 3));
    append(m, fromPrimitive(test::icosphere(1, 1), glm::dvec3(80, 0, 0)));  // 2 mm across: a floater
    append(m, fromPrimitive(test::icosphere(30, 2), glm::dvec3(0, 120, 0))); // a second real part
    auto r = repairMesh(m);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->componentsFound, 3u);
    EXPECT_EQ(r->floatingComponentsRemoved, 1u);
    EXPECT_EQ(r->floatingFacesRemoved, 80u);
    EXPECT_EQ(m.faces.size(), 1280u + 320u);
}

TEST(Repair, fillsSmallHolesAndLeavesLargeOnesOpen) {
    TriMesh m = fromPrimitive(test::icosphere(10, 3));
    // A small hole: remove the faces around vertex 0 (a fan of 5). A large one: the bottom cap.
    std::vector<std::array<std::uint32_t, 3>> keep;
    size_t removedSmall = 0;
    for (auto& f : m.faces) {
        const bool atV0 = f[0] == 0 || f[1] == 0 || f[2] == 0;
        const bool bottom = m.positions[f[0]].z < -6 && m.positions[f[1]].z < -6 && m.positions[f[2]].z < -6;
        removedSmall += atV0;
        if (!atV0 && !bottom) keep.push_back(f);
    }
    ASSERT_EQ(removedSmall, 5u);
    m.faces = keep;
    compactVertices(m);
    RepairSettings s;
    s.maxHoleEdges = 10;
    s.maxHoleFraction = 1.0;
    auto r = repairMesh(m, s);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->holesFound, 2u);
    EXPECT_EQ(r->holesFilled, 1u);
    EXPECT_EQ(r->holesLeftOpen, 1u);
    EXPECT_EQ(r->holeFacesAdded, 5u);
    EXPECT_EQ(boundaryLoops(m).size(), 1u);
}

TEST(Repair, splitsNonManifoldEdgesAndVertices) {
    // Three triangles sharing one edge (a "book" of three pages) and two tetrahedra touching at a vertex.
    TriMesh m;
    m.positions = {{0, 0, 0}, {0, 0, 10}, {10, 0, 5}, {-10, 0, 5}, {0, 10, 5}};
    m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    auto r = repairMesh(m);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->nonManifoldEdges, 1u);
    EXPECT_EQ(r->nonManifoldVertexSplits, 2u); // the third page gets its own copy of both edge ends

    TriMesh t;
    t.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {-10, 0, 0}, {0, -10, 0}, {0, 0, -10}};
    t.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
    RepairSettings s;
    s.floaterFraction = 0;
    auto q = repairMesh(t, s);
    ASSERT_TRUE(q);
    EXPECT_EQ(q->nonManifoldEdges, 0u);
    EXPECT_EQ(q->nonManifoldVertexSplits, 1u);
    EXPECT_EQ(t.positions.size(), 8u);
}

TEST(Repair, allDegenerateIsAnError) {
    TriMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    m.faces = {{0, 1, 2}, {0, 0, 1}};
    EXPECT_FALSE(repairMesh(m));
}
