// UV atlas on generated meshes and on the decimated bundled bunny (pipeline/uv, atlas.h).
#include "uv_checks.h"
#include "uv_meshes.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace vitrine::test {
namespace {

using pipeline::uv::AtlasSettings;
using pipeline::uv::buildAtlas;
using pipeline::uv::Partition;

// Bounds stated once, asserted for every mesh (docs/uv.md gives the measured values).
constexpr double kMaxStretchLinf = 3.0;   // Sander Linf, normalised (bunny: 1.69)
constexpr double kMaxStretchL2 = 1.05;    // Sander L2, normalised (all: <= 1.003)
constexpr double kMaxDensitySpread = 0.01; // per-chart texels/mm within +-1 % of the mean

void print(const char* name, const pipeline::uv::Atlas& a, const AtlasCheck& c) {
    const auto& r = a.report;
    std::printf("[uv] %s: %s, %zu charts (splits topo %zu flip %zu stretch %zu), %d^2 px, pad %d, fill %.3f, texel %.3f mm, "
                "L2 %.3f Linf %.3f, area max %.2f mean %.3f, angle mean %.2f max %.1f deg, %.3f s; min gap %d, density spread %.2e\n",
                name, pipeline::uv::partitionName(r.partition), r.charts, r.splitsTopology, r.splitsFlip, r.splitsStretch,
                r.textureSize, r.paddingPx, r.fillRate, r.texelSizeMm, r.stretchL2, r.stretchLinf, r.areaDistortionMax,
                r.areaDistortionMean, r.angleDistortionMeanDeg, r.angleDistortionMaxDeg, r.seconds, c.minGap, c.densitySpread);
}

// The properties every atlas must have.
AtlasCheck expectValidAtlas(const char* name, const TriMesh& mesh, const pipeline::uv::Atlas& a, double minFill) {
    const AtlasCheck c = checkAtlas(mesh, a);
    print(name, a, c);
    // The layout picture, for inspection (build/.../test-output/uv/NAME_atlas.png).
    std::filesystem::create_directories(outputDir() / "uv");
    EXPECT_TRUE(writeImage(outputDir() / "uv" / (std::string(name) + "_atlas.png"), pipeline::uv::renderAtlasLayout(a, 1024)));
    const auto& r = a.report;
    EXPECT_EQ(a.primitive.indices.size(), mesh.faces.size() * 3) << name;
    EXPECT_EQ(a.primitive.uv0.size(), a.primitive.positions.size()) << name;
    EXPECT_EQ(a.primitive.normals.size(), a.primitive.positions.size()) << name;
    EXPECT_EQ(a.sourceVertex.size(), a.primitive.positions.size()) << name;
    for (size_t v = 0; v < a.sourceVertex.size(); ++v)
        EXPECT_LT(glm::length(glm::dvec3(a.primitive.positions[v]) - mesh.positions[a.sourceVertex[v]]), 1e-3) << name;
    EXPECT_EQ(c.outside, 0u) << name;
    EXPECT_EQ(c.flipped, 0u) << name;
    EXPECT_EQ(c.overlaps, 0u) << name;
    EXPECT_GE(c.minGap, r.paddingPx) << name;
    EXPECT_EQ(c.nonDiskCharts, 0u) << name;
    EXPECT_LE(c.densitySpread, kMaxDensitySpread) << name;
    EXPECT_LE(r.stretchLinf, kMaxStretchLinf) << name;
    EXPECT_LE(r.stretchL2, kMaxStretchL2) << name;
    EXPECT_GE(r.fillRate, minFill) << name;
    // Fill rate = covered texels / size^2; conservative rasterisation touches at least that many texels.
    EXPECT_GE(double(c.coveredTexels), r.fillRate * r.textureSize * r.textureSize) << name;
    // Texture size rule (classify.h): smallest 2^n, n in [8, 13], with A_n <= 2^(2n) * F_r.
    const double An = double(r.masterTriangles);
    EXPECT_TRUE((r.textureSize & (r.textureSize - 1)) == 0 && r.textureSize >= 256 && r.textureSize <= 8192) << name;
    EXPECT_TRUE(r.sizeRuleMet) << name;
    EXPECT_LE(An, double(r.textureSize) * r.textureSize * r.fillRate) << name;
    return c;
}

// The next smaller size must miss the rule with the fill rate the packer reaches there.
void expectSmallestSize(const TriMesh& mesh, const AtlasSettings& s, const pipeline::uv::Atlas& a) {
    const int size = a.report.textureSize;
    if (size <= 256) return;
    AtlasSettings smaller = s;
    smaller.size = size / 2;
    auto b = buildAtlas(mesh, smaller);
    if (!b) return; // does not fit at all: the rule is missed a fortiori
    EXPECT_GT(double(a.report.masterTriangles), double(size / 2) * (size / 2) * b->report.fillRate);
    EXPECT_FALSE(b->report.sizeRuleMet);
}

TEST(UvAtlas, sphereGivesFewUnflippedChartsWithEvenDensity) {
    const TriMesh m = uvSphere(50, 4); // 5120 triangles
    AtlasSettings s;
    auto a = buildAtlas(m, s);
    ASSERT_TRUE(a) << a.message();
    EXPECT_EQ(a->report.partition, Partition::Organic);
    expectValidAtlas("sphere", m, *a, 0.58); // measured 0.614
    EXPECT_LE(a->report.charts, 10u);     // measured 7
    expectSmallestSize(m, s, *a);
}

TEST(UvAtlas, cubeIsSplitOnItsSharpEdgesWithHardenedNormals) {
    const TriMesh m = subdividedCube(100, 8); // 768 triangles
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    EXPECT_EQ(a->report.partition, Partition::Geometric);
    expectValidAtlas("cube", m, *a, 0.58); // measured 0.600 (six squares in a square: at most 2/3)
    EXPECT_GE(a->report.charts, 6u);
    EXPECT_EQ(a->report.charts, 6u); // one per side: sides are planar
    // Every sharp edge (dihedral 90 degrees) separates two charts; every flat edge lies inside one.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<size_t>> edgeFaces;
    for (size_t f = 0; f < m.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) edgeFaces[std::minmax(m.faces[f][k], m.faces[f][(k + 1) % 3])].push_back(f);
    auto normal = [&](size_t f) {
        const auto& t = m.faces[f];
        return glm::normalize(glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
    };
    size_t sharp = 0;
    for (const auto& [e, fs] : edgeFaces) {
        ASSERT_EQ(fs.size(), 2u);
        const bool isSharp = glm::dot(normal(fs[0]), normal(fs[1])) < 0.5;
        sharp += isSharp;
        EXPECT_EQ(a->chartOfFace[fs[0]] != a->chartOfFace[fs[1]], isSharp);
    }
    EXPECT_EQ(sharp, 12u * 8u);
    // Hardened: each output vertex's normal is its own side's normal (smooth inside a planar chart,
    // split at the borders): corners have 3 copies, edge vertices 2.
    const auto& p = a->primitive;
    for (size_t t = 0; t < m.faces.size(); ++t)
        for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(glm::dvec3(p.normals[p.indices[3 * t + k]]), normal(t)), 0.99999);
    std::map<std::uint32_t, int> copies;
    for (auto v : a->sourceVertex) ++copies[v];
    int corners = 0;
    for (auto [v, n] : copies) {
        const glm::dvec3 q = glm::abs(m.positions[v]);
        const int onEdge = (std::abs(q.x - 50) < 1e-9) + (std::abs(q.y - 50) < 1e-9) + (std::abs(q.z - 50) < 1e-9);
        EXPECT_EQ(n, onEdge) << v;
        corners += onEdge == 3;
    }
    EXPECT_EQ(corners, 8);
}

// A chart can hold a crease: a geometric chart is bounded by edges sharper than featureAngleDeg, so it holds
// a vertex whose faces turn by more than the crease angle in smaller steps (the apex of a shallow cone
// here; the involute flank of a gear tooth in tests/process). The hardened normals still split there, as the
// level without maps is shaded (creaseAngleDeg), so the textured level is not shaded rounder than the plain
// one; at 180 degrees each chart is smooth.
TEST(UvAtlas, hardenedNormalsSplitAtCreasesInsideAChart) {
    // A cone of 24 sides sloping 35 degrees on a flat base: neighbouring sides meet at about 9 degrees,
    // opposite ones at 70, the base at 145.
    TriMesh m;
    const int n = 24;
    const double r = 40, h = r * std::tan(35.0 * M_PI / 180.0);
    m.positions.push_back({0, 0, h});
    m.positions.push_back({0, 0, 0});
    for (int i = 0; i < n; ++i) m.positions.push_back({r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), 0});
    for (int i = 0; i < n; ++i) {
        const std::uint32_t a = 2 + i, b = 2 + (i + 1) % n;
        m.faces.push_back({0, a, b});
        m.faces.push_back({1, b, a});
    }
    auto faceNormal = [&](size_t f) {
        const auto& t = m.faces[f];
        return glm::normalize(glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
    };
    AtlasSettings s;
    s.partition = Partition::Geometric;
    for (const double crease : {60.0, 180.0}) {
        s.creaseAngleDeg = crease;
        auto a = buildAtlas(m, s);
        ASSERT_TRUE(a) << a.message();
        // The precondition: one chart holds two sides of the cone that meet at the apex at over 60 degrees.
        bool creaseInside = false;
        for (size_t f = 0; f < m.faces.size(); f += 2)
            for (size_t g = 0; g < m.faces.size(); g += 2)
                creaseInside |= a->chartOfFace[f] == a->chartOfFace[g] && glm::dot(faceNormal(f), faceNormal(g)) < 0.5;
        ASSERT_TRUE(creaseInside) << "no chart holds a crease: the test does not test";
        const auto& p = a->primitive;
        double worst = 0; // the largest angle between a corner's hardened normal and its own face's normal
        for (size_t t = 0; t < m.faces.size(); ++t)
            for (int k = 0; k < 3; ++k)
                worst = std::max(worst, std::acos(std::clamp(glm::dot(glm::dvec3(p.normals[p.indices[3 * t + k]]), faceNormal(t)), -1.0, 1.0)) * 180 / M_PI);
        // 60 degrees: each apex corner averages the sides within 60 degrees of its own (measured 21.1); the
        // whole fan's mean, which the hardening gave before, leans 35.2, as at 180, where the apex is one vertex.
        std::printf("[uv] cone, crease %.0f deg: worst corner normal %.2f deg from its face\n", crease, worst);
        if (crease < 90) EXPECT_LT(worst, 25.0);
        else EXPECT_NEAR(worst, 35.0, 0.5);
        expectValidAtlas("cone", m, *a, 0.2);
    }
}

// Inside a chart, the two faces of an edge share the output vertices (so the hardened normal is one
// value on both sides); across a chart border the copies differ. Normals are unit and, on a smooth
// sphere, within a few degrees of the true normal.
TEST(UvAtlas, hardenedNormalsAreSharedInsideChartsAndSplitAtBorders) {
    const TriMesh m = uvSphere(50, 4);
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    const auto& p = a->primitive;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<size_t>> edgeFaces;
    for (size_t f = 0; f < m.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) edgeFaces[std::minmax(m.faces[f][k], m.faces[f][(k + 1) % 3])].push_back(f);
    auto outVertex = [&](size_t f, std::uint32_t v) {
        for (int k = 0; k < 3; ++k)
            if (m.faces[f][k] == v) return p.indices[3 * f + k];
        return ~0u;
    };
    size_t inside = 0, border = 0;
    for (const auto& [e, fs] : edgeFaces) {
        const bool same = a->chartOfFace[fs[0]] == a->chartOfFace[fs[1]];
        for (auto v : {e.first, e.second}) {
            const auto o0 = outVertex(fs[0], v), o1 = outVertex(fs[1], v);
            if (same) {
                EXPECT_EQ(o0, o1);
            } else {
                EXPECT_NE(o0, o1);
                EXPECT_EQ(a->sourceVertex[o0], a->sourceVertex[o1]);
            }
        }
        (same ? inside : border)++;
    }
    EXPECT_GT(inside, 0u);
    EXPECT_GT(border, 0u);
    double worst = 0;
    for (size_t v = 0; v < p.positions.size(); ++v) {
        EXPECT_NEAR(glm::length(p.normals[v]), 1.0f, 1e-5f);
        worst = std::max(worst, std::acos(std::min(1.0, glm::dot(glm::dvec3(p.normals[v]), glm::normalize(glm::dvec3(p.positions[v]))))) * 180 / M_PI);
    }
    EXPECT_LT(worst, 3.0);
}

// Auto's verdict on a mesh's own edges (the bake asks it of the master for every level): a cube is machined,
// a sphere and a bunny are not.
TEST(UvAtlas, choosePartitionTellsMachinedFromOrganic) {
    EXPECT_EQ(pipeline::uv::choosePartition(subdividedCube(100, 8)), Partition::Geometric);
    EXPECT_EQ(pipeline::uv::choosePartition(uvSphere(50, 4)), Partition::Organic);
    EXPECT_EQ(pipeline::uv::choosePartition(decimatedBunny(5000)), Partition::Organic);
    EXPECT_EQ(pipeline::uv::choosePartition(TriMesh{}), Partition::Organic);
}

TEST(UvAtlas, torusIsCutIntoDisks) {
    const TriMesh m = torus(60, 20, 64, 24); // genus 1, 3072 triangles
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    expectValidAtlas("torus", m, *a, 0.45); // measured 0.495
    EXPECT_LE(a->report.charts, 24u);    // measured 16
}

TEST(UvAtlas, bumpyBlobGivesFewCharts) {
    const TriMesh m = uvSphere(50, 5, 0.25); // 20480 triangles
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    EXPECT_EQ(a->report.partition, Partition::Organic);
    expectValidAtlas("blob", m, *a, 0.55); // measured 0.588
    EXPECT_LE(a->report.charts, 12u);   // measured 8
}

TEST(UvAtlas, planeWithHoleIsCutIntoDisks) {
    const TriMesh m = planeWithHole(100, 40, 20);
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    expectValidAtlas("plane_hole", m, *a, 0.4); // measured 0.421: two C-shaped halves in a square
    EXPECT_GE(a->report.charts, 2u); // an annulus is not a disk
    EXPECT_GE(a->report.splitsTopology, 1u);
    EXPECT_LE(a->report.charts, 4u);
}

TEST(UvAtlas, decimatedBunnyAtlasIsValid) {
    size_t master = 0;
    const TriMesh m = decimatedBunny(10000, &master);
    ASSERT_GT(m.faces.size(), 9000u);
    AtlasSettings s;
    s.masterTriangles = master;
    auto a = buildAtlas(m, s);
    ASSERT_TRUE(a) << a.message();
    EXPECT_EQ(a->report.partition, Partition::Organic);
    expectValidAtlas("bunny", m, *a, 0.58); // measured 0.612
    EXPECT_LE(a->report.charts, 80u);    // measured 60
    EXPECT_EQ(a->report.masterTriangles, 69451u);
    expectSmallestSize(m, s, *a);
}

// The size rule at two master sizes on a 20k-triangle LoD. (Its time is printed, not asserted: speed is
// measured in benchmarks, never in tests.)
TEST(UvAtlas, twentyThousandTrianglesFollowTheSizeRuleForTwoMasters) {
    const TriMesh m = decimatedBunny(20000);
    ASSERT_GT(m.faces.size(), 19000u);
    // A 1M-triangle master asks for a 2048^2 map (1M <= 2048^2 * F_r): the packer's largest grid.
    for (size_t master : {size_t(69451), size_t(1000000)}) {
        AtlasSettings s;
        s.masterTriangles = master;
        auto a = buildAtlas(m, s);
        ASSERT_TRUE(a) << a.message();
        std::printf("[uv] bunny 20k, master %zu: %zu charts, %d^2, fill %.3f, %.3f s\n", master, a->report.charts, a->report.textureSize,
                    a->report.fillRate, a->report.seconds);
        EXPECT_EQ(a->report.textureSize, master > 100000 ? 2048 : 512);
        expectSmallestSize(m, s, *a);
    }
}

TEST(UvAtlas, forcedSizeAndPaddingAreHonoured) {
    const TriMesh m = uvSphere(50, 3);
    AtlasSettings s;
    s.size = 1024;
    s.paddingPx = 8;
    auto a = buildAtlas(m, s);
    ASSERT_TRUE(a) << a.message();
    EXPECT_EQ(a->report.textureSize, 1024);
    const AtlasCheck c = checkAtlas(m, *a);
    EXPECT_EQ(c.overlaps, 0u);
    EXPECT_GE(c.minGap, 8);
    EXPECT_EQ(c.flipped, 0u);
}

TEST(UvAtlas, vertexColoursFollowTheSplitVertices) {
    TriMesh m = subdividedCube(100, 4);
    for (auto& p : m.positions) m.colors.push_back(glm::vec4(glm::vec3(p / 100.0 + 0.5), 1));
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    ASSERT_EQ(a->primitive.colors.size(), a->primitive.positions.size());
    for (size_t v = 0; v < a->sourceVertex.size(); ++v) EXPECT_EQ(a->primitive.colors[v], m.colors[a->sourceVertex[v]]);
}

TEST(UvAtlas, layoutImageShowsTheCharts) {
    const TriMesh m = uvSphere(50, 4);
    auto a = buildAtlas(m, {});
    ASSERT_TRUE(a) << a.message();
    const ImageData img = pipeline::uv::renderAtlasLayout(*a, 512);
    ASSERT_EQ(img.width, 512);
    ASSERT_EQ(img.height, 512);
    ASSERT_EQ(img.channels, 3);
    size_t painted = 0;
    for (int y = 0; y < 512; ++y)
        for (int x = 0; x < 512; ++x) painted += std::abs(img.get(x, y, 0) - 0.15f) > 0.01f || std::abs(img.get(x, y, 1) - 0.15f) > 0.01f;
    // Painted pixels: the covered area (fill rate) plus outlines drawn on the chart borders.
    const double frac = double(painted) / (512.0 * 512.0);
    EXPECT_GT(frac, a->report.fillRate * 0.95);
    EXPECT_LT(frac, a->report.fillRate * 1.2);
}

TEST(UvAtlas, rejectsBadInput) {
    AtlasSettings s;
    auto empty = buildAtlas(TriMesh{}, s);
    ASSERT_FALSE(empty);
    EXPECT_NE(empty.message().find("no triangles"), std::string::npos) << empty.message();
    TriMesh nan = uvSphere(10, 1);
    nan.positions[3].y = std::nan("");
    auto n = buildAtlas(nan, s);
    ASSERT_FALSE(n);
    EXPECT_NE(n.message().find("vertex 3"), std::string::npos) << n.message();
    TriMesh range = uvSphere(10, 1);
    range.faces[5][1] = 100000;
    auto r = buildAtlas(range, s);
    ASSERT_FALSE(r);
    EXPECT_NE(r.message().find("face 5"), std::string::npos) << r.message();
    TriMesh rep = uvSphere(10, 1);
    rep.faces[2][1] = rep.faces[2][0];
    EXPECT_FALSE(buildAtlas(rep, s));
    AtlasSettings bad;
    bad.size = 1000;
    auto b = buildAtlas(uvSphere(10, 1), bad);
    ASSERT_FALSE(b);
    EXPECT_NE(b.message().find("power of two"), std::string::npos) << b.message();
    bad = {}, bad.paddingPx = -1;
    EXPECT_FALSE(buildAtlas(uvSphere(10, 1), bad));
    // Too many charts for a tiny forced atlas: an error, not a broken layout.
    bad = {}, bad.size = 16, bad.paddingPx = 8;
    auto tiny = buildAtlas(uvSphere(50, 3), bad);
    ASSERT_FALSE(tiny);
    EXPECT_NE(tiny.message().find("do not fit"), std::string::npos) << tiny.message();
}

} // namespace
} // namespace vitrine::test
