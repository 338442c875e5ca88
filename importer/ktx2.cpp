// KTX 2.0 writer and reader (KTX File Format Specification 2.0; Khronos Data Format Specification 1.3).
// Section numbers below are the KTX 2.0 specification's unless they say DFD.
#include "vitrine/ktx2.h"

#include "vitrine/atomic_file.h"

#include "ktx2_zstd.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>

namespace vitrine {
namespace {

// §3.1 File identifier: «KTX 20»\r\n\x1A\n
constexpr std::uint8_t kIdentifier[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr size_t kHeaderBytes = 12 + 9 * 4 + 4 * 4 + 2 * 8; // identifier, §3.2 header, §3.3 index
constexpr int kMaxLevels = 16;                              // log2(kMaxImageSide) + 1

// The formats of ktx2.h: VkFormat values (Vulkan 1.3 §43 "Formats").
struct FormatInfo {
    unsigned vkFormat;
    int channels;
    PixelType type;
    bool srgb;
};
constexpr FormatInfo kFormats[] = {
    {9, 1, PixelType::U8, false},   // VK_FORMAT_R8_UNORM
    {16, 2, PixelType::U8, false},  // VK_FORMAT_R8G8_UNORM
    {37, 4, PixelType::U8, false},  // VK_FORMAT_R8G8B8A8_UNORM
    {43, 4, PixelType::U8, true},   // VK_FORMAT_R8G8B8A8_SRGB
    {70, 1, PixelType::U16, false}, // VK_FORMAT_R16_UNORM
    {77, 2, PixelType::U16, false}, // VK_FORMAT_R16G16_UNORM
    {91, 4, PixelType::U16, false}, // VK_FORMAT_R16G16B16A16_UNORM
};

const FormatInfo* findFormat(unsigned vkFormat) {
    for (const auto& f : kFormats)
        if (f.vkFormat == vkFormat) return &f;
    return nullptr;
}
const FormatInfo* findFormat(int channels, PixelType type, bool srgb) {
    for (const auto& f : kFormats)
        if (f.channels == channels && f.type == type && f.srgb == srgb) return &f;
    return nullptr;
}

size_t texelBytes(const FormatInfo& f) { return size_t(f.channels) * bytesPerSample(f.type); }
size_t levelBytes(const FormatInfo& f, std::uint32_t w, std::uint32_t h) { return size_t(w) * h * texelBytes(f); }
// §3.12 (mipPadding): levels start at multiples of lcm(texel block size, 4) when not supercompressed.
size_t levelAlignment(const FormatInfo& f) { return std::lcm(texelBytes(f), size_t(4)); }
size_t alignUp(size_t x, size_t a) { return (x + a - 1) / a * a; }

void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(std::uint8_t(v >> (8 * i)));
}
void set32(std::vector<std::uint8_t>& b, size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = std::uint8_t(v >> (8 * i));
}
void set64(std::vector<std::uint8_t>& b, size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = std::uint8_t(v >> (8 * i));
}
std::uint32_t get32(const char* p) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | std::uint8_t(p[i]);
    return v;
}
std::uint64_t get64(const char* p) { return std::uint64_t(get32(p)) | std::uint64_t(get32(p + 4)) << 32; }

// DFD §5.1-5.6, the Basic Data Format Descriptor block for an uncompressed RGBA-order format: one sample
// per channel (R, G, B = 0, 1, 2; alpha = 15, with the LINEAR qualifier in an sRGB format, DFD §5.6.5),
// colour model RGBSDA, BT.709 primaries, transfer function sRGB or linear (DFD §5.5).
std::vector<std::uint8_t> basicDfd(const FormatInfo& f) {
    const std::uint32_t bits = std::uint32_t(bytesPerSample(f.type) * 8);
    const std::uint32_t blockSize = 24 + 16 * std::uint32_t(f.channels);
    std::vector<std::uint8_t> b;
    put32(b, 4 + blockSize);                                // dfdTotalSize
    put32(b, 0);                                            // vendorId KHRONOS (17 bits), descriptorType BASICFORMAT
    put32(b, 2 | blockSize << 16);                          // versionNumber 1.3 (= 2), descriptorBlockSize
    put32(b, 1 | 1 << 8 | (f.srgb ? 2u : 1u) << 16 | 0 << 24); // model RGBSDA, primaries BT709, transfer, flags straight alpha
    put32(b, 0);                                            // texelBlockDimension0..3 (1x1x1x1, stored minus one)
    put32(b, std::uint32_t(texelBytes(f)));                 // bytesPlane0; planes 1..3 unused
    put32(b, 0);                                            // bytesPlane4..7
    for (int c = 0; c < f.channels; ++c) {
        const bool alpha = f.channels == 4 && c == 3;
        const std::uint32_t channel = alpha ? 15 : std::uint32_t(c);
        const std::uint32_t qualifiers = alpha && f.srgb ? 0x1 : 0x0; // KHR_DF_SAMPLE_DATATYPE_LINEAR >> 4
        put32(b, std::uint32_t(c) * bits | (bits - 1) << 16 | channel << 24 | qualifiers << 28);
        put32(b, 0);                                        // samplePosition0..3
        put32(b, 0);                                        // sampleLower
        put32(b, bits == 8 ? 255u : 65535u);                // sampleUpper
    }
    return b;
}

// §3.11 Key/Value Data: keyAndValueByteLength, key NUL value, padded to 4 bytes; keys sorted by byte.
void putKeyValue(std::vector<std::uint8_t>& b, const std::string& key, const std::string& value) {
    put32(b, std::uint32_t(key.size() + 1 + value.size() + 1));
    b.insert(b.end(), key.begin(), key.end());
    b.push_back(0);
    b.insert(b.end(), value.begin(), value.end());
    b.push_back(0); // string values are NUL-terminated (§3.11.1, §4.9 KTXwriter)
    while (b.size() % 4) b.push_back(0);
}

} // namespace

