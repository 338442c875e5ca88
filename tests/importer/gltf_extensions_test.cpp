// glTF material extensions and KTX2 mip chains: writeGlb -> the Khronos glTF-Validator (no errors) ->
// readGltf gives back the same fields (units converted once each way) and the KTX2 levels; problems
// with a KTX2 file are warnings, never failures.
#include "vitrine/gltf_reader.h"
#include "vitrine/gltf_writer.h"
#include "vitrine/ktx2.h"
#include "vitrine/tangents.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

int validate(const fs::path& glb, std::string* log) {
    return test::runCommand("VITRINE_NODE_MODULES='" + (test::sourceDir() / "tests/node_modules").string() + "' node '" +
                                (test::sourceDir() / "tests/master/validate_gltf.js").string() + "' '" + glb.string() + "'",
                            log);
}

// A 40 x 30 mm wavy grid with normals, UVs and MikkTSpace tangents.
asset::Primitive grid() {
    asset::Primitive p;
    const int g = 8;
    for (int i = 0; i <= g; ++i)
        for (int j = 0; j <= g; ++j) {
            const float x = 40.0f * j / g, y = 30.0f * i / g, z = 2.0f * std::sin(x * 0.2f);
            p.positions.emplace_back(x, y, z);
            p.normals.push_back(glm::normalize(glm::vec3(-0.4f * std::cos(x * 0.2f), 0.0f, 1.0f)));
            p.uv0.emplace_back(float(j) / g, 1.0f - float(i) / g);
        }
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const std::uint32_t a = i * (g + 1) + j;
            p.indices.insert(p.indices.end(), {a, a + 1, a + g + 2, a, a + g + 2, a + g + 1});
        }
    generateTangentsSplitting(p);
    return p;
}

ImageData pattern(int w, int h, int channels, PixelType type, int seed) {
    ImageData im(w, h, channels, type);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c) im.set(x, y, c, float((x * 7 + y * 13 + c * 29 + seed * 5) % 64) / 63.0f);
    return im;
}

std::vector<ImageData> mipChain(const ImageData& base) {
    std::vector<ImageData> levels{base};
    while (levels.back().width > 1 || levels.back().height > 1) {
        const ImageData& s = levels.back();
        ImageData d(std::max(1, s.width / 2), std::max(1, s.height / 2), s.channels, s.type);
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x)
                for (int c = 0; c < d.channels; ++c)
                    d.set(x, y, c, s.get(std::min(2 * x, s.width - 1), std::min(2 * y, s.height - 1), c));
        levels.push_back(std::move(d));
    }
    return levels;
}

asset::TextureRef tex(int i) {
    asset::TextureRef t;
    t.texture = i;
    return t;
}

// Images: 0 diffuse RGBA8 (sRGB), 1 normal RGBA8, 2 height R16, 3 spec-gloss RGBA8, 4 transmission RGBA8.
asset::Scene extensionScene() {
    asset::Scene s;
    asset::Mesh mesh;
    auto p0 = grid();
    p0.material = 0;
    auto p1 = grid();
    p1.material = 1;
    mesh.primitives = {p0, p1};
    s.meshes.push_back(mesh);
    asset::Node n;
    n.mesh = 0;
    n.local[3] = glm::vec4(120.0f, -35.0f, 7.5f, 1.0f); // mm
    s.nodes.push_back(n);
    s.roots = {0};
    s.images = {pattern(16, 8, 4, PixelType::U8, 1), pattern(16, 8, 4, PixelType::U8, 2), pattern(16, 8, 1, PixelType::U16, 3),
                pattern(8, 8, 4, PixelType::U8, 4), pattern(8, 8, 4, PixelType::U8, 5)};
    asset::Sampler clamp;
    clamp.wrapS = asset::Wrap::ClampToEdge;
    clamp.minFilter = asset::Filter::Nearest;
    s.samplers = {clamp};
    for (int i = 0; i < 5; ++i) s.textures.push_back({i, i == 2 ? 0 : -1});

    asset::Material a;
    a.name = "marble";
    a.baseColorFactor = {0.9f, 0.85f, 0.8f, 1.0f};
    a.baseColorTexture = tex(0);
    a.baseColorTexture.transform.offset = {0.25f, 0.5f};
    a.baseColorTexture.transform.scale = {2.0f, 2.0f};
    a.metallicFactor = 0.0f;
    a.roughnessFactor = 0.35f;
    a.normalTexture = tex(1);
    a.normalTexture.scale = 0.8f;
    a.specularFactor = 0.6f;
    a.specularColorFactor = {0.9f, 0.95f, 1.0f};
    a.ior = 1.486f;
    a.heightTexture = tex(2);
    a.heightScaleMm = 0.8f;
    a.heightOffsetMm = -0.4f;
    a.diffuseTransmissionFactor = 0.35f;
    a.diffuseTransmissionColorFactor = {1.0f, 0.9f, 0.8f};
    a.diffuseTransmissionTexture = tex(4);
    a.thicknessFactor = 12.5f;   // mm
    a.attenuationDistanceMm = 4.0f;
    a.attenuationColor = {0.95f, 0.9f, 0.85f};
    a.thicknessTexture = tex(4);
    asset::Material b;
    b.name = "varnished wood";
    b.workflow = asset::Workflow::SpecularGlossiness;
    b.diffuseFactor = {0.6f, 0.4f, 0.2f, 1.0f};
    b.diffuseTexture = tex(0);
    b.specularFactorSG = {0.2f, 0.2f, 0.18f};
    b.glossinessFactor = 0.7f;
    b.specularGlossinessTexture = tex(3);
    s.materials = {a, b};
    return s;
}

