// `vitrine process` end to end on a generated scan: a coloured sphere with fine bumps that the low-poly
// model cannot carry in its geometry, so that its maps must bring it measurably closer to the master.
#include "browser_check.h"
#include "meshes.h"
#include "testsupport.h"

#include "vitrine/gltf_reader.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/ply_writer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace vitrine {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

fs::path nodeModules() { return VITRINE_NODE_MODULES; }

// Shell-quoted path, and `vitrine ARGS`. (Strings are appended, not built with "literal" + string: GCC 12's
// -Wrestrict misfires on that.)
std::string q(const fs::path& p) {
    std::string s(1, '\'');
    return s.append(p.string()).append(1, '\'');
}
int vitrine(const std::string& args, std::string* out) { return test::runCommand(q(test::vitrineBinary()).append(" ").append(args), out); }
int node(const std::string& script, const std::string& args, std::string* out) {
    std::string cmd("VITRINE_NODE_MODULES=");
    cmd.append(q(nodeModules())).append(" node ").append(q(test::sourceDir() / script)).append(" ").append(args);
    return test::runCommand(cmd, out);
}

// An icosphere of radius 40 mm, subdivided `levels` times, displaced by 0.6 mm bumps (a product of
// sines, about 6 mm wavelength) and painted with colour bands: the detail the maps have to carry.
asset::Primitive bumpyColouredSphere(int levels) {
    const pipeline::master::TriMesh sphere = test::icosphereMesh(1.0, levels);
    asset::Primitive p;
    std::vector<glm::vec3> v;
    for (const auto& q : sphere.positions) v.push_back(glm::vec3(q));
    std::vector<std::uint32_t> f;
    for (const auto& t : sphere.faces) f.insert(f.end(), t.begin(), t.end());
    for (const glm::vec3& q : v) {
        const glm::vec3 n = glm::normalize(q);
        const float bump = 0.6f * std::sin(60.0f * n.x) * std::sin(60.0f * n.y) * std::sin(60.0f * n.z + 0.5f);
        p.positions.push_back(n * (40.0f + bump));
        const float band = 0.5f + 0.5f * std::sin(9.0f * n.y);
        p.colors.push_back(glm::vec4(0.05f + 0.7f * band, 0.2f, 0.75f - 0.6f * band, 1.0f));
    }
    p.indices = f;
    return p;
}

json readJson(const fs::path& path) { return json::parse(test::readText(path)); }

// One `vitrine process` run, checked from several sides. ctest runs every TEST in its own process, so the
// checks share one TEST (the run takes about a minute) and are the functions below.
struct ProcessRun {
    fs::path dir;
    int exitCode = -1;
    std::string log;
};

void writesTheWholePackage(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    const fs::path pkg = run.dir / "pkg";
    for (const char* f : {"master.glb", "master.ply", "report.json", "report.html", "derived/mid.glb", "derived/low.glb",
                          "derived/low_deviation.glb", "derived/quad.glb", "derived/quad.obj", "derived/quad_deviation.glb",
                          "master_deviation.glb", "pictures/master.png", "pictures/master_deviation.png", "pictures/low_nomaps.png",
                          "pictures/low_maps.png", "pictures/quad_maps.png"})
        EXPECT_TRUE(fs::is_regular_file(pkg / f)) << f;
    for (const char* lod : {"mid", "low", "quad"})
        for (const char* ext : {".png", ".ktx2"}) {
            for (const char* map : {"diffuse", "normal", "height", "orm"})
                EXPECT_TRUE(fs::is_regular_file(pkg / "textures" / (std::string(lod) + "_" + map + ext))) << lod << map << ext;
            // Gloss and occlusion live only in the ORM map, which the material names for both (glTF 2.0 §3.9.2-3).
            for (const char* map : {"gloss", "occlusion"})
                EXPECT_FALSE(fs::exists(pkg / "textures" / (std::string(lod) + "_" + map + ext))) << lod << map << ext;
        }
    // No staging folder is left beside the package.
    for (const auto& e : fs::directory_iterator(run.dir)) EXPECT_EQ(e.path().filename().string().find(".pkg.partial"), std::string::npos);
}

