// The `vitrine derive` and `vitrine compare` commands, run as a user would.
#include "vitrine/mesh_readers.h"
#include "vitrine/ply_writer.h"

#include "derive_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

namespace vitrine::test {
namespace {

std::filesystem::path writeSphere(const std::filesystem::path& dir, const std::string& name, double offset = 0) {
    TriMesh m = icosphereMesh(20.0, 4); // 5120 triangles
    for (auto& p : m.positions) p += glm::normalize(p) * offset;
    const auto path = dir / name;
    EXPECT_TRUE(writePly(path, pipeline::master::toPrimitive(m)).ok());
    return path;
}


std::string run(const std::string& args, int* rc) {
    std::string out;
    *rc = runCommand(vitrineBinary().string() + " " + args + " 2>&1", &out);
    return out;
}

TEST(DeriveCli, usesMasterRecommendationsAndMergesIntoReport) {
    const auto dir = scratchDir("derive_cli_merge");
    const auto master = writeSphere(dir, "master.ply");
    writeText(dir / "report.json", R"({"stage": "master", "units": "mm", "outputs": ["master.glb"],
        "master": {"faces": 5120, "classification": {"recommendations": {"mid_triangles": 2000, "low_triangles": 200}}}})");
    // A master package as `vitrine master` leaves it: its manifest owns both files, so derive may add to it.
    writeText(dir / ".vitrine-package", "vitrine-package 1 (vitrine test)\nmaster.ply\nreport.json\n");
    int rc = -1;
    const std::string out = run("derive " + master.string() + " --out " + dir.string() + " --samples 5000", &rc);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_NEAR(double(triangles(dir / "derived/mid.glb")), 2000.0, 20.0);
    EXPECT_NEAR(double(triangles(dir / "derived/low.glb")), 200.0, 2.0);
    // The deviation maps: subdivided 1-to-4 once, and again while under the master's 5,120 triangles.
    EXPECT_EQ(triangles(dir / "derived/mid_deviation.glb"), 4 * triangles(dir / "derived/mid.glb"));
    EXPECT_EQ(triangles(dir / "derived/low_deviation.glb"), 16 * triangles(dir / "derived/low.glb"));
    // Each map carries its colour scale, the report's range (asset.extras.vitrine_deviation).
    auto map = readScene(dir / "derived/low_deviation.glb");
    ASSERT_TRUE(map.ok());
    ASSERT_TRUE(map->deviationRangeMm.has_value());
    const auto derived = nlohmann::json::parse(readText(dir / "report.json"))["derived"];
    EXPECT_NEAR(*map->deviationRangeMm, derived["lods"][1]["deviation_colour_range_mm"].get<double>(), 1e-6);
    // One scale for every level: 2 sigma of the level that deviates most (the low one), so that the maps
    // compare by eye.
    const double sigmaMid = derived["lods"][0]["deviation"]["stddev_mm"], sigmaLow = derived["lods"][1]["deviation"]["stddev_mm"];
    EXPECT_GT(sigmaLow, sigmaMid);
    for (const auto& l : derived["lods"]) EXPECT_NEAR(l["deviation_colour_range_mm"].get<double>(), 2.0 * std::max(sigmaMid, sigmaLow), 1e-9);
    auto midMap = readScene(dir / "derived/mid_deviation.glb");
    ASSERT_TRUE(midMap.ok() && midMap->deviationRangeMm.has_value());
    EXPECT_NEAR(*midMap->deviationRangeMm, *map->deviationRangeMm, 1e-9);
    const std::string report = readText(dir / "report.json");
    EXPECT_NE(report.find("\"stage\": \"master\""), std::string::npos) << report; // the master's fields stay
    EXPECT_NE(report.find("\"derived\""), std::string::npos);
    EXPECT_NE(report.find("\"budget_source\": \"recommendation\""), std::string::npos);
    EXPECT_NE(report.find("\"hausdorff_mm\""), std::string::npos);
    EXPECT_NE(report.find("\"derived/low_deviation.glb\""), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir / "derived/report.json"));
}

TEST(DeriveCli, defaultsToTenAndOnePercentWithOwnReport) {
    const auto dir = scratchDir("derive_cli_default");
    const auto master = writeSphere(dir, "sphere.ply");
    int rc = -1;
    const std::string out = run("derive " + master.string() + " --out " + (dir / "out").string() + " --samples 5000", &rc);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_NEAR(double(triangles(dir / "out/derived/mid.glb")), 512.0, 5.0);
    EXPECT_NEAR(double(triangles(dir / "out/derived/low.glb")), 51.0, 1.0);
    EXPECT_NE(readText(dir / "out/derived/report.json").find("\"budget_source\": \"fraction\""), std::string::npos);
}

// (--method quad is implemented and tested in tests/quad/quad_cli_test.cpp.)
TEST(DeriveCli, rejectsBadMethodAndBadLods) {
    const auto dir = scratchDir("derive_cli_bad");
    const auto master = writeSphere(dir, "sphere.ply");
    int rc = -1;
    std::string out = run("derive " + master.string() + " --out " + (dir / "out").string() + " --method quads", &rc);
    EXPECT_EQ(rc, 2);
    EXPECT_NE(out.find("--method must be decimate or quad"), std::string::npos) << out;
    for (const char* lod : {"mid:abc", "top", "mid:2", "mid:100,mid:50"}) {
        out = run("derive " + master.string() + " --out " + (dir / "out").string() + " --lod " + lod, &rc);
        EXPECT_EQ(rc, 2) << lod << ": " << out;
    }
    out = run("derive " + (dir / "missing.ply").string() + " --out " + (dir / "out").string(), &rc);
    EXPECT_EQ(rc, 2);
    EXPECT_NE(out.find("missing.ply"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(DeriveCli, compareReportsOffsetAndWritesColourMap) {
    const auto dir = scratchDir("derive_cli_compare");
    const auto a = writeSphere(dir, "a.ply"), b = writeSphere(dir, "b.ply", -0.2);
    int rc = -1;
    const std::string out = run("compare " + a.string() + " " + b.string() + " --samples 5000 --report " + (dir / "c.json").string() +
                                    " --colormap " + (dir / "c.glb").string(),
                                &rc);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("hausdorff"), std::string::npos);
    const std::string json = readText(dir / "c.json");
    const auto at = json.find("\"mean_mm\": ");
    ASSERT_NE(at, std::string::npos) << json;
    EXPECT_NEAR(std::stod(json.substr(at + 11)), -0.2, 0.002); // inward offset: negative
    auto scene = readScene(dir / "c.glb");
    ASSERT_TRUE(scene.ok()) << scene.message();
    ASSERT_FALSE(scene->meshes.empty());
    const auto& colours = scene->meshes[0].primitives[0].colors;
    ASSERT_FALSE(colours.empty());
    EXPECT_LT(colours[0].r, 0.99f); // bluish: below the reference
    const std::string usage = run("compare " + a.string(), &rc);
    EXPECT_EQ(rc, 2) << usage;
}

} // namespace
} // namespace vitrine::test