void expectRef(const asset::TextureRef& a, const asset::TextureRef& b, const char* what) {
    EXPECT_EQ(a.texture, b.texture) << what;
    EXPECT_EQ(a.texCoord, b.texCoord) << what;
    EXPECT_NEAR(a.scale, b.scale, 1e-6f) << what;
    EXPECT_NEAR(glm::distance(a.transform.offset, b.transform.offset), 0.0f, 1e-6f) << what;
    EXPECT_NEAR(glm::distance(a.transform.scale, b.transform.scale), 0.0f, 1e-6f) << what;
    EXPECT_NEAR(a.transform.rotation, b.transform.rotation, 1e-6f) << what;
}
#define EXPECT_VEC_NEAR(a, b, tol) EXPECT_NEAR(glm::distance(a, b), 0.0f, tol) << #a

// The package layout (docs/architecture.md): OUT/derived/low.glb, OUT/textures/low_*.ktx2.
struct Package {
    fs::path out, glb;
    asset::Scene scene;
    std::vector<std::vector<ImageData>> chains;
};
Package writePackage(const std::string& name, const std::vector<std::string>& uris) {
    Package k;
    k.out = test::scratchDir(name);
    fs::create_directories(k.out / "derived");
    fs::create_directories(k.out / "textures");
    k.glb = k.out / "derived" / "low.glb";
    k.scene = extensionScene();
    k.chains = {mipChain(k.scene.images[0]), mipChain(k.scene.images[2])};
    EXPECT_TRUE(writeKtx2(k.out / "textures/low_diffuse.ktx2", k.chains[0], Ktx2Encoding::Srgb).ok());
    EXPECT_TRUE(writeKtx2(k.out / "textures/low_height.ktx2", k.chains[1], Ktx2Encoding::Linear).ok());
    GltfWriteOptions o;
    o.imageKtx2Uris = uris;
    auto w = writeGlb(k.glb, k.scene, o);
    EXPECT_TRUE(w.ok()) << w.message();
    return k;
}

bool hasWarning(const asset::Scene& s, const std::string& fragment) {
    for (const auto& w : s.warnings)
        if (w.find(fragment) != std::string::npos) return true;
    return false;
}

} // namespace

