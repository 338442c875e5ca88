#include "vitrine/mesh_readers.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace vitrine;

namespace {
std::filesystem::path stlModels() { return std::filesystem::path(VITRINE_NODE_MODULES) / "stl-models"; }
const asset::Primitive& prim(const asset::Scene& s) { return s.meshes.at(0).primitives.at(0); }
} // namespace

TEST(StlReader, binaryBunnyWeldsToTheStanfordVertexCount) {
    auto s = readStl(stlModels() / "objects/bunny.bin.stl");
    ASSERT_TRUE(s) << s.message();
    const auto& p = prim(*s);
    EXPECT_EQ(p.triangleCount(), 69451u);
    // docs/platform.md: the full Stanford bunny has 34,834 vertices; welding must recover them.
    EXPECT_EQ(p.positions.size(), 34834u);
    ASSERT_EQ(p.normals.size(), p.positions.size());
    for (const auto& n : p.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
    for (auto i : p.indices) ASSERT_LT(i, p.positions.size());
}

TEST(StlReader, asciiAndBinaryBunnyAgreeAndUnitsScale) {
    MeshReadOptions m;
    m.unitToMm = 1000.0;
    auto a = readStl(stlModels() / "objects/bunny.ascii.stl", m);
    auto b = readStl(stlModels() / "objects/bunny.bin.stl", m);
    ASSERT_TRUE(a) << a.message();
    ASSERT_TRUE(b) << b.message();
    EXPECT_EQ(prim(*a).triangleCount(), prim(*b).triangleCount());
    EXPECT_EQ(prim(*a).positions.size(), prim(*b).positions.size());
    const auto ba = asset::worldBounds(*a), bb = asset::worldBounds(*b);
    // The bunny is stored in metres (about 0.15 m across); 1000x gives mm.
    EXPECT_NEAR(ba.diagonal(), bb.diagonal(), 1e-2);
    EXPECT_GT(bb.diagonal(), 150.0f);
    EXPECT_LT(bb.diagonal(), 300.0f);
}

TEST(StlReader, cubeWeldsToEightCornersWithMinusZeroMerged) {
    for (const char* f : {"polytopes/cube.bin.stl", "polytopes/cube.ascii.stl"}) {
        auto s = readStl(stlModels() / f);
        ASSERT_TRUE(s) << s.message();
        EXPECT_EQ(prim(*s).triangleCount(), 12u) << f;
        EXPECT_EQ(prim(*s).positions.size(), 8u) << f;
    }
}

TEST(StlReader, binaryWithSolidHeaderIsReadAsBinary) {
    auto s = readStl(stlModels() / "broken/wrongHeader.bin.stl");
    ASSERT_TRUE(s) << s.message();
    EXPECT_EQ(prim(*s).triangleCount(), 12u);
}

TEST(StlReader, acceptsValidButUnusualFiles) {
    // Wrong stored normals are ignored (we recompute them); names need not match.
    for (const char* f : {"broken/wrongNormal.ascii.stl", "broken/wrongNormals.ascii.stl", "broken/solidNameMismatch.ascii.stl",
                          "broken/singleFace.ascii.stl", "broken/missingFace.ascii.stl", "misc/multiWordName.ascii.stl",
                          "misc/multiWordName.bin.stl", "misc/namelessSolid.ascii.stl"}) {
        auto s = readStl(stlModels() / f);
        EXPECT_TRUE(s) << f << ": " << (s ? "" : s.message());
    }
}

TEST(StlReader, rejectsMalformedFilesWithMessagesNamingThem) {
    for (const char* f : {"broken/empty.stl", "broken/fourVertices.ascii.stl", "broken/incorrectFaceCounter.bin.stl",
                          "broken/missingEndsolid.ascii.stl", "broken/missingNormal.ascii.stl", "broken/notANumberNormal.ascii.stl",
                          "broken/quad.ascii.stl", "broken/twoVertices.ascii.stl", "misc/faceless.ascii.stl"}) {
        auto s = readStl(stlModels() / f);
        ASSERT_FALSE(s) << f;
        EXPECT_NE(s.message().find(std::filesystem::path(f).filename().string()), std::string::npos) << s.message();
    }
}

TEST(StlReader, rejectsNanCoordinatesAndAbsurdCounts) {
    const auto dir = test::scratchDir("stl_reader");
    std::vector<unsigned char> bin(84 + 50, 0);
    const std::uint32_t one = 1;
    std::memcpy(&bin[80], &one, 4);
    const float nan = std::nanf("");
    std::memcpy(&bin[84 + 12], &nan, 4);
    test::writeBytes(dir / "nan.stl", bin);
    auto a = readStl(dir / "nan.stl");
    ASSERT_FALSE(a);
    EXPECT_NE(a.message().find("NaN"), std::string::npos) << a.message();

    std::vector<unsigned char> huge(84 + 50 * 3, 0);
    const std::uint32_t many = 4000000000u;
    std::memcpy(&huge[80], &many, 4);
    test::writeBytes(dir / "huge.stl", huge);
    auto b = readStl(dir / "huge.stl");
    ASSERT_FALSE(b);
    EXPECT_NE(b.message().find("huge.stl"), std::string::npos) << b.message();

    test::writeText(dir / "inf.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 inf\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n");
    EXPECT_FALSE(readStl(dir / "inf.stl"));
}

TEST(SceneReader, dispatchesByExtensionAndRejectsUnknownOnes) {
    auto s = readScene(stlModels() / "polytopes/cube.bin.stl");
    ASSERT_TRUE(s) << s.message();
    EXPECT_EQ(prim(*s).triangleCount(), 12u);
    const auto dir = test::scratchDir("scene_reader");
    test::writeText(dir / "x.xyz", "1 2 3\n");
    auto bad = readScene(dir / "x.xyz");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.message().find("x.xyz"), std::string::npos);
    EXPECT_FALSE(readScene(dir / "missing.stl"));
    EXPECT_TRUE(unitToMm("cm") && *unitToMm("cm") == 10.0);
    EXPECT_FALSE(unitToMm("furlong"));
}
