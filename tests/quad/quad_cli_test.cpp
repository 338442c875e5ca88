// `vitrine derive --method quad`, run as a user would, and the OBJ writer that keeps the quads.
#include "quad_fixtures.h"
#include "vitrine/obj_writer.h"
#include "vitrine/ply_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace vitrine::test {
namespace {

// Counts "f" lines by their number of vertices: [3] triangles, [4] quads, [0] anything else.
std::array<size_t, 5> objFaceSizes(const std::filesystem::path& p) {
    std::array<size_t, 5> n{};
    std::istringstream in(readText(p));
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("f ", 0) != 0) continue;
        std::istringstream ls(line.substr(2));
        size_t k = 0;
        for (std::string w; ls >> w;) ++k;
        ++n[k == 3 || k == 4 ? k : 0];
    }
    return n;
}


TEST(QuadCli, deriveWritesQuadObjAndTriangulatedGlb) {
    const auto dir = scratchDir("quad_cli");
    ASSERT_TRUE(writePly(dir / "cube.ply", pipeline::master::toPrimitive(subdividedCube(100.0, 20))).ok());
    std::string out;
    const int rc = runCommand(vitrineBinary().string() + " derive " + (dir / "cube.ply").string() + " --out " + (dir / "out").string() +
                                  " --method quad --lod mid:600,low:150 --samples 5000 2>&1",
                              &out);
    ASSERT_EQ(rc, 0) << out;
    for (const char* name : {"mid", "low"}) {
        const auto obj = dir / "out" / "derived" / (std::string(name) + ".obj");
        const auto glb = dir / "out" / "derived" / (std::string(name) + ".glb");
        ASSERT_TRUE(std::filesystem::exists(obj)) << obj;
        const auto sizes = objFaceSizes(obj);
        const double target = std::string(name) == "mid" ? 600 : 150;
        EXPECT_EQ(sizes[0], 0u);
        EXPECT_NEAR(double(sizes[3] + sizes[4]), target, 0.2 * target) << name;
        EXPECT_GE(double(sizes[4]), 0.9 * double(sizes[3] + sizes[4])) << name; // quads kept in the OBJ
        // Our OBJ reader triangulates: two triangles per quad; the glTF holds the same triangulation.
        EXPECT_EQ(triangles(obj), 2 * sizes[4] + sizes[3]) << name;
        EXPECT_EQ(triangles(glb), 2 * sizes[4] + sizes[3]) << name;
        // The deviation map: the same surface subdivided 1-to-4 (the cube master has 4,800 triangles).
        EXPECT_GE(triangles(dir / "out" / "derived" / (std::string(name) + "_deviation.glb")), 4 * triangles(glb));
    }
    const std::string report = readText(dir / "out" / "derived/report.json");
    for (const char* key : {"\"method\": \"quad\"", "\"quad_fraction\"", "\"quads\"", "\"obj_file\": \"derived/mid.obj\"", "\"hausdorff_mm\""})
        EXPECT_NE(report.find(key), std::string::npos) << key << "\n" << report;
}

TEST(QuadCli, quadMethodRejectsMissingMaster) {
    const auto dir = scratchDir("quad_cli_bad");
    std::string out;
    const int rc = runCommand(vitrineBinary().string() + " derive " + (dir / "missing.ply").string() + " --out " + (dir / "out").string() +
                                  " --method quad 2>&1",
                              &out);
    EXPECT_EQ(rc, 2);
    EXPECT_NE(out.find("missing.ply"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "derived"));
}

TEST(QuadCli, curvatureWeightIsCheckedAndRecorded) {
    const auto dir = scratchDir("quad_cli_curvature");
    ASSERT_TRUE(writePly(dir / "cube.ply", pipeline::master::toPrimitive(subdividedCube(100.0, 10))).ok());
    const std::string base = vitrineBinary().string() + " derive " + (dir / "cube.ply").string() + " --out " + (dir / "out").string();
    std::string out;
    EXPECT_EQ(runCommand(base + " --method quad --curvature-weight 3 2>&1", &out), 2);
    EXPECT_NE(out.find("--curvature-weight must be in [0, 2]"), std::string::npos) << out;
    EXPECT_EQ(runCommand(base + " --curvature-weight 1 2>&1", &out), 2); // decimation has no orientation field
    EXPECT_NE(out.find("applies to --method quad"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "derived"));
    ASSERT_EQ(runCommand(base + " --method quad --curvature-weight 1.5 --lod low:150 --samples 2000 2>&1", &out), 0) << out;
    EXPECT_NE(readText(dir / "out" / "derived/report.json").find("\"curvature_weight\": 1.5"), std::string::npos);
}

