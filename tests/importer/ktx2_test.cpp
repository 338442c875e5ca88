// KTX2 writer and reader: round trips of every format, the independent npm `ktx-parse` reader on each
// file (tests/importer/ktx2_check.mjs), the layout rules of the spec, and malformed files.
#include "vitrine/ktx2.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

struct Format {
    int channels;
    PixelType type;
    Ktx2Encoding encoding;
    unsigned vkFormat;
    const char* name;
};
const Format kFormats[] = {
    {1, PixelType::U8, Ktx2Encoding::Linear, 9, "r8"},       {2, PixelType::U8, Ktx2Encoding::Linear, 16, "rg8"},
    {4, PixelType::U8, Ktx2Encoding::Linear, 37, "rgba8"},   {4, PixelType::U8, Ktx2Encoding::Srgb, 43, "rgba8_srgb"},
    {1, PixelType::U16, Ktx2Encoding::Linear, 70, "r16"},    {2, PixelType::U16, Ktx2Encoding::Linear, 77, "rg16"},
    {4, PixelType::U16, Ktx2Encoding::Linear, 91, "rgba16"},
};

// A full chain for a non-square, odd-sized image (37x20 -> ... -> 1x1: 6 levels), random samples.
std::vector<ImageData> chain(int channels, PixelType type, unsigned seed, int w0 = 37, int h0 = 20) {
    std::mt19937 rng(seed);
    std::vector<ImageData> levels;
    for (int i = 0;; ++i) {
        const int w = std::max(1, w0 >> i), h = std::max(1, h0 >> i);
        ImageData l(w, h, channels, type);
        for (auto& b : l.bytes) b = std::uint8_t(rng());
        levels.push_back(std::move(l));
        if (w == 1 && h == 1) break;
    }
    return levels;
}

std::uint32_t fnv1a(const std::vector<std::uint8_t>& b) {
    std::uint32_t h = 0x811c9dc5u;
    for (auto c : b) h = (h ^ c) * 0x01000193u;
    return h;
}

std::vector<unsigned char> readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
std::uint64_t le(const std::vector<unsigned char>& b, size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = v << 8 | b[at + i];
    return v;
}

void expectError(const fs::path& p, const std::string& fragment) {
    auto r = readKtx2(p);
    ASSERT_FALSE(r.ok()) << p << " read but should not have";
    EXPECT_NE(r.message().find(p.string()), std::string::npos) << "message does not name the file: " << r.message();
    EXPECT_NE(r.message().find(fragment), std::string::npos) << "message: " << r.message();
}

// A valid RGBA8 file to corrupt.
std::vector<unsigned char> validFile(const fs::path& dir) {
    EXPECT_TRUE(writeKtx2(dir / "valid.ktx2", chain(4, PixelType::U8, 7, 16, 8), Ktx2Encoding::Linear).ok());
    return readBytes(dir / "valid.ktx2");
}

} // namespace

TEST(Ktx2, everyFormatRoundTripsAndKtxParseReadsTheSameLevels) {
    const fs::path dir = test::scratchDir("ktx2_roundtrip");
    unsigned seed = 1;
    for (const Format& f : kFormats) {
        SCOPED_TRACE(f.name);
        const auto levels = chain(f.channels, f.type, seed++);
        const fs::path p = dir / (std::string(f.name) + ".ktx2");
        auto w = writeKtx2(p, levels, f.encoding);
        ASSERT_TRUE(w.ok()) << w.message();

        auto r = readKtx2(p);
        ASSERT_TRUE(r.ok()) << r.message();
        EXPECT_EQ(r->vkFormat, f.vkFormat);
        EXPECT_EQ(r->encoding, f.encoding);
        ASSERT_EQ(r->levels.size(), levels.size());
        for (size_t i = 0; i < levels.size(); ++i) {
            EXPECT_EQ(r->levels[i].width, levels[i].width);
            EXPECT_EQ(r->levels[i].height, levels[i].height);
            EXPECT_EQ(r->levels[i].channels, f.channels);
            EXPECT_EQ(r->levels[i].type, f.type);
            EXPECT_EQ(r->levels[i].bytes, levels[i].bytes) << "level " << i;
        }

        // The independent reader: header, DFD and every level's bytes.
        std::string log;
        ASSERT_EQ(test::runCommand("node '" + (test::sourceDir() / "tests/importer/ktx2_check.mjs").string() + "' '" +
                                       p.string() + "'",
                                   &log),
                  0)
            << log;
        std::ostringstream expected;
        const int typeSize = f.type == PixelType::U8 ? 1 : 2;
        expected << f.vkFormat << ' ' << typeSize << " 37 20 " << levels.size() << ' '
                 << (f.encoding == Ktx2Encoding::Srgb ? 2 : 1) << " 1 " << f.channels << " vitrine";
        for (const auto& l : levels) expected << ' ' << l.bytes.size() << ' ' << fnv1a(l.bytes);
        EXPECT_EQ(log.substr(0, log.find('\n')), expected.str());
    }
}

