#pragma once
// Zstandard for KTX 2.0 supercompressionScheme 2 (KTX 2.0, "Supercompression Schemes", Zstandard; the frame
// format is RFC 8878): each mip level is one Zstandard frame of its own, so a level inflates without the others.
// Private to the importer (ktx2.cpp); the only place libzstd is called.
#include "vitrine/result.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace vitrine::ktx2zstd {

// One level's raw bytes as a Zstandard frame at `level` (1..ZSTD_maxCLevel()). `what` names the file and
// the level in an error ("x.ktx2: KTX2: level 2").
Result<std::vector<std::uint8_t>> compressLevel(std::span<const std::uint8_t> raw, int level, const std::string& what);

// Inflates `compressed` into `out`, whose size is the level's expected size (uncompressedByteLength, which the
// caller has checked against the format and the level's dimensions). A damaged or truncated frame, or one that
// inflates to any other size, is an error naming `what`.
Result<void> decompressLevel(std::span<const char> compressed, std::span<std::uint8_t> out, const std::string& what);

} // namespace vitrine::ktx2zstd