TEST(GltfExtensions, writtenMaterialsPassTheValidatorAndReadBackEqual) {
    const Package k = writePackage("gltf_ext_roundtrip", {"../textures/low_diffuse.ktx2", "", "../textures/low_height.ktx2"});
    std::string log;
    EXPECT_EQ(validate(k.glb, &log), 0) << log;
    std::printf("[validator] %s", log.c_str());

    auto r = readGltf(k.glb);
    ASSERT_TRUE(r.ok()) << r.message();
    const asset::Scene& s = *r;
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.materials.size(), 2u);
    const asset::Material &a = s.materials[0], &e = k.scene.materials[0];
    EXPECT_EQ(a.name, e.name);
    EXPECT_EQ(a.workflow, asset::Workflow::MetallicRoughness);
    EXPECT_VEC_NEAR(a.baseColorFactor, e.baseColorFactor, 1e-6f);
    EXPECT_NEAR(a.roughnessFactor, e.roughnessFactor, 1e-6f);
    expectRef(a.baseColorTexture, e.baseColorTexture, "baseColorTexture");
    expectRef(a.normalTexture, e.normalTexture, "normalTexture");
    EXPECT_NEAR(a.specularFactor, e.specularFactor, 1e-6f);
    EXPECT_VEC_NEAR(a.specularColorFactor, e.specularColorFactor, 1e-6f);
    EXPECT_NEAR(a.ior, e.ior, 1e-6f);
    expectRef(a.heightTexture, e.heightTexture, "heightTexture");
    EXPECT_NEAR(a.heightScaleMm, 0.8f, 1e-5f);   // written as 0.0008 m
    EXPECT_NEAR(a.heightOffsetMm, -0.4f, 1e-5f); // written as -0.0004 m
    EXPECT_NEAR(a.diffuseTransmissionFactor, e.diffuseTransmissionFactor, 1e-6f);
    EXPECT_VEC_NEAR(a.diffuseTransmissionColorFactor, e.diffuseTransmissionColorFactor, 1e-6f);
    expectRef(a.diffuseTransmissionTexture, e.diffuseTransmissionTexture, "diffuseTransmissionTexture");
    EXPECT_NEAR(a.thicknessFactor, 12.5f, 1e-4f); // mm, written as 0.0125 m
    EXPECT_NEAR(a.attenuationDistanceMm, 4.0f, 1e-5f);
    EXPECT_VEC_NEAR(a.attenuationColor, e.attenuationColor, 1e-6f);
    expectRef(a.thicknessTexture, e.thicknessTexture, "thicknessTexture");

    const asset::Material &b = s.materials[1], &f = k.scene.materials[1];
    EXPECT_EQ(b.workflow, asset::Workflow::SpecularGlossiness);
    EXPECT_VEC_NEAR(b.diffuseFactor, f.diffuseFactor, 1e-6f);
    EXPECT_VEC_NEAR(b.specularFactorSG, f.specularFactorSG, 1e-6f);
    EXPECT_NEAR(b.glossinessFactor, f.glossinessFactor, 1e-6f);
    expectRef(b.diffuseTexture, f.diffuseTexture, "diffuseTexture");
    expectRef(b.specularGlossinessTexture, f.specularGlossinessTexture, "specularGlossinessTexture");
    EXPECT_NEAR(b.roughnessFactor, 0.3f, 1e-6f); // the metal-rough fallback: r = 1 - g
    EXPECT_EQ(b.specularFactor, 1.0f);           // nothing written that was not set
    EXPECT_EQ(b.thicknessFactor, 0.0f);
    EXPECT_FALSE(b.heightTexture.valid());

    // Geometry and images: positions in mm again, tangents kept, the 16-bit height map still 16-bit.
    ASSERT_EQ(s.meshes.size(), 1u);
    const auto& p = s.meshes[0].primitives[0];
    const auto& q = k.scene.meshes[0].primitives[0];
    ASSERT_EQ(p.positions.size(), q.positions.size());
    float maxMm = 0, maxTangent = 0;
    for (size_t i = 0; i < p.positions.size(); ++i) {
        maxMm = std::max(maxMm, glm::distance(p.positions[i], q.positions[i]));
        maxTangent = std::max(maxTangent, glm::distance(p.tangents[i], q.tangents[i]));
    }
    EXPECT_LT(maxMm, 1e-4f);
    EXPECT_LT(maxTangent, 1e-6f);
    EXPECT_EQ(p.uv0, q.uv0);
    EXPECT_VEC_NEAR(glm::vec3(s.nodes[0].local[3]), glm::vec3(120.0f, -35.0f, 7.5f), 1e-4f);
    ASSERT_EQ(s.images.size(), 5u);
    EXPECT_EQ(s.images[2].type, PixelType::U16);
    EXPECT_EQ(s.images[2].channels, 1);
    EXPECT_EQ(s.images[2].bytes, k.scene.images[2].bytes);
    EXPECT_EQ(s.images[0].bytes, k.scene.images[0].bytes);
    ASSERT_EQ(s.samplers.size(), 1u);
    EXPECT_EQ(s.samplers[0].wrapS, asset::Wrap::ClampToEdge);
    EXPECT_EQ(s.samplers[0].minFilter, asset::Filter::Nearest);
    EXPECT_EQ(s.textures[2].sampler, 0);

    // KTX2 mip chains through the images' extras, one folder up.
    ASSERT_GE(s.imageLevels.size(), 3u);
    ASSERT_EQ(s.imageLevels[0].size(), k.chains[0].size());
    for (size_t i = 0; i < k.chains[0].size(); ++i) EXPECT_EQ(s.imageLevels[0][i].bytes, k.chains[0][i].bytes) << i;
    EXPECT_TRUE(s.imageLevels[1].empty());
    ASSERT_EQ(s.imageLevels[2].size(), k.chains[1].size());
    EXPECT_EQ(s.imageLevels[2].back().width, 1);
    EXPECT_EQ(s.imageLevels[2][1].bytes, k.chains[1][1].bytes);
}

