// glTF reader: real files from Debian's assimp-testmodels, and malformed files built here.
#include "vitrine/gltf_reader.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

const fs::path kModels = "/usr/share/assimp/models/glTF2";

// A file of Debian's assimp-testmodels, checked: a missing one fails the test, naming the package (a
// reader test of a broken file would otherwise pass on "no such file").
fs::path model(const std::string& name) {
    EXPECT_TRUE(test::requireFile(kModels / name, "assimp-testmodels"));
    return kModels / name;
}

std::string base64(const std::vector<unsigned char>& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = in[i] << 16 | in[i + 1] << 8 | in[i + 2];
        out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
    }
    if (i + 1 == in.size()) {
        const unsigned v = in[i] << 16;
        out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
        const unsigned v = in[i] << 16 | in[i + 1] << 8;
        out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
    }
    return out;
}

template <typename T> void append(std::vector<unsigned char>& b, const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    b.insert(b.end(), p, p + v.size() * sizeof(T));
}

// One triangle (positions in metres) with 16-bit indices, in a data-URI buffer. `patch` edits the JSON.
struct TriangleGltf {
    std::vector<float> positions{0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::vector<uint16_t> indices{0, 1, 2};
    std::string indexCount = "3";
    std::string positionCount = "3";
    std::string extra;          // appended inside the top-level object
    std::string meshExtra;      // appended inside the primitive
    std::string nodes = R"([{"mesh":0, "translation":[0.5, 0, 0]}])";
    std::string bufferUri;      // overrides the data URI

    std::string json() const {
        std::vector<unsigned char> bin;
        append(bin, positions);
        append(bin, indices);
        while (bin.size() % 4) bin.push_back(0);
        const size_t posBytes = positions.size() * 4;
        const std::string uri = bufferUri.empty() ? "data:application/octet-stream;base64," + base64(bin) : bufferUri;
        return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":)" + nodes +
               R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1)" + meshExtra +
               R"(}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":)" + positionCount +
               R"(,"type":"VEC3"},{"bufferView":1,"componentType":5123,"count":)" + indexCount +
               R"(,"type":"SCALAR"}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" + std::to_string(posBytes) +
               R"(},{"buffer":0,"byteOffset":)" + std::to_string(posBytes) + R"(,"byteLength":)" +
               std::to_string(indices.size() * 2) + R"(}],"buffers":[{"byteLength":)" + std::to_string(bin.size()) +
               R"(,"uri":")" + uri + "\"}]" + extra + "}";
    }
};

fs::path write(const std::string& name, const std::string& json) {
    const fs::path dir = test::scratchDir("gltf_" + name);
    const fs::path p = dir / (name + ".gltf");
    test::writeText(p, json);
    return p;
}

void expectError(const fs::path& p, const std::string& fragment) {
    auto r = readGltf(p);
    ASSERT_FALSE(r.ok()) << p << " loaded but should not have";
    EXPECT_NE(r.message().find(p.string()), std::string::npos) << "message does not name the file: " << r.message();
    EXPECT_NE(r.message().find(fragment), std::string::npos) << "message '" << r.message() << "' lacks '" << fragment << "'";
}

} // namespace

TEST(GltfReader, loadsTriangleAndConvertsMetresToMillimetres) {
    auto r = readGltf(write("ok", TriangleGltf{}.json()));
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_EQ(r->meshes.size(), 1u);
    const auto& p = r->meshes[0].primitives[0];
    ASSERT_EQ(p.positions.size(), 3u);
    EXPECT_FLOAT_EQ(p.positions[1].x, 1000.0f); // 1 m
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_FLOAT_EQ(r->nodes[0].local[3].x, 500.0f); // 0.5 m translation
    ASSERT_EQ(p.normals.size(), 3u); // computed: the triangle faces +Z
    EXPECT_NEAR(p.normals[0].z, 1.0f, 1e-6f);
    const auto b = asset::worldBounds(*r);
    EXPECT_FLOAT_EQ(b.max.x, 1500.0f);
}