void reportsAtlasBakeAndEvidence(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    const json r = readJson(run.dir / "pkg/report.json");
    // The top level describes the whole run (issue 17), and no figure names the staging folder.
    EXPECT_EQ(r["stage"], "process");
    EXPECT_GE(r["seconds"].get<double>(), r["master"]["seconds"].get<double>());
    EXPECT_NEAR(r["seconds"].get<double>(), r["process"]["seconds"].get<double>(), 1e-3);
    EXPECT_EQ(r["derived"]["master"]["path"], "master.glb");
    EXPECT_EQ(r.dump().find(".partial-"), std::string::npos) << r.dump(1);
    ASSERT_TRUE(r.contains("bake") && r["bake"]["lods"].size() == 3) << r.dump(1);
    for (const json& l : r["bake"]["lods"]) {
        const int size = l["atlas"]["texture_size"];
        EXPECT_EQ(size & (size - 1), 0) << size;
        EXPECT_GE(size, 256);
        EXPECT_GT(l["atlas"]["fill_rate"].get<double>(), 0.5);
        EXPECT_LE(l["bake"]["misses"].get<double>(), 0.001 * l["bake"]["samples"].get<double>());
        // The bumps are 0.6 mm: the height map must span them (the low-poly sits inside and outside).
        EXPECT_GT(l["bake"]["max_abs_height_mm"].get<double>(), 0.3);
    }
    // The evidence: the low-poly model with maps is closer to the master than without, by a margin.
    const json& c = r["evidence"]["comparisons"];
    ASSERT_EQ(c.size(), 2u);
    const double psnrWithout = c[0]["psnr_db"], psnrWith = c[1]["psnr_db"];
    const double deWithout = c[0]["mean_delta_e00"], deWith = c[1]["mean_delta_e00"];
    EXPECT_GT(psnrWith, psnrWithout + 1.0) << run.log;
    EXPECT_LT(deWith, 0.8 * deWithout) << run.log;
    EXPECT_TRUE(r["evidence"]["maps_bring_closer"].get<bool>());
    EXPECT_EQ(r["evidence"]["lod"], "low"); // the lightest level, not the last one
    // The master's own map: the scan coloured at the scale of the remesh's bound.
    EXPECT_EQ(r["master_deviation"]["file"], "master_deviation.glb");
    EXPECT_NEAR(r["master_deviation"]["range_mm"].get<double>(), r["distance"]["bound_mm"].get<double>(), 1e-8);
    auto map = readScene(run.dir / "pkg/master_deviation.glb");
    ASSERT_TRUE(map.ok()) << map.message();
    ASSERT_TRUE(map->deviationRangeMm.has_value());
    EXPECT_NEAR(*map->deviationRangeMm, r["distance"]["bound_mm"].get<double>(), 1e-6);
}

void writesAQuadDominantLevel(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    const json r = readJson(run.dir / "pkg/report.json");
    const json& lods = r["derived"]["lods"];
    ASSERT_EQ(lods.size(), 3u);
    EXPECT_EQ(lods[0]["method"], "decimate");
    EXPECT_EQ(lods[1]["method"], "decimate");
    const json& q = lods[2];
    EXPECT_EQ(q["name"], "quad");
    EXPECT_EQ(q["method"], "quad");
    EXPECT_EQ(q["obj_file"], "derived/quad.obj");
    EXPECT_NEAR(q["quad"]["faces"].get<double>(), 600.0, 120.0);
    EXPECT_GE(q["quad"]["quad_fraction"].get<double>(), 0.8); // measured 85.4 % (600 faces on a bumpy sphere)
    EXPECT_LT(q["deviation"]["hausdorff_percent_of_diagonal"].get<double>(), 1.0);
    // The OBJ keeps the quads: as many "f" lines with 4 indices as the report counts.
    std::ifstream obj(run.dir / "pkg/derived/quad.obj");
    size_t quads = 0;
    for (std::string line; std::getline(obj, line);)
        if (line.rfind("f ", 0) == 0) {
            std::istringstream fields(line.substr(2));
            size_t n = 0;
            for (std::string v; fields >> v;) ++n;
            quads += n == 4;
        }
    EXPECT_EQ(quads, q["quad"]["quads"].get<size_t>());
}