TEST(GltfExtensions, ktx2ProblemsAreWarningsAndLevelZeroStillLoads) {
    Package k = writePackage("gltf_ext_ktx2_warnings",
                             {"../textures/missing.ktx2", "../../escape.ktx2", "../textures/low_bad.ktx2", "/etc/hosts",
                              "../textures/low_height.ktx2"});
    test::writeText(k.out / "textures/low_bad.ktx2", "not a KTX2 file at all");
    test::writeText(k.out.parent_path() / "escape.ktx2", "outside the package");
    std::string log;
    EXPECT_EQ(validate(k.glb, &log), 0) << log;
    auto r = readGltf(k.glb);
    ASSERT_TRUE(r.ok()) << r.message();
    const asset::Scene& s = *r;
    for (const auto& w : s.warnings) std::printf("[warning] %s\n", w.c_str());
    EXPECT_TRUE(hasWarning(s, "image 0: vitrine_ktx2 '../textures/missing.ktx2'"));
    EXPECT_TRUE(hasWarning(s, "image 1: vitrine_ktx2 '../../escape.ktx2' leaves the package"));
    EXPECT_TRUE(hasWarning(s, "image 2: vitrine_ktx2 '../textures/low_bad.ktx2'"));
    EXPECT_TRUE(hasWarning(s, "wrong identifier"));
    EXPECT_TRUE(hasWarning(s, "image 3: vitrine_ktx2 '/etc/hosts' is not a relative path"));
    // Image 4 is 8x8 but low_height.ktx2 is 16x8.
    EXPECT_TRUE(hasWarning(s, "image 4: vitrine_ktx2 '../textures/low_height.ktx2' is 16x8 but the image is 8x8"));
    EXPECT_EQ(s.warnings.size(), 5u);
    for (const auto& w : s.warnings) EXPECT_NE(w.find(k.glb.string()), std::string::npos) << "does not name the file: " << w;
    for (const auto& levels : s.imageLevels) EXPECT_TRUE(levels.empty());
    ASSERT_EQ(s.images.size(), 5u);
    EXPECT_EQ(s.images[0].bytes, k.scene.images[0].bytes);
}

TEST(GltfExtensions, malformedExtensionValuesAreErrors) {
    const fs::path dir = test::scratchDir("gltf_ext_bad");
    const std::string head = R"({"asset":{"version":"2.0"},"materials":[{"extensions":{)";
    auto expectError = [&](const std::string& name, const std::string& ext, const std::string& fragment) {
        const fs::path p = dir / (name + ".gltf");
        test::writeText(p, head + ext + "}}]}");
        auto r = readGltf(p);
        ASSERT_FALSE(r.ok()) << name;
        EXPECT_NE(r.message().find(p.string()), std::string::npos) << r.message();
        EXPECT_NE(r.message().find(fragment), std::string::npos) << r.message();
    };
    expectError("transmission", R"("KHR_materials_diffuse_transmission":{"diffuseTransmissionFactor":1.5})", "diffuseTransmissionFactor");
    expectError("thickness", R"("KHR_materials_volume":{"thicknessFactor":-1})", "thicknessFactor >= 0");
    expectError("attenuation", R"("KHR_materials_volume":{"attenuationDistance":0})", "attenuationDistance > 0");
    expectError("height_missing", R"("VITRINE_materials_height":{"scale":0.001})", "no heightTexture");
    expectError("height_texture", R"("VITRINE_materials_height":{"heightTexture":{"index":3}})", "texture 3 does not exist");
}

