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

// The format from the leading bytes, as readImageFromMemory sniffs it (each format's magic number).
const char* sniff(const std::uint8_t* d, size_t n) {
    auto is = [&](std::initializer_list<int> m) {
        size_t i = 0;
        for (int v : m)
            if (i >= n || d[i++] != std::uint8_t(v)) return false;
        return true;
    };
    if (is({0x89, 'P', 'N', 'G'})) return "png";
    if (is({0xFF, 0xD8, 0xFF})) return "jpg";
    if (is({'I', 'I', 42, 0}) || is({'M', 'M', 0, 42})) return "tif";
    if (is({0x76, 0x2F, 0x31, 0x01})) return "exr";
    if (is({'#', '?'})) return "hdr";
    if (is({'B', 'M'})) return "bmp";
    if (is({'R', 'I', 'F', 'F'})) return "webp";
    return nullptr;
}

// The header's size through that format's plugin alone (ImageInput::create by name and open on it: no
// fallback to every other plugin, which costs ~0.1 s an input); -1: no header.
long long headerPixels(const std::uint8_t* data, size_t size) {
    const char* f = sniff(data, size);
    if (!f) return -1;
    auto in = OIIO::ImageInput::create(f);
    if (!in) return -1;
    OIIO::Filesystem::IOMemReader reader(const_cast<std::uint8_t*>(data), size);
    in->set_ioproxy(&reader);
    OIIO::ImageSpec spec;
    if (!in->open(std::string("memory.") + f, spec)) return -1;
    return (long long)spec.width * spec.height * std::max(1, spec.depth) * (long long)std::max(1, spec.nchannels);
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