void texturedModelsPassTheKhronosValidatorAndKtx2FilesOpenInKtxParse(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    const fs::path pkg = run.dir / "pkg";
    for (const char* glb : {"derived/mid.glb", "derived/low.glb", "derived/quad.glb", "derived/low_deviation.glb", "master.glb", "master_deviation.glb"}) {
        std::string out;
        EXPECT_EQ(node("tests/master/validate_gltf.js", q(pkg / glb), &out), 0)
            << glb << "\n" << out;
        EXPECT_NE(out.find("errors 0"), std::string::npos) << out;
    }
    std::string files;
    for (const char* map : {"diffuse", "normal", "height", "orm"})
        files.append(" ").append(q(pkg / "textures" / (std::string("low_") + map + ".ktx2")));
    std::string out;
    ASSERT_EQ(node("tests/process/check_ktx2.js", files, &out), 0)
        << out;
    // vkFormat (Vulkan 1.3 §"VkFormat"): 43 R8G8B8A8_SRGB (diffuse only), 37 R8G8B8A8_UNORM, 70 R16_UNORM.
    const json r = readJson(pkg / "report.json");
    const int size = r["bake"]["lods"][1]["atlas"]["texture_size"];
    const int levels = int(std::log2(size)) + 1;
    std::istringstream lines(out);
    std::map<std::string, std::vector<long>> seen;
    std::string name;
    long fmt, w, h, n, bytes, scheme;
    while (lines >> name >> fmt >> w >> h >> n >> bytes >> scheme) seen[name] = {fmt, w, h, n, bytes, scheme};
    const std::map<std::string, long> formats{{"low_diffuse.ktx2", 43}, {"low_normal.ktx2", 37}, {"low_height.ktx2", 70},
                                              {"low_orm.ktx2", 37}};
    for (const auto& [file, vk] : formats) {
        ASSERT_TRUE(seen.count(file)) << file << "\n" << out;
        EXPECT_EQ(seen[file][0], vk) << file;
        EXPECT_EQ(seen[file][1], size) << file;
        EXPECT_EQ(seen[file][3], levels) << file;
        EXPECT_EQ(seen[file][5], 2) << file << ": Zstandard supercompression (KTX 2.0 supercompressionScheme 2)";
    }
}

void texturedLowPolyReadsBackWithMapsTangentsAndMips(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    auto s = readScene(run.dir / "pkg/derived/low.glb");
    ASSERT_TRUE(s) << s.message();
    const auto& p = s->meshes.at(0).primitives.at(0);
    EXPECT_EQ(p.uv0.size(), p.positions.size());
    EXPECT_EQ(p.tangents.size(), p.positions.size());
    ASSERT_EQ(s->materials.size(), 1u);
    const auto& m = s->materials[0];
    EXPECT_TRUE(m.baseColorTexture.valid() && m.normalTexture.valid() && m.metallicRoughnessTexture.valid() && m.occlusionTexture.valid());
    EXPECT_TRUE(m.heightTexture.valid());
    EXPECT_GT(m.heightScaleMm, 0.0f);
    // The KTX2 chains named in the images' extras were found and read (level 0 first, down to 1x1).
    ASSERT_EQ(s->imageLevels.size(), s->images.size());
    for (size_t i = 0; i < s->images.size(); ++i) {
        ASSERT_FALSE(s->imageLevels[i].empty()) << "image " << i;
        EXPECT_EQ(s->imageLevels[i].front().width, s->images[i].width);
        EXPECT_EQ(s->imageLevels[i].back().width, 1);
    }
    for (const auto& w : s->warnings) ADD_FAILURE() << "warning: " << w;
}