Result<void> writeKtx2(const std::filesystem::path& path, const std::vector<ImageData>& levels, Ktx2Encoding encoding,
                       const Ktx2WriteOptions& options) {
    const std::string name = path.string();
    if (levels.empty()) return makeError(name + ": KTX2: no mip levels to write");
    const bool zstd = options.supercompression == Ktx2Supercompression::Zstd;
    if (!zstd && options.supercompression != Ktx2Supercompression::None)
        return makeError(name + ": KTX2: unknown supercompression scheme " + std::to_string(unsigned(options.supercompression)));
    const ImageData& base = levels[0];
    if (base.empty() || base.width > kMaxImageSide || base.height > kMaxImageSide)
        return makeError(name + ": KTX2: level 0 is " + std::to_string(base.width) + "x" + std::to_string(base.height) +
                         " (must be 1.." + std::to_string(kMaxImageSide) + " per side)");
    if (base.type == PixelType::F32) return makeError(name + ": KTX2: float images are not supported (U8 or U16 only)");
    const bool srgb = encoding == Ktx2Encoding::Srgb;
    const FormatInfo* f = findFormat(base.channels, base.type, srgb);
    if (!f)
        return makeError(name + ": KTX2: no supported format for " + std::to_string(base.channels) + " channel(s) of " +
                         (base.type == PixelType::U8 ? "8" : "16") + "-bit" + (srgb ? " sRGB (sRGB needs 4-channel 8-bit)" : ""));
    const int maxLevels = 1 + int(std::floor(std::log2(std::max(base.width, base.height))));
    if (int(levels.size()) > maxLevels)
        return makeError(name + ": KTX2: " + std::to_string(levels.size()) + " levels for a " + std::to_string(base.width) +
                         "x" + std::to_string(base.height) + " image (at most " + std::to_string(maxLevels) + ")");
    for (size_t i = 0; i < levels.size(); ++i) {
        const ImageData& l = levels[i];
        const int w = std::max(1, base.width >> i), h = std::max(1, base.height >> i);
        if (l.width != w || l.height != h || l.channels != base.channels || l.type != base.type)
            return makeError(name + ": KTX2: level " + std::to_string(i) + " is " + std::to_string(l.width) + "x" +
                             std::to_string(l.height) + "x" + std::to_string(l.channels) + ", expected " + std::to_string(w) +
                             "x" + std::to_string(h) + "x" + std::to_string(base.channels) + " of the same sample type");
        if (l.bytes.size() != levelBytes(*f, w, h))
            return makeError(name + ": KTX2: level " + std::to_string(i) + " holds " + std::to_string(l.bytes.size()) +
                             " bytes, expected " + std::to_string(levelBytes(*f, w, h)));
    }

    const std::uint32_t levelCount = std::uint32_t(levels.size());
    std::vector<std::uint8_t> b(kIdentifier, kIdentifier + 12);
    put32(b, f->vkFormat);
    put32(b, std::uint32_t(bytesPerSample(f->type))); // typeSize (§3.4): the unit of endianness
    put32(b, std::uint32_t(base.width));
    put32(b, std::uint32_t(base.height));
    put32(b, 0); // pixelDepth: 2D
    put32(b, 0); // layerCount: not an array
    put32(b, 1); // faceCount
    put32(b, levelCount);
    put32(b, unsigned(options.supercompression)); // supercompressionScheme (§3.1): 0 none, 2 Zstandard
    const size_t indexAt = b.size();
    b.resize(b.size() + 4 * 4 + 2 * 8, 0); // §3.3 index, filled below
    const size_t levelIndexAt = b.size();
    b.resize(b.size() + size_t(levelCount) * 24); // §3.9 level index, level 0 first

    const size_t dfdAt = b.size();
    const auto dfd = basicDfd(*f);
    b.insert(b.end(), dfd.begin(), dfd.end());
    const size_t kvdAt = b.size();
    putKeyValue(b, "KTXorientation", "rd"); // §5.1: rows top to bottom, as ImageData stores them
    putKeyValue(b, "KTXwriter", "vitrine");
    const size_t kvdBytes = b.size() - kvdAt;

    set32(b, indexAt + 0, std::uint32_t(dfdAt));
    set32(b, indexAt + 4, std::uint32_t(dfd.size()));
    set32(b, indexAt + 8, std::uint32_t(kvdAt));
    set32(b, indexAt + 12, std::uint32_t(kvdBytes));
    // sgdByteOffset / sgdByteLength stay 0: no supercompression global data.

    // §3.10 Mip level array: smallest level first, each aligned (§3.12: lcm(texel bytes, 4) raw, 1 when
    // supercompressed); the level index (§3.9) points at each: byteLength as stored, uncompressedByteLength raw.
    const size_t align = zstd ? 1 : levelAlignment(*f);
    for (int i = int(levelCount) - 1; i >= 0; --i) {
        b.resize(alignUp(b.size(), align), 0);
        const size_t at = b.size();
        size_t stored = levels[i].bytes.size();
        if (zstd) {
            auto frame = ktx2zstd::compressLevel(levels[i].bytes, options.zstdLevel, name + ": KTX2: level " + std::to_string(i));
            if (!frame) return frame.error();
            b.insert(b.end(), frame->begin(), frame->end());
            stored = frame->size();
        } else {
            b.insert(b.end(), levels[i].bytes.begin(), levels[i].bytes.end());
        }
        const size_t entry = levelIndexAt + size_t(i) * 24;
        set64(b, entry, at);
        set64(b, entry + 8, stored);
        set64(b, entry + 16, levels[i].bytes.size());
    }
    return writeFileAtomically(path, std::span<const char>(reinterpret_cast<const char*>(b.data()), b.size()));
}

