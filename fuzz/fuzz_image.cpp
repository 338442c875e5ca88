// libFuzzer harness: vitrine::readImageFromMemory (image.h), OpenImageIO's decoders for PNG, JPEG,
// TIFF, EXR, HDR, BMP and WebP (the formats glTF embeds and the CLI reads). OpenImageIO and the codec
// libraries are Debian's, not instrumented: libFuzzer gets coverage only from Vitrine's code, and ASan
// sees only what crosses into it (a wild write inside libpng shows as a SEGV, if at all).
//
// Pixel limit: the reader itself accepts up to kMaxImageSide (32768) per side, i.e. up to 64 GiB for a
// 16-channel float image, which is bounded elsewhere (the image pixel limit of the readers). Here the
// header is read first and an image of more than kMaxFuzzPixels pixels is skipped, so that a fuzzing run
// spends its time in the decoders rather than in allocating; libFuzzer's -malloc_limit_mb catches the rest.
#include "fuzz_support.h"

#include "vitrine/image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace {
constexpr long long kMaxFuzzPixels = 1 << 22; // 4 Mpixel, 2048 x 2048

// The header's size, through the same OpenImageIO entry point readImageFromMemory uses; -1: no header.
long long headerPixels(const std::uint8_t* data, size_t size) {
    static const char* kFormats[] = {"png", "jpg", "tif", "exr", "hdr", "bmp", "webp"};
    for (const char* f : kFormats) {
        OIIO::Filesystem::IOMemReader reader(const_cast<std::uint8_t*>(data), size);
        OIIO::ImageSpec config;
        OIIO::Filesystem::IOProxy* proxy = &reader;
        config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
        // open() reads the header only; the pixels are decoded by read_image, which this never calls.
        auto in = OIIO::ImageInput::open(std::string("memory.") + f, &config, &reader);
        if (!in) continue;
        const auto& s = in->spec();
        return (long long)s.width * s.height * std::max(1, s.depth) * (long long)std::max(1, s.nchannels);
    }
    return -1;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    if (headerPixels(data, size) > kMaxFuzzPixels) return 0;
    const std::string name = "fuzz-image";
    auto image = vitrine::readImageFromMemory({data, size}, name);
    vitrine::fuzz::checkResult(image, name);
    if (image && (image->empty() || image->bytes.size() != image->sampleCount() * vitrine::bytesPerSample(image->type)))
        vitrine::fuzz::contractBroken("decoded image is inconsistent with its size");
    OIIO::geterror(); // clear OpenImageIO's per-thread error text so that it does not grow
    return 0;
}