void bakeRunsAloneOnThePackagesModels(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    const fs::path out = test::scratchDir("process_bake_alone");
    std::string text;
    // The textured low.glb as input: its seams and creases are welded again before the atlas is rebuilt.
    ASSERT_EQ(vitrine("bake " + q(run.dir / "pkg/master.glb") + " " + q(run.dir / "pkg/derived/low.glb") + " --out " + q(out) + " --size 256", &text), 0)
        << text;
    const json r = readJson(out / "report.json");
    ASSERT_EQ(r["bake"]["lods"].size(), 1u);
    EXPECT_EQ(r["bake"]["lods"][0]["atlas"]["texture_size"], 256);
    EXPECT_EQ(r["bake"]["lods"][0]["triangles"].get<int>() >= 600 * 9 / 10, true);
    EXPECT_TRUE(fs::is_regular_file(out / "derived/low.glb"));
    EXPECT_TRUE(fs::is_regular_file(out / "textures/low_normal.ktx2"));
    for (const char* bad : {"--size 300", "--size 0", "--normal-bits 12", "--max-distance 2", "--max-distance nan"})
        EXPECT_EQ(vitrine("bake " + q(run.dir / "pkg/master.glb") + " " + q(run.dir / "pkg/derived/low.glb") + " --out " + q(out) + " " + bad, &text), 2)
            << bad << text;
    EXPECT_EQ(vitrine("bake " + q(run.dir / "pkg/master.glb") + " --out " + q(out), &text), 2) << text;
    EXPECT_EQ(vitrine("bake " + q(run.dir / "missing.glb") + " " + q(run.dir / "pkg/derived/low.glb") + " --out " + q(out), &text), 2);
    EXPECT_NE(text.find("missing.glb"), std::string::npos) << text;
}

void reportHtmlShowsOnlyExistingPictures(const ProcessRun& run) {
    ASSERT_EQ(run.exitCode, 0) << run.log;
    const std::string html = test::readText(run.dir / "pkg/report.html");
    size_t images = 0;
    for (size_t at = html.find("<img src=\""); at != std::string::npos; at = html.find("<img src=\"", at + 1)) {
        const size_t b = at + 10, e = html.find('"', b);
        EXPECT_TRUE(fs::is_regular_file(run.dir / "pkg" / html.substr(b, e - b))) << html.substr(b, e - b);
        ++images;
    }
    EXPECT_GE(images, 12u);
    EXPECT_NE(html.find("Hausdorff"), std::string::npos);
    // The real page in a real browser (report_browser_test.cpp): every picture loads, nothing scrolls
    // sideways, at a desktop's and a phone's width.
    for (const auto& [w, h] : {std::pair{1280, 900}, std::pair{390, 844}}) {
        const test::PageCheck c = test::checkPageInChromium(run.dir / "pkg/report.html", w, h);
        ASSERT_TRUE(c.ran) << c.message;
        EXPECT_EQ(c.images, int(images)) << w << " px";
        EXPECT_EQ(c.brokenImages, 0) << w << " px: " << c.broken;
        EXPECT_EQ(c.overflowPx, 0) << w << " px";
    }
}