TEST(Ktx2, levelsAreStoredSmallestFirstAndAligned) {
    // §3.9/§3.12: the level index lists level 0 first; the data is stored smallest level first, each
    // level at a multiple of lcm(texel bytes, 4). RGB16A16 texels are 8 bytes, R8 texels 1 byte.
    const fs::path dir = test::scratchDir("ktx2_layout");
    for (const auto& [channels, type, align] : {std::tuple{4, PixelType::U16, 8u}, std::tuple{1, PixelType::U8, 4u}}) {
        const auto levels = chain(channels, type, 3);
        const fs::path p = dir / "layout.ktx2";
        ASSERT_TRUE(writeKtx2(p, levels, Ktx2Encoding::Linear).ok());
        const auto b = readBytes(p);
        ASSERT_GE(b.size(), 80 + 24 * levels.size());
        EXPECT_EQ(le(b, 12 + 28, 4), levels.size()); // levelCount
        std::uint64_t previous = 0;
        for (size_t i = 0; i < levels.size(); ++i) {
            const std::uint64_t offset = le(b, 80 + 24 * i, 8), length = le(b, 80 + 24 * i + 8, 8);
            EXPECT_EQ(offset % align, 0u) << "level " << i;
            EXPECT_EQ(length, levels[i].bytes.size());
            if (i) {
                EXPECT_LT(offset, previous) << "level " << i << " should be stored before level " << i - 1;
            }
            previous = offset;
        }
        EXPECT_EQ(le(b, 80, 8) + le(b, 88, 8), b.size()); // level 0 is last in the file
    }
}

TEST(Ktx2, writerRejectsWhatItCannotStoreAndWritesNothing) {
    const fs::path dir = test::scratchDir("ktx2_write_errors");
    const fs::path p = dir / "bad.ktx2";
    auto expectWriteError = [&](const std::vector<ImageData>& levels, Ktx2Encoding e, const std::string& fragment) {
        auto r = writeKtx2(p, levels, e);
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.message().find(p.string()), std::string::npos) << r.message();
        EXPECT_NE(r.message().find(fragment), std::string::npos) << r.message();
        EXPECT_FALSE(fs::exists(p));
    };
    expectWriteError({}, Ktx2Encoding::Linear, "no mip levels");
    expectWriteError({ImageData(4, 4, 4, PixelType::F32)}, Ktx2Encoding::Linear, "float");
    expectWriteError({ImageData(4, 4, 1, PixelType::U8)}, Ktx2Encoding::Srgb, "sRGB needs 4-channel 8-bit");
    expectWriteError({ImageData(4, 4, 3, PixelType::U8)}, Ktx2Encoding::Linear, "no supported format");
    expectWriteError({ImageData(4, 4, 4, PixelType::U16)}, Ktx2Encoding::Srgb, "sRGB needs");
    expectWriteError({ImageData(8, 8, 2, PixelType::U8), ImageData(3, 4, 2, PixelType::U8)}, Ktx2Encoding::Linear, "level 1");
    auto tooMany = chain(1, PixelType::U8, 1, 4, 4);
    tooMany.push_back(ImageData(1, 1, 1, PixelType::U8));
    expectWriteError(tooMany, Ktx2Encoding::Linear, "at most 3");
}

TEST(Ktx2, readerRejectsMalformedFilesNamingThem) {
    const fs::path dir = test::scratchDir("ktx2_malformed");
    const auto good = validFile(dir);
    ASSERT_TRUE(readKtx2(dir / "valid.ktx2").ok());
    auto variant = [&](const std::string& name, auto edit) {
        auto b = good;
        edit(b);
        test::writeBytes(dir / name, b);
        return dir / name;
    };
    auto set32 = [](std::vector<unsigned char>& b, size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) b[at + i] = std::uint8_t(v >> (8 * i));
    };
    expectError(variant("identifier.ktx2", [](auto& b) { b[5] = '1'; }), "wrong identifier");
    expectError(variant("ktx1.ktx2", [](auto& b) { b.resize(8); }), "wrong identifier");
    expectError(variant("header.ktx2", [](auto& b) { b.resize(50); }), "truncated header");
    expectError(variant("truncated.ktx2", [](auto& b) { b.resize(b.size() - 100); }), "outside the file");
    expectError(variant("zstd.ktx2", [&](auto& b) { set32(b, 12 + 32, 2); }), "supercompressed");
    expectError(variant("huge.ktx2", [&](auto& b) { set32(b, 12 + 8, 1u << 20); }), "out of range");
    expectError(variant("zero.ktx2", [&](auto& b) { set32(b, 12 + 12, 0); }), "out of range");
    expectError(variant("bc1.ktx2", [&](auto& b) { set32(b, 12, 131); }), "unsupported vkFormat 131");
    expectError(variant("cube.ktx2", [&](auto& b) { set32(b, 12 + 24, 6); }), "cube maps");
    expectError(variant("array.ktx2", [&](auto& b) { set32(b, 12 + 20, 4); }), "array");
    expectError(variant("levels.ktx2", [&](auto& b) { set32(b, 12 + 28, 9); }), "levelCount 9");
    expectError(variant("length.ktx2", [&](auto& b) { set32(b, 80 + 8, 12345); }), "expected 512");
    expectError(variant("offset.ktx2", [&](auto& b) { set32(b, 80 + 4, 0xFFFFFFFFu); }), "outside the file");
    expectError(dir / "missing.ktx2", "missing.ktx2");
}