Result<Ktx2Image> readKtx2(const std::filesystem::path& path) {
    const std::string name = path.string();
    auto file = readFile(path);
    if (!file) return file.error();
    const std::vector<char>& d = *file;
    auto fail = [&](const std::string& what) { return makeError(name + ": KTX2: " + what); };
    if (d.size() < 12 || std::memcmp(d.data(), kIdentifier, 12) != 0) return fail("not a KTX 2.0 file (wrong identifier)");
    if (d.size() < kHeaderBytes) return fail("truncated header (" + std::to_string(d.size()) + " bytes)");
    const char* h = d.data() + 12;
    const std::uint32_t vkFormat = get32(h), typeSize = get32(h + 4), width = get32(h + 8), height = get32(h + 12),
                        depth = get32(h + 16), layers = get32(h + 20), faces = get32(h + 24), levelCountField = get32(h + 28),
                        scheme = get32(h + 32);
    if (scheme != unsigned(Ktx2Supercompression::None) && scheme != unsigned(Ktx2Supercompression::Zstd))
        return fail("supercompression scheme " + std::to_string(scheme) + " is not supported (only 0, none, and 2, Zstandard)");
    const bool zstd = scheme == unsigned(Ktx2Supercompression::Zstd);
    const FormatInfo* f = findFormat(vkFormat);
    if (!f) return fail("unsupported vkFormat " + std::to_string(vkFormat) + " (block-compressed or not one of R8/RG8/RGBA8[_SRGB]/R16/RG16/RGBA16 UNORM)");
    if (typeSize != bytesPerSample(f->type)) return fail("typeSize " + std::to_string(typeSize) + " does not match vkFormat");
    if (depth != 0) return fail("3D textures are not supported (pixelDepth " + std::to_string(depth) + ")");
    if (layers > 1) return fail("array textures are not supported (layerCount " + std::to_string(layers) + ")");
    if (faces != 1) return fail("cube maps are not supported (faceCount " + std::to_string(faces) + ")");
    if (width == 0 || height == 0 || width > std::uint32_t(kMaxImageSide) || height > std::uint32_t(kMaxImageSide))
        return fail("dimensions " + std::to_string(width) + "x" + std::to_string(height) + " out of range (1.." +
                    std::to_string(kMaxImageSide) + " per side)");
    // The shared pixel limit (image.h): level 0 is the largest allocation.
    if (auto ok = checkImageSize(name + ": KTX2", width, height, f->channels, bytesPerSample(f->type)); !ok) return ok.error();
    // levelCount 0 means "the loader generates the mips"; only level 0 is stored (§3.7).
    const std::uint32_t levelCount = std::max<std::uint32_t>(levelCountField, 1);
    const std::uint32_t maxLevels = 1 + std::uint32_t(std::floor(std::log2(std::max(width, height))));
    if (levelCount > maxLevels || levelCount > std::uint32_t(kMaxLevels))
        return fail("levelCount " + std::to_string(levelCount) + " too large for " + std::to_string(width) + "x" + std::to_string(height));
    const char* index = h + 36;
    const std::uint32_t dfdOffset = get32(index), dfdLength = get32(index + 4);
    if (size_t(kHeaderBytes) + size_t(levelCount) * 24 > d.size()) return fail("truncated level index");
    if (dfdLength < 4 || size_t(dfdOffset) + dfdLength > d.size()) return fail("data format descriptor outside the file");

    Ktx2Image out;
    out.vkFormat = vkFormat;
    out.encoding = f->srgb ? Ktx2Encoding::Srgb : Ktx2Encoding::Linear;
    out.supercompression = Ktx2Supercompression(scheme);
    for (std::uint32_t i = 0; i < levelCount; ++i) {
        const char* e = d.data() + kHeaderBytes + size_t(i) * 24;
        // §3.9: byteLength is what is stored (the Zstandard frame), uncompressedByteLength the raw level.
        const std::uint64_t offset = get64(e), length = get64(e + 8), rawLength = zstd ? get64(e + 16) : length;
        const std::uint32_t w = std::max(1u, width >> i), hh = std::max(1u, height >> i);
        const std::string level = "level " + std::to_string(i);
        if (rawLength != levelBytes(*f, w, hh))
            return fail(level + " holds " + std::to_string(rawLength) + (zstd ? " uncompressed" : "") + " bytes, expected " +
                        std::to_string(levelBytes(*f, w, hh)) + " for " + std::to_string(w) + "x" + std::to_string(hh));
        if (offset > d.size() || length > d.size() - offset)
            return fail(level + " (bytes " + std::to_string(offset) + "+" + std::to_string(length) + ") lies outside the file (" +
                        std::to_string(d.size()) + " bytes): truncated?");
        ImageData l(int(w), int(hh), f->channels, f->type);
        const std::span<const char> stored(d.data() + offset, size_t(length));
        if (zstd) {
            if (auto r = ktx2zstd::decompressLevel(stored, l.bytes, name + ": KTX2: " + level); !r) return r.error();
        } else {
            std::memcpy(l.bytes.data(), stored.data(), stored.size());
        }
        out.levels.push_back(std::move(l));
    }
    return out;
}

} // namespace vitrine