TEST(Process, coloredBumpySphereEndToEnd) {
    ProcessRun run;
    run.dir = test::scratchDir("process");
    ASSERT_TRUE(writePly(run.dir / "scan.ply", bumpyColouredSphere(5)));
    run.exitCode = vitrine("process " + q(run.dir / "scan.ply") + " --out " + q(run.dir / "pkg") + " --lod mid:3000,low:600,quad:600 --picture-size 256", &run.log);
    ASSERT_EQ(run.exitCode, 0) << run.log;
    {
        SCOPED_TRACE("writesTheWholePackage");
        writesTheWholePackage(run);
    }
    {
        SCOPED_TRACE("reportsAtlasBakeAndEvidence");
        reportsAtlasBakeAndEvidence(run);
    }
    {
        SCOPED_TRACE("writesAQuadDominantLevel");
        writesAQuadDominantLevel(run);
    }
    {
        SCOPED_TRACE("texturedModelsPassTheKhronosValidatorAndKtx2FilesOpenInKtxParse");
        texturedModelsPassTheKhronosValidatorAndKtx2FilesOpenInKtxParse(run);
    }
    {
        SCOPED_TRACE("texturedLowPolyReadsBackWithMapsTangentsAndMips");
        texturedLowPolyReadsBackWithMapsTangentsAndMips(run);
    }
    {
        SCOPED_TRACE("bakeRunsAloneOnThePackagesModels");
        bakeRunsAloneOnThePackagesModels(run);
    }
    {
        SCOPED_TRACE("reportHtmlShowsOnlyExistingPictures");
        reportHtmlShowsOnlyExistingPictures(run);
    }
}

// The bunny sample (`scripts/sample.sh --bunny` processes assets/bunny/bunny.stl, the same file as npm
// stl-models' bunny.bin.stl) with the default options, without pictures (--picture-size 0: the pictures are
// not part of any download). report.json's `size` section adds up to the files on disk, every KTX2 is
// Zstandard-supercompressed, gloss and occlusion are stored only in the ORM maps, and the web download of
// the low and mid levels (the .glb plus the KTX2 files it names) stays within the budget of docs/report.md.
// Measured 7.63 MB (low) and 10.36 MB (mid), 22.87 and 25.87 MB before issue 17; the package without pictures
// 64.1 MB. Not the 3 MB: see docs/report.md, "`size`", for what that would take.
constexpr double kBunnyLowWebBudgetBytes = 8.0e6;
constexpr double kBunnyMidWebBudgetBytes = 11.0e6;
constexpr double kBunnyPackageBudgetBytes = 70.0e6;

TEST(Process, bunnyPackageSizeAndWebBudget) {
    const auto dir = test::scratchDir("process_bunny_size");
    const fs::path bunny = nodeModules() / "stl-models/objects/bunny.bin.stl";
    ASSERT_TRUE(test::requireFile(bunny, "stl-models"));
    std::string out;
    ASSERT_EQ(vitrine("process " + q(bunny) + " --units m --picture-size 0 --out " + q(dir / "pkg"), &out), 0) << out;
    const fs::path pkg = dir / "pkg";
    const json size = readJson(pkg / "report.json")["size"];
    ASSERT_TRUE(size.is_object()) << out;

    // Every file of the package but the report, each at its size on disk, and their total.
    std::uint64_t sum = 0;
    size_t onDisk = 0;
    for (const auto& e : fs::recursive_directory_iterator(pkg)) {
        const std::string rel = e.path().lexically_relative(pkg).generic_string();
        if (!e.is_regular_file() || rel == "report.json" || rel == "report.html" || rel[0] == '.') continue;
        ++onDisk;
        ASSERT_TRUE(size["files"].contains(rel)) << rel;
        EXPECT_EQ(size["files"][rel].get<std::uint64_t>(), e.file_size()) << rel;
        sum += e.file_size();
        if (e.path().extension() == ".ktx2") {
            const std::string text = test::readText(e.path());
            ASSERT_GE(text.size(), 48u) << rel;
            EXPECT_EQ(std::uint8_t(text[44]), 2) << rel << ": KTX 2.0 supercompressionScheme 2 (Zstandard)";
        }
        EXPECT_EQ(rel.find("_gloss."), std::string::npos) << rel << ": gloss is stored in the ORM map only";
        EXPECT_EQ(rel.find("_occlusion."), std::string::npos) << rel << ": occlusion is stored in the ORM map only";
    }
    EXPECT_EQ(size["files"].size(), onDisk);
    EXPECT_EQ(size["total_bytes"].get<std::uint64_t>(), sum);

    for (const auto& [lod, budget] : {std::pair{"low", kBunnyLowWebBudgetBytes}, std::pair{"mid", kBunnyMidWebBudgetBytes}}) {
        SCOPED_TRACE(lod);
        const json& web = size["web"][lod];
        ASSERT_TRUE(web.is_object()) << size.dump(1);
        // The glb and the four KTX2 chains it names: diffuse, normal, orm (occlusion and metallic-roughness), height.
        std::uint64_t webSum = 0;
        for (const auto& [file, bytes] : web["files"].items()) webSum += bytes.get<std::uint64_t>();
        EXPECT_EQ(web["files"].size(), 5u) << web.dump(1);
        for (const char* map : {"diffuse", "normal", "orm", "height"})
            EXPECT_TRUE(web["files"].contains(std::string("textures/") + lod + "_" + map + ".ktx2")) << map << web.dump(1);
        EXPECT_EQ(web["total_bytes"].get<std::uint64_t>(), webSum);
        std::printf("bunny %s web download: %.3f MB (budget %.1f MB)\n", lod, double(webSum) / 1e6, budget / 1e6);
        EXPECT_LE(double(webSum), budget);
    }
    std::printf("bunny package: %zu files, %.3f MB (budget %.1f MB)\n", onDisk, double(sum) / 1e6, kBunnyPackageBudgetBytes / 1e6);
    EXPECT_LE(double(sum), kBunnyPackageBudgetBytes);
}

