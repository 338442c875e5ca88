// KTX2 writer and reader: round trips of every format, raw and Zstandard-supercompressed, the independent npm
// `ktx-parse` reader on each file (tests/importer/ktx2_check.mjs) and the `zstd` command on each Zstandard level,
// the layout rules of the spec, the size of a flat map, and malformed files.
#include "vitrine/ktx2.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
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

std::vector<unsigned char> readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
std::uint64_t le(const std::vector<unsigned char>& b, size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = v << 8 | b[at + i];
    return v;
}

// Writes `good` edited by `edit` as dir/name, for a malformed-file case.
template <typename Edit> fs::path variantOf(const std::vector<unsigned char>& good, const fs::path& dir, const std::string& name, Edit edit) {
    auto b = good;
    edit(b);
    test::writeBytes(dir / name, b);
    return dir / name;
}
void setLe(std::vector<unsigned char>& b, size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b[at + i] = std::uint8_t(v >> (8 * i));
}

void expectError(const fs::path& p, const std::string& fragment) {
    auto r = readKtx2(p);
    ASSERT_FALSE(r.ok()) << p << " read but should not have";
    EXPECT_NE(r.message().find(p.string()), std::string::npos) << "message does not name the file: " << r.message();
    EXPECT_NE(r.message().find(fragment), std::string::npos) << "message: " << r.message();
}

// A valid RGBA8 file to corrupt, raw (its level sizes are then known: level 0 is 512 bytes).
std::vector<unsigned char> validFile(const fs::path& dir) {
    EXPECT_TRUE(writeKtx2(dir / "valid.ktx2", chain(4, PixelType::U8, 7, 16, 8), Ktx2Encoding::Linear,
                          {.supercompression = Ktx2Supercompression::None})
                    .ok());
    return readBytes(dir / "valid.ktx2");
}

} // namespace

TEST(Ktx2, everyFormatRoundTripsRawAndZstdAndKtxParseFindsTheSameLevels) {
    const fs::path dir = test::scratchDir("ktx2_roundtrip");
    unsigned seed = 1;
    for (const Ktx2Supercompression scheme : {Ktx2Supercompression::None, Ktx2Supercompression::Zstd})
        for (const Format& f : kFormats) {
            const bool zstd = scheme == Ktx2Supercompression::Zstd;
            SCOPED_TRACE(std::string(f.name) + (zstd ? " zstd" : " raw"));
            const auto levels = chain(f.channels, f.type, seed++);
            const fs::path p = dir / (std::string(f.name) + (zstd ? "_zstd" : "") + ".ktx2");
            auto w = writeKtx2(p, levels, f.encoding, {.supercompression = scheme});
            ASSERT_TRUE(w.ok()) << w.message();

            auto r = readKtx2(p);
            ASSERT_TRUE(r.ok()) << r.message();
            EXPECT_EQ(r->vkFormat, f.vkFormat);
            EXPECT_EQ(r->encoding, f.encoding);
            EXPECT_EQ(r->supercompression, scheme);
            ASSERT_EQ(r->levels.size(), levels.size());
            for (size_t i = 0; i < levels.size(); ++i) {
                EXPECT_EQ(r->levels[i].width, levels[i].width);
                EXPECT_EQ(r->levels[i].height, levels[i].height);
                EXPECT_EQ(r->levels[i].channels, f.channels);
                EXPECT_EQ(r->levels[i].type, f.type);
                EXPECT_EQ(r->levels[i].bytes, levels[i].bytes) << "level " << i;
            }

            // The independent reader: header, DFD, the scheme, every level's lengths; the stored bytes it found
            // are dumped, and the zstd command (the reference decoder) inflates them to the original levels.
            const fs::path dump = dir / (p.stem().string() + "_levels");
            fs::remove_all(dump);
            fs::create_directories(dump);
            std::string log;
            ASSERT_EQ(test::runCommand("node '" + (test::sourceDir() / "tests/importer/ktx2_check.mjs").string() + "' '" +
                                           p.string() + "' '" + dump.string() + "'",
                                       &log),
                      0)
                << log;
            std::istringstream line(log.substr(0, log.find('\n')));
            std::vector<std::string> got{std::istream_iterator<std::string>(line), {}};
            const std::string typeSize = f.type == PixelType::U8 ? "1" : "2";
            const std::vector<std::string> header{std::to_string(f.vkFormat), typeSize, "37", "20", std::to_string(levels.size()),
                                                  f.encoding == Ktx2Encoding::Srgb ? "2" : "1", "1", std::to_string(f.channels), "vitrine",
                                                  zstd ? "2" : "0"};
            ASSERT_EQ(got.size(), header.size() + 2 * levels.size()) << log;
            EXPECT_EQ(std::vector<std::string>(got.begin(), got.begin() + long(header.size())), header) << log;
            for (size_t i = 0; i < levels.size(); ++i) {
                const fs::path stored = dump / ("level_" + std::to_string(i) + ".bin");
                EXPECT_EQ(got[header.size() + 2 * i + 1], std::to_string(levels[i].bytes.size())) << "uncompressedByteLength, level " << i;
                EXPECT_EQ(got[header.size() + 2 * i], std::to_string(fs::file_size(stored))) << "byteLength, level " << i;
                fs::path raw = stored;
                if (zstd) {
                    raw = dump / ("level_" + std::to_string(i) + ".raw");
                    ASSERT_EQ(test::runCommand("zstd -q -d -f '" + stored.string() + "' -o '" + raw.string() + "'", &log), 0) << log;
                }
                const auto bytes = readBytes(raw);
                EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), levels[i].bytes) << "level " << i;
            }
        }
}

