#pragma once
// KTX 2.0 files (Khronos KTX File Format Specification 2.0): uncompressed, no supercompression, one
// layer, one face, every mip level stored (level 0 = full size). The pipeline writes its baked maps'
// mip chains with this, and the renderer reads them back so that the chain the pipeline filtered
// (linear-light diffuse, renormalised normals, Toksvig gloss) is the one that is sampled.
//
// Formats (vkFormat in the header, and a matching Basic Data Format Descriptor):
//   R8G8B8A8_SRGB   diffuse (the only sRGB one: docs/architecture.md)
//   R8G8B8A8_UNORM, R8G8_UNORM, R8_UNORM, R16_UNORM, R16G16_UNORM, R16G16B16A16_UNORM   linear maps
// Layout written (KTX 2.0 §3): header, level index (level 0 first), one Basic DFD block (KDF 1.3 §5:
// RGBSDA, BT.709 primaries, sRGB or linear transfer, one sample per channel, sRGB alpha LINEAR),
// key/values "KTXorientation" = "rd" and "KTXwriter" = "vitrine", then the levels smallest first, each
// at a multiple of lcm(texel bytes, 4) (§3.12). 16-bit samples little-endian; rows tightly packed, top
// row first. Checked against the independent npm `ktx-parse` reader (tests/importer/ktx2_test.cpp).
// Errors name the file and the problem; the file appears atomically (temporary name, then rename).
#include "vitrine/image.h"
#include "vitrine/result.h"

#include <filesystem>
#include <vector>

namespace vitrine {

enum class Ktx2Encoding { Linear, Srgb };

// `levels` is a mip chain: level i is max(1, w0 >> i) x max(1, h0 >> i), every level the same channel
// count and PixelType (U8 or U16; F32 is rejected). Srgb is accepted only for 4-channel U8.
Result<void> writeKtx2(const std::filesystem::path& path, const std::vector<ImageData>& levels, Ktx2Encoding encoding);

struct Ktx2Image {
    std::vector<ImageData> levels; // level 0 first
    Ktx2Encoding encoding = Ktx2Encoding::Linear;
    unsigned vkFormat = 0;
};
// Reads a file written as above (or any uncompressed 2D KTX2 of those formats); anything else
// (supercompression, block-compressed formats, cube maps, arrays, 3D) is an error that says so.
Result<Ktx2Image> readKtx2(const std::filesystem::path& path);

} // namespace vitrine