// A man-made part, the gear wheel of the npm stl-models package (mm): geometric charts, and a low-poly model
// that keeps the flat faces and creases (normals split at the feature angle), so its maps have little to add;
// they must not make it worse, and its deviation and bake figures stay within bounds.
TEST(ProcessGearwheel, geometricChartsAndMapsThatDoNotHurt) {
    const auto dir = test::scratchDir("process_gear");
    std::string out;
    ASSERT_TRUE(test::requireFile(nodeModules() / "stl-models/objects/gearwheel.bin.stl", "stl-models"));
    ASSERT_EQ(vitrine("process " + q(nodeModules() / "stl-models/objects/gearwheel.bin.stl") + " --out " + q(dir / "pkg") + " --picture-size 384",
                      &out),
              0)
        << out;
    const json r = readJson(dir / "pkg/report.json");
    for (const json& l : r["bake"]["lods"]) EXPECT_EQ(l["atlas"]["partition"], "geometric") << l["name"];
    const json& c = r["evidence"]["comparisons"];
    EXPECT_GT(c[0]["psnr_db"].get<double>(), 35.0) << out; // the creases kept: close without maps already
    EXPECT_GT(c[1]["psnr_db"].get<double>(), c[0]["psnr_db"].get<double>() - 1.0) << out;
    EXPECT_LT(c[1]["mean_delta_e00"].get<double>(), 0.5) << out;
    EXPECT_FALSE(r["evidence"]["maps_hurt"].get<bool>());
    EXPECT_LT(r["derived"]["lods"][1]["deviation"]["hausdorff_percent_of_diagonal"].get<double>(), 1.0);
}

TEST(ProcessErrors, badScanWritesNothingAndKeepsAnEarlierPackage) {
    const auto dir = test::scratchDir("process_bad");
    test::writeText(dir / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n");
    std::string out;
    const std::string broken = "process " + q(dir / "broken.ply") + " --out " + q(dir / "pkg");
    EXPECT_EQ(vitrine(broken, &out), 2) << out;
    EXPECT_NE(out.find("broken.ply"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "pkg"));
    // An earlier package survives a failed run untouched.
    fs::create_directories(dir / "pkg");
    test::writeText(dir / "pkg/report.json", "{\"earlier\": true}\n");
    EXPECT_EQ(vitrine(broken, &out), 2);
    EXPECT_EQ(readJson(dir / "pkg/report.json")["earlier"], true);
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
    // Wrong flags.
    for (const char* args : {"--out", "x.ply --out d --size 300", "x.ply --out d --picture-size 5", "x.ply --out d --lod mid:2"}) {
        EXPECT_EQ(vitrine(std::string("process ") + args, &out), 2) << args << out;
    }
}

} // namespace
} // namespace vitrine
