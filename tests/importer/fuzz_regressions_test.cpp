// Regressions from fuzzing the readers (fuzz/, docs/testing.md "Fuzzing"): each test rebuilds the
// (minimised) input a libFuzzer target found and asserts the clean error the reader now gives.
#include "vitrine/gltf_reader.h"
#include "vitrine/image.h"
#include "vitrine/mesh_readers.h"

#include "testsupport.h"

#include <gtest/gtest.h>

using namespace vitrine;
namespace fs = std::filesystem;

// fuzz_obj: an OBJ whose mtllib names a missing file was refused with "DIR/m.ltl: no such file", a message
// that named the material library but not the OBJ that asked for it (nor the line).
TEST(FuzzRegression, ObjMissingMaterialLibraryNamesTheObjAndLine) {
    const fs::path dir = test::scratchDir("fuzz_obj_missing_mtl");
    const fs::path obj = dir / "scan.obj";
    test::writeText(obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nmtllib m.ltl\nf 1 2 3\n");
    auto scene = readObj(obj);
    ASSERT_FALSE(scene.ok()) << "an OBJ whose material library is missing was accepted";
    const std::string& m = scene.message();
    EXPECT_EQ(m.rfind(obj.string() + " line 4: mtllib: ", 0), 0u) << m;
    EXPECT_NE(m.find("m.ltl"), std::string::npos) << m;
}

// fuzz_image and fuzz_gltf (its embedded images): a PNG cut short inside IDAT. OpenImageIO 2.4 leaks a
// 31-byte error string on it (tests/sanitizers/lsan.supp); the reader must still return an error that
// names the image, never a partly decoded one.
TEST(FuzzRegression, TruncatedPngIsACleanError) {
    const fs::path dir = test::scratchDir("fuzz_truncated_png");
    ImageData noise(64, 64, 3, PixelType::U8);
    std::uint32_t x = 12345;
    for (auto& b : noise.bytes) b = std::uint8_t((x = x * 1664525u + 1013904223u) >> 24); // incompressible
    ASSERT_TRUE(writeImage(dir / "noise.png", noise).ok());
    const std::string png = test::readText(dir / "noise.png");
    ASSERT_GT(png.size(), 4000u) << "the noise PNG is too small to cut inside its pixel data";
    std::vector<std::uint8_t> cut(png.begin(), png.begin() + std::ptrdiff_t(png.size() / 2));
    auto whole = readImageFromMemory(std::vector<std::uint8_t>(png.begin(), png.end()), "noise.png");
    ASSERT_TRUE(whole.ok()) << whole.message();
    EXPECT_EQ(whole->bytes, noise.bytes);
    auto image = readImageFromMemory(cut, "half.png");
    ASSERT_FALSE(image.ok()) << "half a PNG decoded as a " << image->width << "x" << image->height << " image";
    EXPECT_EQ(image.message().rfind("half.png: ", 0), 0u) << image.message();
}

// fuzz_gltf: an image whose bufferView runs past the end of its buffer. tinygltf 2.7 hands the image
// callback &buffer[byteOffset] and byteLength unchecked, and the reader copied byteLength bytes: a heap
// over-read (ASan: heap-buffer-overflow in captureImage). It is now an error naming the view and buffer.
TEST(FuzzRegression, GltfImageBufferViewPastItsBufferIsAnError) {
    const fs::path dir = test::scratchDir("fuzz_gltf_image_view");
    const fs::path file = dir / "image_view.gltf";
    test::writeText(file, R"({"asset": {"version": "2.0"},
        "buffers": [{"byteLength": 8, "uri": "data:application/octet-stream;base64,AAAAAAAAAAA="}],
        "bufferViews": [{"buffer": 0, "byteOffset": 4, "byteLength": 1121}],
        "images": [{"bufferView": 0, "mimeType": "image/png"}]})");
    auto scene = readGltf(file);
    ASSERT_FALSE(scene.ok()) << "an image view 1117 bytes past its 8-byte buffer was accepted";
    EXPECT_EQ(scene.message(), file.string() + ": image 0: bufferView 0 (bytes 4+1121) lies outside buffer 0 (8 bytes)");
    // The same view inside the buffer reaches the image decoder, which refuses the zeros as no image.
    test::writeText(file, R"({"asset": {"version": "2.0"},
        "buffers": [{"byteLength": 8, "uri": "data:application/octet-stream;base64,AAAAAAAAAAA="}],
        "bufferViews": [{"buffer": 0, "byteOffset": 4, "byteLength": 4}],
        "images": [{"bufferView": 0, "mimeType": "image/png"}]})");
    auto inside = readGltf(file);
    ASSERT_FALSE(inside.ok());
    EXPECT_EQ(inside.message().find("lies outside"), std::string::npos) << inside.message();
    EXPECT_EQ(inside.message().rfind(file.string() + ": image 0: ", 0), 0u) << inside.message();
}