// The level named quad is quad-dominant beside decimated levels (as `vitrine process` writes them).
TEST(QuadCli, aLevelNamedQuadIsQuadDominantBesideDecimatedOnes) {
    const auto dir = scratchDir("quad_cli_mixed");
    ASSERT_TRUE(writePly(dir / "cube.ply", pipeline::master::toPrimitive(subdividedCube(100.0, 20))).ok());
    const std::string base = vitrineBinary().string() + " derive " + (dir / "cube.ply").string() + " --out " + (dir / "out").string() + " --samples 2000";
    std::string out;
    EXPECT_EQ(runCommand(base + " --lod mid:600,other 2>&1", &out), 2);
    EXPECT_NE(out.find("--lod other: needs a triangle count"), std::string::npos) << out;
    ASSERT_EQ(runCommand(base + " --lod mid:600,quad 2>&1", &out), 0) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "derived/mid.obj")); // decimated: no quads to keep
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "derived/quad.obj"));
    const std::string report = readText(dir / "out" / "derived/report.json");
    EXPECT_NE(report.find("\"method\": \"decimate\""), std::string::npos) << report;
    EXPECT_NE(report.find("\"method\": \"quad\""), std::string::npos) << report;
    // The quad level's default budget: twice the low level's default (1 % of 4,800) as glTF triangles,
    // so 48 faces.
    EXPECT_NE(report.find("\"target_faces\": 48"), std::string::npos) << report;
}

TEST(ObjWriter, quadsRoundTripThroughTheReader) {
    const auto dir = scratchDir("obj_writer");
    // Two quads and a triangle: a 2 x 1 strip plus a roof.
    const std::vector<glm::dvec3> p{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, 2, 0}};
    const std::vector<std::uint32_t> sizes{4, 4, 3}, idx{0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6};
    const std::vector<glm::vec4> colours(p.size(), glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
    ObjWriteOptions o;
    o.mmToUnit = 10.0;
    ASSERT_TRUE(writeObj(dir / "strip.obj", p, colours, sizes, idx, o).ok());
    const auto n = objFaceSizes(dir / "strip.obj");
    EXPECT_EQ(n[4], 2u);
    EXPECT_EQ(n[3], 1u);
    EXPECT_NE(readText(dir / "strip.obj").find("f 1 2 5 4\n"), std::string::npos);
    MeshReadOptions ro;
    ro.unitToMm = 0.1; // written in units of 0.1 mm
    auto scene = readObj(dir / "strip.obj", ro);
    ASSERT_TRUE(scene.ok()) << scene.message();
    auto m = pipeline::master::meshFromScene(*scene);
    ASSERT_TRUE(m.ok());
    EXPECT_EQ(m->faces.size(), 5u);
    EXPECT_NEAR(pipeline::master::surfaceArea(*m), 2.5, 1e-9);
    ASSERT_TRUE(m->hasColors());
    EXPECT_NEAR(m->colors[0].g, 0.25f, 1e-3f); // linear colour back through the sRGB encoding
}

TEST(ObjWriter, rejectsBadFacesAndWritesNothing) {
    const auto dir = scratchDir("obj_writer_bad");
    const std::vector<glm::dvec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    auto r = writeObj(dir / "bad.obj", p, {}, std::vector<std::uint32_t>{3}, std::vector<std::uint32_t>{0, 1, 7});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("bad.obj"), std::string::npos);
    EXPECT_NE(r.message().find("out of range"), std::string::npos);
    EXPECT_FALSE(writeObj(dir / "bad.obj", p, {}, std::vector<std::uint32_t>{2}, std::vector<std::uint32_t>{0, 1}).ok());
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.obj"));
}

} // namespace
} // namespace vitrine::test
