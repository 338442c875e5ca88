// A package's sizes (pipeline/package/package_size.h): every file and the total, the web download of a level
// (its glb and the KTX2 files it names), and a glb that names a missing KTX2.
#include "testsupport.h"

#include "vitrine/gltf_writer.h"
#include "vitrine/ktx2.h"
#include "vitrine/pipeline/package/package_size.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace vitrine {
namespace {

namespace fs = std::filesystem;
using pipeline::package::measurePackage;

// DIR/derived/low.glb: one textured triangle whose image names ../textures/low_diffuse.ktx2.
void writeLevel(const fs::path& dir) {
    fs::create_directories(dir / "derived");
    fs::create_directories(dir / "textures");
    asset::Primitive p;
    p.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
    p.uv0 = {{0, 0}, {1, 0}, {0, 1}};
    p.indices = {0, 1, 2};
    p.material = 0;
    asset::Scene scene = asset::sceneFromPrimitive(std::move(p), "low", "");
    ImageData image(4, 4, 4, PixelType::U8);
    scene.images.push_back(image);
    scene.textures.push_back({0, -1});
    asset::Material m;
    m.baseColorTexture.texture = 0;
    scene.materials.push_back(m);
    GltfWriteOptions o;
    o.imageKtx2Uris = {"../textures/low_diffuse.ktx2"};
    ASSERT_TRUE(writeGlb(dir / "derived/low.glb", scene, o).ok());
    ASSERT_TRUE(writeKtx2(dir / "textures/low_diffuse.ktx2", {image, ImageData(2, 2, 4, PixelType::U8), ImageData(1, 1, 4, PixelType::U8)},
                          Ktx2Encoding::Srgb)
                    .ok());
}

TEST(PackageSize, countsEveryFileAndTheWebDownloadOfALevel) {
    const fs::path dir = test::scratchDir("package_size");
    writeLevel(dir);
    test::writeText(dir / "master.ply", "twelve bytes");
    test::writeText(dir / "report.json", "{}");        // written after the measurement: not counted
    test::writeText(dir / ".vitrine-package", "x\n");  // the manifest: hidden, not counted
    auto s = measurePackage(dir, {"low", "mid"});       // no mid.glb: passed over
    ASSERT_TRUE(s.ok()) << s.message();
    const std::uint64_t glb = fs::file_size(dir / "derived/low.glb"), ktx = fs::file_size(dir / "textures/low_diffuse.ktx2");
    EXPECT_EQ(s->files.size(), 3u);
    EXPECT_EQ(s->files.at("master.ply"), 12u);
    EXPECT_EQ(s->totalBytes, glb + ktx + 12);
    ASSERT_EQ(s->web.size(), 1u);
    EXPECT_EQ(s->web[0].lod, "low");
    EXPECT_EQ(s->web[0].files.at("derived/low.glb"), glb);
    EXPECT_EQ(s->web[0].files.at("textures/low_diffuse.ktx2"), ktx);
    EXPECT_EQ(s->web[0].bytes, glb + ktx);
    const auto j = nlohmann::json::parse(pipeline::package::packageSizeJson(*s));
    EXPECT_EQ(j["total_bytes"].get<std::uint64_t>(), glb + ktx + 12);
    EXPECT_EQ(j["web"]["low"]["total_bytes"].get<std::uint64_t>(), glb + ktx);
    EXPECT_FALSE(j["files"].contains("report.json"));
}

TEST(PackageSize, aGlbNamingAMissingKtx2IsAnErrorNamingBoth) {
    const fs::path dir = test::scratchDir("package_size_missing");
    writeLevel(dir);
    fs::remove(dir / "textures/low_diffuse.ktx2");
    auto s = measurePackage(dir, {"low"});
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("low.glb"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("../textures/low_diffuse.ktx2"), std::string::npos) << s.message();
    test::writeText(dir / "derived/low.glb", "not a glb");
    auto t = measurePackage(dir, {"low"});
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.message().find("low.glb: not a binary glTF"), std::string::npos) << t.message();
}

} // namespace
} // namespace vitrine
