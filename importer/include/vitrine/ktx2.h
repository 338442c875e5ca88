#pragma once
// KTX 2.0 files (Khronos KTX File Format Specification 2.0): uncompressed formats, one layer, one face,
// every mip level stored (level 0 = full size), each level Zstandard-supercompressed or raw. The pipeline
// writes its baked maps' mip chains with this, and the renderer reads them back so that the chain the
// pipeline filtered (linear-light diffuse, renormalised normals, Toksvig gloss) is the one that is sampled.
//
// Formats (vkFormat in the header, and a matching Basic Data Format Descriptor):
//   R8G8B8A8_SRGB   diffuse (the only sRGB one: docs/architecture.md)
//   R8G8B8A8_UNORM, R8G8_UNORM, R8_UNORM, R16_UNORM, R16G16_UNORM, R16G16B16A16_UNORM   linear maps
// Layout written (KTX 2.0 §3): header, level index (level 0 first), one Basic DFD block (KDF 1.3 §5:
// RGBSDA, BT.709 primaries, sRGB or linear transfer, one sample per channel, sRGB alpha LINEAR),
// key/values "KTXorientation" = "rd" and "KTXwriter" = "vitrine", then the levels smallest first. Raw
// (supercompressionScheme 0): each level at a multiple of lcm(texel bytes, 4) (§3.12). Zstandard (scheme 2):
// each level one Zstandard frame, byteLength its compressed size and uncompressedByteLength the raw size in
// the level index (§3.9), no alignment (§3.12: 1 when supercompressed), and the DFD still that of the raw
// format, bytesPlane0 included (the inflated data is what it describes). 16-bit samples little-endian;
// rows tightly packed, top row first. Checked against the independent npm `ktx-parse` reader and the
// `zstd` command-line decoder (tests/importer/ktx2_test.cpp). Errors name the file and the problem; the
// file appears atomically (temporary name, then rename).
#include "vitrine/image.h"
#include "vitrine/result.h"

#include <filesystem>
#include <vector>

namespace vitrine {

enum class Ktx2Encoding { Linear, Srgb };

// KTX 2.0 §3.1 supercompressionScheme: the values this reader and writer know.
enum class Ktx2Supercompression : unsigned { None = 0, Zstd = 2 };

// The Zstandard level every KTX2 of the pipeline is written at: the knee of size against time, measured
// with `zstd -b` on the level 0 of the bunny's low-level maps baked at 2048² (docs/bake.md, "Zstandard
// level"). Against level 3, level 9 makes the normal map 19 % and the height map 11 % smaller at about 4x
// the time (28-32 MB/s on a shared core: about 1.5 s for the four chains of a 2048² level); 12 saves 1-3 %
// more at 3x the time of 9, and 19 saves 12 % more overall at 1-2 MB/s, about a minute per level of detail.
inline constexpr int kKtx2ZstdLevel = 9;

struct Ktx2WriteOptions {
    Ktx2Supercompression supercompression = Ktx2Supercompression::Zstd;
    int zstdLevel = kKtx2ZstdLevel; // 1..22 (ZSTD_maxCLevel)
};

// `levels` is a mip chain: level i is max(1, w0 >> i) x max(1, h0 >> i), every level the same channel
// count and PixelType (U8 or U16; F32 is rejected). Srgb is accepted only for 4-channel U8.
Result<void> writeKtx2(const std::filesystem::path& path, const std::vector<ImageData>& levels, Ktx2Encoding encoding,
                       const Ktx2WriteOptions& options = {});

struct Ktx2Image {
    std::vector<ImageData> levels; // level 0 first, inflated
    Ktx2Encoding encoding = Ktx2Encoding::Linear;
    unsigned vkFormat = 0;
    Ktx2Supercompression supercompression = Ktx2Supercompression::None; // as stored in the file
};
// Reads a file written as above (or any 2D KTX2 of those formats, raw or Zstandard); anything else
// (another supercompression scheme, block-compressed formats, cube maps, arrays, 3D) is an error that says
// so, and so is a Zstandard level that is damaged, truncated or inflates to another size than its level's.
Result<Ktx2Image> readKtx2(const std::filesystem::path& path);

} // namespace vitrine