TEST(Ktx2, levelsAreStoredSmallestFirstAndAligned) {
    // §3.9/§3.12: the level index lists level 0 first; the data is stored smallest level first, each
    // level at a multiple of lcm(texel bytes, 4). RGB16A16 texels are 8 bytes, R8 texels 1 byte.
    const fs::path dir = test::scratchDir("ktx2_layout");
    for (const auto& [channels, type, align] : {std::tuple{4, PixelType::U16, 8u}, std::tuple{1, PixelType::U8, 4u}}) {
        const auto levels = chain(channels, type, 3);
        const fs::path p = dir / "layout.ktx2";
        ASSERT_TRUE(writeKtx2(p, levels, Ktx2Encoding::Linear, {.supercompression = Ktx2Supercompression::None}).ok());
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
    // Supercompressed (§3.12: alignment 1): the frames follow one another with no padding, smallest first.
    const auto levels = chain(4, PixelType::U16, 3);
    const fs::path p = dir / "layout_zstd.ktx2";
    ASSERT_TRUE(writeKtx2(p, levels, Ktx2Encoding::Linear).ok());
    const auto b = readBytes(p);
    for (size_t i = 0; i + 1 < levels.size(); ++i)
        EXPECT_EQ(le(b, 80 + 24 * (i + 1), 8) + le(b, 80 + 24 * (i + 1) + 8, 8), le(b, 80 + 24 * i, 8)) << "level " << i + 1 << " ends where " << i << " starts";
    EXPECT_EQ(le(b, 80, 8) + le(b, 88, 8), b.size());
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
    for (const int level : {0, 23}) {
        auto r = writeKtx2(p, chain(1, PixelType::U8, 1, 4, 4), Ktx2Encoding::Linear, {.zstdLevel = level});
        ASSERT_FALSE(r.ok());
        EXPECT_NE(r.message().find(p.string()), std::string::npos) << r.message();
        EXPECT_NE(r.message().find("Zstandard level " + std::to_string(level) + " is outside"), std::string::npos) << r.message();
        EXPECT_FALSE(fs::exists(p));
    }
    auto tooMany = chain(1, PixelType::U8, 1, 4, 4);
    tooMany.push_back(ImageData(1, 1, 1, PixelType::U8));
    expectWriteError(tooMany, Ktx2Encoding::Linear, "at most 3");
}

TEST(Ktx2, readerRejectsMalformedFilesNamingThem) {
    const fs::path dir = test::scratchDir("ktx2_malformed");
    const auto good = validFile(dir);
    ASSERT_TRUE(readKtx2(dir / "valid.ktx2").ok());
    auto variant = [&](const std::string& name, auto edit) { return variantOf(good, dir, name, edit); };
    auto set32 = [](std::vector<unsigned char>& b, size_t at, std::uint32_t v) { setLe(b, at, v, 4); };
    expectError(variant("identifier.ktx2", [](auto& b) { b[5] = '1'; }), "wrong identifier");
    expectError(variant("ktx1.ktx2", [](auto& b) { b.resize(8); }), "wrong identifier");
    expectError(variant("header.ktx2", [](auto& b) { b.resize(50); }), "truncated header");
    expectError(variant("truncated.ktx2", [](auto& b) { b.resize(b.size() - 100); }), "outside the file");
    expectError(variant("basislz.ktx2", [&](auto& b) { set32(b, 12 + 32, 1); }), "supercompression scheme 1 is not supported");
    expectError(variant("zlib.ktx2", [&](auto& b) { set32(b, 12 + 32, 3); }), "supercompression scheme 3 is not supported");
    expectError(variant("zstd.ktx2", [&](auto& b) { set32(b, 12 + 32, 2); }), "not a Zstandard frame"); // raw bytes called Zstandard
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

TEST(Ktx2, aFlatMapIsTinyWithZstd) {
    // A uniform 1024² RGBA8 chain (a flat grey diffuse: 5.6 MB raw, 11 levels) is a few hundred bytes a level
    // after Zstandard (its blocks are RLE, RFC 8878 §3.1.1.2.2): the file is under 2 KB.
    const fs::path dir = test::scratchDir("ktx2_flat");
    std::vector<ImageData> levels;
    size_t raw = 0;
    for (int s = 1024; s >= 1; s /= 2) {
        ImageData l(s, s, 4, PixelType::U8);
        for (size_t i = 0; i < l.bytes.size(); ++i) l.bytes[i] = i % 4 == 3 ? 255 : 170;
        raw += l.bytes.size();
        levels.push_back(std::move(l));
    }
    const fs::path p = dir / "flat.ktx2";
    ASSERT_TRUE(writeKtx2(p, levels, Ktx2Encoding::Srgb).ok());
    const auto size = fs::file_size(p);
    std::printf("flat 1024^2 RGBA8 chain: %zu bytes raw, %ju bytes as KTX2 + Zstandard (level %d)\n", raw, std::uintmax_t(size), kKtx2ZstdLevel);
    EXPECT_LT(size, 2048u);
    auto r = readKtx2(p);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->levels.front().bytes, levels.front().bytes);
    EXPECT_EQ(r->levels.back().bytes, levels.back().bytes);
}

TEST(Ktx2, readerRefusesDamagedZstdLevelsNamingTheFileAndTheLevel) {
    // KTX 2.0 §3.9 with scheme 2: byteLength is the frame's size, uncompressedByteLength the raw level's.
    const fs::path dir = test::scratchDir("ktx2_zstd_malformed");
    ASSERT_TRUE(writeKtx2(dir / "valid.ktx2", chain(4, PixelType::U8, 7, 16, 8), Ktx2Encoding::Linear).ok());
    const auto good = readBytes(dir / "valid.ktx2");
    ASSERT_TRUE(readKtx2(dir / "valid.ktx2").ok());
    ASSERT_EQ(le(good, 12 + 32, 4), 2u);
    const size_t level0 = 80; // level index entry 0: byteOffset, byteLength, uncompressedByteLength
    const size_t offset0 = le(good, level0, 8), length0 = le(good, level0 + 8, 8);
    ASSERT_EQ(le(good, level0 + 16, 8), 512u);
    ASSERT_EQ(offset0 + length0, good.size()); // level 0 is last, unpadded
    auto variant = [&](const std::string& name, auto edit) { return variantOf(good, dir, name, edit); };
    auto set64 = [](std::vector<unsigned char>& b, size_t at, std::uint64_t v) { setLe(b, at, v, 8); };
    // A flipped byte inside the frame's content: the frame's checksum catches it.
    expectError(variant("flipped.ktx2", [&](auto& b) { b[offset0 + length0 / 2] ^= 0x5A; }), "level 0: Zstandard data is damaged");
    // The frame cut short (the file too, and the level index saying so).
    expectError(variant("cut.ktx2",
                        [&](auto& b) {
                            b.resize(b.size() - 20);
                            set64(b, level0 + 8, length0 - 20);
                        }),
                "level 0: Zstandard data is damaged or truncated");
    // The file truncated but the index unchanged.
    expectError(variant("truncated.ktx2", [&](auto& b) { b.resize(b.size() - 20); }), "outside the file");
    // Level 1's entry pointing at level 0's frame: it holds 512 bytes where 128 are expected.
    expectError(variant("swapped.ktx2",
                        [&](auto& b) {
                            set64(b, level0 + 24, offset0);
                            set64(b, level0 + 24 + 8, length0);
                        }),
                "level 1: the Zstandard frame holds 512 bytes, expected 128");
    // An uncompressedByteLength that does not fit the level's dimensions.
    expectError(variant("raw_length.ktx2", [&](auto& b) { set64(b, level0 + 16, 600); }), "level 0 holds 600 uncompressed bytes, expected 512");
    // Garbage where the frame should start.
    expectError(variant("magic.ktx2", [&](auto& b) { b[offset0] ^= 0xFF; }), "level 0: not a Zstandard frame");
}
