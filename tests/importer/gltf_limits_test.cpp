// The glTF reader bounded by what it was given: tiny hostile files, written here, whose JSON claims
// gigabytes. Each read must fail with a message naming the file and the limit, and fail fast (nothing
// of the claimed size is allocated or touched).
#include "vitrine/gltf_reader.h"

#include "testsupport.h"

#include <gtest/gtest.h>


using namespace vitrine;
namespace fs = std::filesystem;

namespace {

using test::contains;
using test::secondsOf;

const char* kAsset = R"("asset":{"version":"2.0"})";

fs::path writeGltf(const fs::path& dir, const std::string& body) {
    const fs::path p = dir / "hostile.gltf";
    test::writeText(p, "{" + std::string(kAsset) + "," + body + "}");
    return p;
}

} // namespace

// gltf_accessor.cpp allocated count x components floats before looking at the data: an accessor without a
// bufferView (legal: zeros) claiming 2^28 VEC3 elements was 3 GiB from 200 bytes of JSON.
TEST(GltfLimits, accessorWithoutBufferViewIsCapped) {
    const fs::path dir = test::scratchDir("limits_gltf_zeros");
    const fs::path p = writeGltf(dir, R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
        "accessors":[{"componentType":5126,"count":268435456,"type":"VEC3"}])");
    Result<asset::Scene> r = asset::Scene{};
    const double s = secondsOf([&] { r = readGltf(p); });
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), p.string() + ": mesh 0 primitive 0 POSITION: accessor 0: has no bufferView (268435456 zero elements"))
        << r.message();
    EXPECT_TRUE(contains(r.message(), "may hold 1048576 elements in all")) << r.message();
    EXPECT_LT(s, 1.0);

    // Many small ones add up: 40 primitives of 32769 zeros each; the 32nd brings them to 1048608 > 2^20.
    std::string prims;
    for (int i = 0; i < 40; ++i) prims += std::string(i ? "," : "") + R"({"attributes":{"POSITION":0}})";
    const fs::path q = writeGltf(dir, R"("meshes":[{"primitives":[)" + prims + R"(]}],
        "accessors":[{"componentType":5126,"count":32769,"type":"VEC3"}])");
    auto many = readGltf(q);
    ASSERT_FALSE(many.ok());
    EXPECT_TRUE(contains(many.message(), "mesh 0 primitive 31 POSITION: accessor 0: has no bufferView (32769 zero elements")) << many.message();
}

// Sharing one accessor among many primitives is legal, and each primitive gets its own copy: 120
// primitives over one 1 MiB buffer would decode 120 MiB. The budget is 16 x the file's bytes plus 64 MiB.
TEST(GltfLimits, sharedAccessorsAreBoundedByTheFileSize) {
    const fs::path dir = test::scratchDir("limits_gltf_shared");
    const size_t vertices = 87381; // x 12 bytes = 1048572
    test::writeBytes(dir / "zeros.bin", std::vector<unsigned char>(vertices * 12, 0));
    auto gltf = [&](int primitives) {
        std::string prims;
        for (int i = 0; i < primitives; ++i) prims += std::string(i ? "," : "") + R"({"attributes":{"POSITION":0}})";
        return writeGltf(dir, R"("buffers":[{"uri":"zeros.bin","byteLength":)" + std::to_string(vertices * 12) + R"(}],
            "bufferViews":[{"buffer":0,"byteLength":)" + std::to_string(vertices * 12) + R"(}],
            "accessors":[{"bufferView":0,"componentType":5126,"count":)" + std::to_string(vertices) + R"(,"type":"VEC3"}],
            "meshes":[{"primitives":[)" + prims + "]}]");
    };
    GltfReadOptions noImages;
    noImages.loadImages = false;
    auto ok = readGltf(gltf(4), noImages);
    ASSERT_TRUE(ok.ok()) << ok.message();
    EXPECT_EQ(ok->meshes[0].primitives.size(), 4u);
    const fs::path p = gltf(120);
    Result<asset::Scene> r = asset::Scene{};
    const double s = secondsOf([&] { r = readGltf(p, noImages); });
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), p.string() + ": mesh 0 primitive ")) << r.message();
    EXPECT_TRUE(contains(r.message(), "over the limit of")) << r.message();
    EXPECT_TRUE(contains(r.message(), "(16 x the ")) << r.message();
    EXPECT_LT(s, 10.0);
}

// Every external read counts towards maxExternalBytes, however often one URI is referenced.
TEST(GltfLimits, externalReadsAreBoundedInAll) {
    const fs::path dir = test::scratchDir("limits_gltf_external");
    test::writeBytes(dir / "b.bin", std::vector<unsigned char>(1 << 20, 0));
    std::string buffers;
    for (int i = 0; i < 5; ++i) buffers += std::string(i ? "," : "") + R"({"uri":"b.bin","byteLength":1048576})";
    const fs::path p = writeGltf(dir, R"("buffers":[)" + buffers + "]");
    GltfReadOptions o;
    o.maxExternalBytes = 4 << 20;
    auto r = readGltf(p, o);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), p.string() + ": URI 'b.bin' would bring the external files read to 5242880 bytes, over the limit of 4194304"))
        << r.message();
    o.maxExternalBytes = 5 << 20;
    EXPECT_TRUE(readGltf(p, o).ok());
}

// gltf_reader.cpp cast extension numbers to int: texCoord 1e20 or light 1e30 was undefined behaviour.
TEST(GltfLimits, extensionIntegersAreChecked) {
    const fs::path dir = test::scratchDir("limits_gltf_ints");
    const fs::path tex = writeGltf(dir, R"("extensionsUsed":["KHR_materials_specular"],
        "materials":[{"extensions":{"KHR_materials_specular":{"specularTexture":{"index":0,"texCoord":1e20}}}}])");
    auto r = readGltf(tex);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), tex.string() + ": material 0 specularTexture: texture reference: 'texCoord': 1e+20 is not an integer in [0, 1]"))
        << r.message();
    const fs::path idx = writeGltf(dir, R"("materials":[{"extensions":{"KHR_materials_specular":{"specularTexture":{"index":2.5}}}}])");
    r = readGltf(idx);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), "'index': 2.5 is not an integer")) << r.message();
    const fs::path light = writeGltf(dir, R"("extensionsUsed":["KHR_lights_punctual"],
        "nodes":[{"extensions":{"KHR_lights_punctual":{"light":1e30}}}])");
    r = readGltf(light);
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), light.string() + ": node 0: KHR_lights_punctual: 'light': 1e+30 is not an integer")) << r.message();
}
