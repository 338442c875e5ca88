// Image readers bounded by what they were given: tiny hostile files, written here, whose headers
// claim gigabytes. Each read must fail with a message naming the file and the limit, and fail fast
// (well under a second: nothing of the claimed size is allocated or touched).
#include "vitrine/image.h"
#include "vitrine/ktx2.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

using test::contains;
using test::secondsOf;

// CRC-32 of PNG chunks (PNG specification §5.5, ISO 3309 polynomial 0xEDB88320), bit by bit.
std::uint32_t crc32(const std::vector<unsigned char>& b, size_t from) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (size_t i = from; i < b.size(); ++i) {
        c ^= b[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}
void put32be(std::vector<unsigned char>& b, std::uint32_t v) {
    for (int i = 3; i >= 0; --i) b.push_back(std::uint8_t(v >> (8 * i)));
}

// A PNG signature and IHDR chunk claiming width x height RGBA 16-bit, an empty IDAT and IEND (57 bytes).
std::vector<unsigned char> pngHeader(std::uint32_t width, std::uint32_t height) {
    std::vector<unsigned char> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    put32be(b, 13);
    const size_t type = b.size();
    b.insert(b.end(), {'I', 'H', 'D', 'R'});
    put32be(b, width);
    put32be(b, height);
    b.insert(b.end(), {16, 6, 0, 0, 0}); // bit depth 16, colour type 6 (RGBA), deflate, no filter, no interlace
    put32be(b, crc32(b, type));
    // An empty IDAT and IEND, so that the header parses completely (libpng reads up to the first IDAT).
    for (const char* name : {"IDAT", "IEND"}) {
        put32be(b, 0);
        const size_t at = b.size();
        b.insert(b.end(), name, name + 4);
        put32be(b, crc32(b, at));
    }
    return b;
}

// The pixel limit is process-wide (image.h); tests that lower it put it back.
struct PixelLimit {
    explicit PixelLimit(size_t pixels) { setMaxImagePixels(pixels); }
    ~PixelLimit() { setMaxImagePixels(kDefaultMaxImagePixels); }
};

} // namespace

// image.cpp accepted any header up to 32768^2 x 16 channels of float (68 GB); the default pixel limit is
// now 16384^2 = 268435456 pixels, checked on the header before the pixels are allocated.
TEST(ImageLimits, imageHeaderOverThePixelLimitIsRefusedBeforeDecoding) {
    const fs::path dir = test::scratchDir("limits_image");
    const fs::path ppm = dir / "huge.ppm";
    test::writeText(ppm, "P6\n32768 32768\n255\n"); // 1073741824 pixels claimed, no pixel data
    Result<ImageData> r = ImageData{};
    const double s = secondsOf([&] { r = readImage(ppm); });
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), ppm.string() + ": image size 32768x32768x3 is 1073741824 pixels, over the limit of 268.4 megapixels"))
        << r.message();
    EXPECT_LT(s, 1.0);

    // The same limit for images held in memory (glTF textures): a 57-byte PNG claiming 20000 x 20000.
    auto m = readImageFromMemory(pngHeader(20000, 20000), "scene.glb: image 0");
    ASSERT_FALSE(m.ok());
    EXPECT_TRUE(contains(m.message(), "scene.glb: image 0: image size 20000x20000x4 is 400000000 pixels, over the limit"))
        << m.message();
}

// The limit is one setting: lowered to 4000 pixels, a real 100 x 50 PNG (5000 pixels) is refused by
// readImage and accepted again once the default is back; 16384 x 16384 itself is within the default.
TEST(ImageLimits, pixelLimitIsOneSharedSetting) {
    const fs::path dir = test::scratchDir("limits_image_setting");
    ImageData img(100, 50, 3, PixelType::U8);
    ASSERT_TRUE(writeImage(dir / "small.png", img).ok());
    {
        PixelLimit limit(4000);
        auto r = readImage(dir / "small.png");
        ASSERT_FALSE(r.ok());
        EXPECT_TRUE(contains(r.message(), "small.png: image size 100x50x3 is 5000 pixels, over the limit of 0.004 megapixels"))
            << r.message();
    }
    auto r = readImage(dir / "small.png");
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->width, 100);
    EXPECT_TRUE(checkImageSize("t", 16384, 16384, 4, 4).ok());
    EXPECT_FALSE(checkImageSize("t", 16385, 16384, 4, 1).ok());
    // 16 float channels cost 64 bytes a pixel: refused above a quarter of the pixel limit.
    auto wide = checkImageSize("t.exr", 16384, 8192, 16, 4);
    ASSERT_FALSE(wide.ok());
    EXPECT_TRUE(contains(wide.message(), "t.exr: image size 16384x8192x16 decodes to 8589934592 bytes, over the limit of 4294967296"))
        << wide.message();
}

// KTX2 (ktx2.cpp): an 80-byte header claiming a 32768^2 RGBA8 level is refused by the pixel limit.
TEST(ImageLimits, ktx2HeaderOverThePixelLimitIsRefused) {
    const fs::path dir = test::scratchDir("limits_ktx2");
    std::vector<unsigned char> b = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
    auto put32 = [&](std::uint32_t v) {
        for (int i = 0; i < 4; ++i) b.push_back(std::uint8_t(v >> (8 * i)));
    };
    for (std::uint32_t v : {37u, 1u, 32768u, 32768u, 0u, 0u, 1u, 1u, 0u}) put32(v); // RGBA8, 32768^2, 1 level
    b.resize(b.size() + 32 + 24, 0);                                                   // index and level index
    test::writeBytes(dir / "huge.ktx2", b);
    auto r = readKtx2(dir / "huge.ktx2");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), "huge.ktx2: KTX2: image size 32768x32768x4 is 1073741824 pixels, over the limit")) << r.message();
}