// asset.extras.vitrine_deviation (docs/gltf-extensions.md): the colour scale of a deviation map.
TEST(GltfExtensions, deviationRangeRoundTripsAndABadOneIsAWarning) {
    const fs::path dir = test::scratchDir("gltf_ext_deviation");
    asset::Primitive p;
    p.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
    p.colors = {glm::vec4(1), glm::vec4(1, 0, 0, 1), glm::vec4(0, 0, 1, 1)};
    p.indices = {0, 1, 2};
    asset::Scene scene = asset::sceneFromPrimitive(p, "map", "test");
    scene.deviationRangeMm = 0.25f;
    ASSERT_TRUE(writeGlb(dir / "map.glb", scene).ok());
    std::string log;
    EXPECT_EQ(validate(dir / "map.glb", &log), 0) << log;
    auto r = readGltf(dir / "map.glb");
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_TRUE(r->deviationRangeMm.has_value());
    EXPECT_FLOAT_EQ(*r->deviationRangeMm, 0.25f);
    EXPECT_TRUE(r->warnings.empty());
    scene.deviationRangeMm.reset(); // a plain model has none
    ASSERT_TRUE(writeGlb(dir / "plain.glb", scene).ok());
    auto plain = readGltf(dir / "plain.glb");
    ASSERT_TRUE(plain.ok());
    EXPECT_FALSE(plain->deviationRangeMm.has_value());
    test::writeText(dir / "bad.gltf", R"({"asset":{"version":"2.0","extras":{"vitrine_deviation":{"range_mm":-1}}}})");
    auto bad = readGltf(dir / "bad.gltf");
    ASSERT_TRUE(bad.ok()) << bad.message();
    EXPECT_FALSE(bad->deviationRangeMm.has_value());
    ASSERT_EQ(bad->warnings.size(), 1u);
    EXPECT_NE(bad->warnings[0].find("vitrine_deviation"), std::string::npos);
}

TEST(GltfExtensions, writerRejectsMissingExtensionTexturesAndWritesNothing) {
    const fs::path dir = test::scratchDir("gltf_ext_write_bad");
    asset::Scene s = extensionScene();
    s.materials[0].heightTexture.texture = 9;
    auto w = writeGlb(dir / "bad.glb", s);
    ASSERT_FALSE(w.ok());
    EXPECT_NE(w.message().find("missing texture"), std::string::npos) << w.message();
    EXPECT_NE(w.message().find((dir / "bad.glb").string()), std::string::npos) << w.message();
    EXPECT_FALSE(fs::exists(dir / "bad.glb"));
}

TEST(GltfExtensions, readerComputesMikkTSpaceForNormalMappedPrimitivesWithoutTangents) {
    // A grid whose UVs are mirrored at its middle column, written without TANGENT: the reader must give
    // every corner the MikkTSpace frame, splitting the shared mirror-line vertices.
    const fs::path dir = test::scratchDir("gltf_ext_tangents");
    asset::Scene s = extensionScene();
    s.meshes[0].primitives.resize(1);
    auto& p = s.meshes[0].primitives[0];
    p.tangents.clear();
    for (auto& uv : p.uv0) uv.x = std::abs(2.0f * uv.x - 1.0f);
    const auto expected = computeTangentsPerCorner(p.positions, p.normals, p.uv0, p.indices);
    ASSERT_TRUE(writeGlb(dir / "mirrored.glb", s).ok());
    auto r = readGltf(dir / "mirrored.glb");
    ASSERT_TRUE(r.ok()) << r.message();
    const auto& q = r->meshes[0].primitives[0];
    ASSERT_EQ(q.tangents.size(), q.positions.size());
    ASSERT_EQ(q.indices.size(), p.indices.size());
    EXPECT_GT(q.positions.size(), p.positions.size()); // mirror-line vertices split
    double maxDeg = 0;
    size_t signs = 0;
    for (size_t c = 0; c < q.indices.size(); ++c) {
        const glm::vec4 t = q.tangents[q.indices[c]];
        const glm::dvec3 x = glm::normalize(glm::dvec3(t)), y = glm::normalize(glm::dvec3(expected[c]));
        maxDeg = std::max(maxDeg, std::acos(std::clamp(glm::dot(x, y), -1.0, 1.0)) * 180 / M_PI);
        signs += t.w != expected[c].w;
    }
    EXPECT_LT(maxDeg, 0.001); // the inputs went mm -> m -> mm and the normals were renormalised
    EXPECT_EQ(signs, 0u);
    // On the data as read, the split primitive carries exactly the per-corner frames.
    const auto exact = computeTangentsPerCorner(q.positions, q.normals, q.uv0, q.indices);
    size_t differ = 0;
    for (size_t c = 0; c < q.indices.size(); ++c) differ += q.tangents[q.indices[c]] != exact[c];
    EXPECT_EQ(differ, 0u);
    size_t mirrored = 0;
    for (const auto& t : expected) mirrored += t.w < 0;
    EXPECT_GT(mirrored, 0u);
    EXPECT_LT(mirrored, expected.size());
}
