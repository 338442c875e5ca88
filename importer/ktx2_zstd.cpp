// Zstandard frames for KTX2 mip levels (ktx2_zstd.h).
#include "ktx2_zstd.h"

#include <zstd.h>

#include <memory>

namespace vitrine::ktx2zstd {

Result<std::vector<std::uint8_t>> compressLevel(std::span<const std::uint8_t> raw, int level, const std::string& what) {
    if (level < 1 || level > ZSTD_maxCLevel())
        return makeError(what + ": Zstandard level " + std::to_string(level) + " is outside 1.." + std::to_string(ZSTD_maxCLevel()));
    // The frame carries its content size (RFC 8878 §3.1.1.1.2: any decoder can allocate once; the level index
    // has it too, as uncompressedByteLength) and an XXH64 checksum of the content (§3.1.1: 4 bytes), so that a
    // damaged level is refused on reading rather than shown as garbage: a stored (incompressible) block has no
    // other redundancy that would reveal a flipped byte.
    std::unique_ptr<ZSTD_CCtx, size_t (*)(ZSTD_CCtx*)> cctx(ZSTD_createCCtx(), ZSTD_freeCCtx);
    if (!cctx) return makeError(what + ": Zstandard: out of memory");
    ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_compressionLevel, level);
    ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_checksumFlag, 1);
    std::vector<std::uint8_t> out(ZSTD_compressBound(raw.size()));
    const size_t n = ZSTD_compress2(cctx.get(), out.data(), out.size(), raw.data(), raw.size());
    if (ZSTD_isError(n)) return makeError(what + ": Zstandard compression failed: " + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
}

Result<void> decompressLevel(std::span<const char> compressed, std::span<std::uint8_t> out, const std::string& what) {
    // The frame's declared content size first: a frame that says it holds another size is refused before
    // any work (and a frame damaged in its header is reported as such).
    const unsigned long long declared = ZSTD_getFrameContentSize(compressed.data(), compressed.size());
    if (declared == ZSTD_CONTENTSIZE_ERROR)
        return makeError(what + ": not a Zstandard frame (damaged or truncated header)");
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != out.size())
        return makeError(what + ": the Zstandard frame holds " + std::to_string(declared) + " bytes, expected " +
                         std::to_string(out.size()));
    // out.size() bounds the output: a frame that would inflate further fails ("destination buffer is too small").
    const size_t n = ZSTD_decompress(out.data(), out.size(), compressed.data(), compressed.size());
    if (ZSTD_isError(n)) return makeError(what + ": Zstandard data is damaged or truncated (" + ZSTD_getErrorName(n) + ")");
    if (n != out.size())
        return makeError(what + ": Zstandard data inflates to " + std::to_string(n) + " bytes, expected " + std::to_string(out.size()));
    return {};
}

} // namespace vitrine::ktx2zstd