TEST(GltfReader, rejectsIndexBeyondVertexCount) {
    TriangleGltf g;
    g.indices = {0, 1, 7};
    expectError(write("badindex", g.json()), "index 2 is 7");
}

TEST(GltfReader, rejectsAccessorRunningPastBufferView) {
    TriangleGltf g;
    g.positionCount = "4";
    expectError(write("overrun", g.json()), "do not fit in bufferView 0");
}

TEST(GltfReader, rejectsAttributeAccessorThatDoesNotExist) {
    TriangleGltf g;
    std::string json = g.json();
    json.replace(json.find(R"("POSITION":0)"), 12, R"("POSITION":0,"COLOR_0":9)");
    expectError(write("badcolor", json), "accessor 9 does not exist");
}

TEST(GltfReader, rejectsAbsurdAccessorCount) {
    TriangleGltf g;
    g.positionCount = "4000000000";
    expectError(write("absurd", g.json()), "over the limit");
}

TEST(GltfReader, rejectsUriOutsideAssetFolder) {
    const fs::path outside = test::scratchDir("gltf_outside_target") / "secret.bin";
    test::writeBytes(outside, std::vector<unsigned char>(48, 0));
    TriangleGltf g;
    g.bufferUri = "../gltf_outside_target/secret.bin";
    expectError(write("escape", g.json()), "leaves the asset's folder");
}

TEST(GltfReader, rejectsMissingBufferFile) {
    TriangleGltf g;
    g.bufferUri = "nothere.bin";
    auto p = write("missingbin", g.json());
    auto r = readGltf(p);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("nothere.bin"), std::string::npos) << r.message();
}

TEST(GltfReader, rejectsNaNPositions) {
    TriangleGltf g;
    g.positions[4] = std::nanf("");
    expectError(write("nan", g.json()), "NaN");
}

TEST(GltfReader, rejectsUnsupportedRequiredExtension) {
    TriangleGltf g;
    g.extra = R"(,"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"])";
    expectError(write("draco", g.json()), "KHR_draco_mesh_compression");
}

TEST(GltfReader, rejectsMissingMaterialAndMissingImage) {
    TriangleGltf g;
    g.meshExtra = R"(,"material":3)";
    expectError(write("nomaterial", g.json()), "material 3 does not exist");
    TriangleGltf h;
    h.extra = R"(,"images":[{"uri":"absent.png"}],"textures":[{"source":0}])";
    auto p = write("noimage", h.json());
    auto r = readGltf(p);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("absent.png"), std::string::npos) << r.message();
}

TEST(GltfReader, rejectsNodeCyclesAndTwoParents) {
    TriangleGltf g;
    g.nodes = R"([{"mesh":0,"children":[1]},{"children":[0]}])";
    auto r = readGltf(write("cycle", g.json()));
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(r.message().find("more than one parent") != std::string::npos || r.message().find("cycle") != std::string::npos)
        << r.message();
}

TEST(GltfReader, rejectsEmptyAndMalformedFiles) {
    const fs::path dir = test::scratchDir("gltf_junk");
    test::writeText(dir / "empty.gltf", "");
    expectError(dir / "empty.gltf", "empty");
    test::writeText(dir / "junk.gltf", "{ this is not json");
    expectError(dir / "junk.gltf", "not a valid glTF");
    test::writeText(dir / "trunc.glb", std::string("glTF\x02\0\0\0\xff\0\0\0", 12));
    auto r = readGltf(dir / "trunc.glb");
    EXPECT_FALSE(r.ok());
    expectError(dir / "nothing.gltf", "no such file");
}

