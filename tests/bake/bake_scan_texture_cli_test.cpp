// A textured scan through the command line (package/scan_colour.h): `vitrine process` and `vitrine bake`
// take the diffuse from the scan's texture by themselves, and the evidence's reference is the textured scan; a scan whose texture file is missing is an input
// error (exit 2, nothing written) naming the file; a --scan that is not the master's is refused.
#include "scan_texture_fixtures.h"
#include "testsupport.h"

#include "vitrine/pipeline/master/master.h"

#include <gtest/gtest.h>

using namespace vitrine;
using namespace vitrine::pipeline;
using namespace vitrine::test::scantex;
namespace fs = std::filesystem;

namespace {

// Shell-quoted path (appended, not "literal" + string: GCC 12's -Wrestrict misfires on that).
std::string q(const fs::path& p) {
    std::string s(1, '\'');
    return s.append(p.string()).append(1, '\'');
}
int vitrine(const std::string& args, std::string* out) { return test::runCommand(q(test::vitrineBinary()).append(" ").append(args), out); }

// A small textured sphere (radius 20 mm, 3,200 triangles) as an OBJ + MTL + PNG in dir.
void smallScan(const fs::path& dir, const std::string& texture, glm::vec3 offset = glm::vec3(0.0f), const std::string& stem = "scan") {
    asset::Primitive p = sphereBand(20, 40, 40, 0, 40, 0.0f);
    for (auto& x : p.positions) x += offset;
    writeObjScan(dir, p, texture, stem);
}

// Today's importer refuses an OBJ whose map_Kd (or a glTF whose image) cannot be read, naming the MTL line
// and the image; the master stage, `vitrine master` and `vitrine process` pass that on as an input error
// (exit 2), and no package is written. Kept so (docs/bake.md): a package baked in plaster grey because a
// texture was left behind when the scan was copied would look like a finished one.
TEST(BakeScanTextureCli, aMissingTextureFileIsAnInputErrorNamingIt) {
    const fs::path dir = test::scratchDir("scan_texture_missing");
    smallScan(dir, "albedo_missing.png");
    auto m = master::buildMaster(dir / "scan.obj", {});
    ASSERT_FALSE(m);
    EXPECT_TRUE(test::contains(m.message(), (dir / "albedo_missing.png").string())) << m.message();
    EXPECT_TRUE(test::contains(m.message(), "scan.mtl line 3: map_Kd")) << m.message();
    EXPECT_TRUE(test::contains(m.message(), "no such image file")) << m.message();
    std::string out;
    EXPECT_EQ(vitrine("process " + q(dir / "scan.obj") + " --out " + q(dir / "package") + " --picture-size 0", &out), 2) << out;
    EXPECT_TRUE(test::contains(out, "albedo_missing.png: no such image file")) << out;
    EXPECT_FALSE(fs::exists(dir / "package"));

    // glTF: an image URI that names no file.
    test::writeBytes(dir / "tri.bin", [] {
        std::vector<unsigned char> b;
        const float data[] = {0, 0, 0, 0.01f, 0, 0, 0, 0.01f, 0, /* uv */ 0, 0, 1, 0, 0, 1};
        const auto* p = reinterpret_cast<const unsigned char*>(data);
        b.assign(p, p + sizeof data);
        return b;
    }());
    test::writeText(dir / "tri.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
      "textures": [{"source": 0}], "images": [{"uri": "missing.png"}],
      "buffers": [{"uri": "tri.bin", "byteLength": 60}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [0.01, 0.01, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}]})");
    auto g = master::buildMaster(dir / "tri.gltf", {});
    ASSERT_FALSE(g);
    EXPECT_TRUE(test::contains(g.message(), "tri.gltf")) << g.message();
    EXPECT_TRUE(test::contains(g.message(), "missing.png")) << g.message();
}

TEST(BakeScanTextureCli, processAndBakeTakeTheDiffuseFromTheScansTexture) {
    const fs::path dir = test::scratchDir("scan_texture_cli");
    ASSERT_TRUE(writeImage(dir / "albedo.png", cellTexture(512, 256, 4, 7)));
    smallScan(dir, "albedo.png");
    const fs::path pkg = dir / "package";
    std::string out;
    // With pictures: the evidence compares the low-poly model with the textured scan, which its maps must
    // bring it closer to (the master's vertex colours, the reference of an untextured scan, cannot hold the
    // texture: against them the maps would count as making it worse, exit 1).
    const int code = vitrine("process " + q(dir / "scan.obj") + " --out " + q(pkg) + " --picture-size 192 --lod low:800 --size 128", &out);
    ASSERT_EQ(code, 0) << out;
    EXPECT_TRUE(test::contains(out, "evidence (low vs the textured scan)")) << out;
    const std::string report = test::readText(pkg / "report.json");
    EXPECT_TRUE(test::contains(report, "\"colour_source\": \"the scan's base colour texture")) << report.substr(0, 2000);
    EXPECT_TRUE(test::contains(report, "\"reference\": \"pictures/scan_textured.png\"")) << report;
    EXPECT_TRUE(test::contains(report, "\"maps_bring_closer\": true")) << report;
    EXPECT_TRUE(fs::is_regular_file(pkg / "pictures" / "scan_textured.png"));

    // `vitrine master` alone colours the master from the texture too.
    EXPECT_EQ(vitrine("master " + q(dir / "scan.obj") + " --out " + q(dir / "master_only"), &out), 0) << out;
    EXPECT_TRUE(test::contains(test::readText(dir / "master_only" / "report.json"), "\"colour_source\": \"the scan's base colour texture"));

    // The bake alone finds the scan through the package's report.json.
    const std::string bake = "bake " + q(pkg / "master.glb") + " " + q(pkg / "derived" / "low.glb") + " --out " + q(pkg) + " --size 128";
    EXPECT_EQ(vitrine(bake, &out), 0) << out;
    EXPECT_TRUE(test::contains(out, "vitrine bake: diffuse from " + (dir / "scan.obj").string())) << out;
    EXPECT_EQ(vitrine(bake + " --scan none", &out), 0) << out;
    EXPECT_FALSE(test::contains(out, "diffuse from")) << out;
    // A textured scan that is not the master's (moved 100 mm away) is refused.
    smallScan(dir, "albedo.png", glm::vec3(100, 0, 0), "other");
    EXPECT_EQ(vitrine(bake + " --scan " + q(dir / "other.obj"), &out), 2) << out;
    EXPECT_TRUE(test::contains(out, "other.obj: its surface is within")) << out;
    EXPECT_TRUE(test::contains(out, "it is not the scan this master was made from")) << out;
}

} // namespace