TEST(GltfReader, rejectsAssimpMalformedSamples) {
    // Debian's assimp-testmodels ships glTF files that are broken on purpose.
    for (const char* f : {"IndexOutOfRange/IndexOutOfRange.gltf", "IndexOutOfRange/AllIndicesOutOfRange.gltf",
                          "MissingBin/BoxTextured.gltf", "RecursiveNodes/RecursiveNodes.gltf",
                          "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "IncorrectVertexArrays/Cube.gltf"}) {
        ASSERT_TRUE(test::requireFile(kModels / f, "assimp-testmodels"));
        auto r = readGltf(model(f));
        EXPECT_FALSE(r.ok()) << f << " loaded";
        if (r.ok()) continue;
        EXPECT_NE(r.message().find((kModels / f).string()), std::string::npos) << r.message();
        // Rejected for what is broken inside the file, not because it could not be found or opened.
        EXPECT_EQ(r.message().find("no such file"), std::string::npos) << r.message();
        EXPECT_EQ(r.message().find("cannot open"), std::string::npos) << r.message();
    }
}

TEST(GltfReader, loadsBoxTexturedWithItsImage) {
    for (const char* f : {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb",
                          "BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
        auto r = readGltf(model(f));
        ASSERT_TRUE(r.ok()) << f << ": " << r.message();
        ASSERT_EQ(r->images.size(), 1u) << f;
        EXPECT_EQ(r->images[0].width, 211) << f; // CesiumLogoFlat.png is 211 x 211
        ASSERT_EQ(r->materials.size(), 1u);
        EXPECT_TRUE(r->materials[0].baseColorTexture.valid());
        EXPECT_EQ(r->meshes[0].primitives[0].triangleCount(), 12u);
        // The box is 1 m across.
        EXPECT_NEAR(asset::worldBounds(*r).diagonal(), std::sqrt(3.0f) * 1000.0f, 1.0f) << f;
    }
}

TEST(GltfReader, readsSpecularGlossinessAndTextureTransform) {
    auto sg = readGltf(model("BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf"));
    ASSERT_TRUE(sg.ok()) << sg.message();
    EXPECT_EQ(sg->materials[0].workflow, asset::Workflow::SpecularGlossiness);
    EXPECT_TRUE(sg->materials[0].diffuseTexture.valid());

    auto tt = readGltf(model("textureTransform/TextureTransformTest.gltf"));
    ASSERT_TRUE(tt.ok()) << tt.message();
    int transformed = 0;
    for (const auto& m : tt->materials) transformed += !m.baseColorTexture.transform.isIdentity();
    EXPECT_GE(transformed, 5);
}

TEST(GltfReader, readsCamerasAndPunctualLights) {
    TriangleGltf g;
    g.nodes = R"([{"mesh":0},{"camera":0,"translation":[0,0,2]},{"extensions":{"KHR_lights_punctual":{"light":0}}}])";
    g.extra = R"(,"cameras":[{"type":"perspective","perspective":{"yfov":0.5,"znear":0.05,"zfar":10}}],)"
              R"("extensionsUsed":["KHR_lights_punctual","KHR_materials_specular"],)"
              R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"spot","intensity":120,"range":4,"spot":{"outerConeAngle":0.5}}]}},)"
              R"("materials":[{"extensions":{"KHR_materials_specular":{"specularFactor":0}}}])";
    g.meshExtra = R"(,"material":0)";
    std::string json = g.json();
    // the scene lists all three nodes
    json.replace(json.find(R"("nodes":[0]})"), 12, R"("nodes":[0,1,2]})");
    auto r = readGltf(write("camlight", json));
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_EQ(r->cameras.size(), 1u);
    EXPECT_FLOAT_EQ(r->cameras[0].znear, 50.0f);
    EXPECT_FLOAT_EQ(*r->cameras[0].zfar, 10000.0f);
    ASSERT_EQ(r->lights.size(), 1u);
    EXPECT_EQ(r->lights[0].type, asset::Light::Type::Spot);
    EXPECT_FLOAT_EQ(*r->lights[0].range, 4000.0f);
    EXPECT_EQ(r->nodes[2].light, 0);
    EXPECT_FLOAT_EQ(r->materials[0].specularFactor, 0.0f);
}
