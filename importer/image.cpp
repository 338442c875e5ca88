#include "vitrine/image.h"

#include "vitrine/atomic_file.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <limits>
#include <cmath>
#include <cstring>

namespace vitrine {

float ImageData::get(int x, int y, int c) const {
    const size_t i = (size_t(y) * width + x) * channels + c;
    switch (type) {
    case PixelType::U8: return bytes[i] / 255.0f;
    case PixelType::U16: {
        std::uint16_t v;
        std::memcpy(&v, bytes.data() + 2 * i, 2);
        return v / 65535.0f;
    }
    case PixelType::F32: {
        float v;
        std::memcpy(&v, bytes.data() + 4 * i, 4);
        return v;
    }
    }
    return 0.0f;
}

void ImageData::set(int x, int y, int c, float v) {
    const size_t i = (size_t(y) * width + x) * channels + c;
    switch (type) {
    case PixelType::U8: bytes[i] = std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); break;
    case PixelType::U16: {
        auto q = std::uint16_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f));
        std::memcpy(bytes.data() + 2 * i, &q, 2);
        break;
    }
    case PixelType::F32: std::memcpy(bytes.data() + 4 * i, &v, 4); break;
    }
}

static std::atomic<size_t> g_maxImagePixels{kDefaultMaxImagePixels};

void setMaxImagePixels(size_t pixels) { g_maxImagePixels = pixels; }
size_t maxImagePixels() { return g_maxImagePixels; }

Result<void> checkImageSize(const std::string& name, long long width, long long height, long long channels,
                            size_t sampleBytes) {
    if (width <= 0 || height <= 0 || channels <= 0) return makeError(name + ": image has no pixels");
    const std::string size = std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels);
    if (width > kMaxImageSide || height > kMaxImageSide || channels > 16)
        return makeError(name + ": image size " + size + " is beyond the limit of " + std::to_string(kMaxImageSide) +
                         " per side and 16 channels");
    // No overflow: each factor is at most 32768, 16 or 8.
    const size_t pixels = size_t(width) * size_t(height), limit = maxImagePixels();
    const size_t bytes = pixels * size_t(channels) * sampleBytes;
    char megapixels[32];
    std::snprintf(megapixels, sizeof megapixels, "%.4g", double(limit) / 1e6);
    if (pixels > limit)
        return makeError(name + ": image size " + size + " is " + std::to_string(pixels) + " pixels, over the limit of " +
                         megapixels + " megapixels (--max-megapixels raises it)");
    if (limit > std::numeric_limits<size_t>::max() / 16 || bytes > limit * 16)
        return makeError(name + ": image size " + size + " decodes to " + std::to_string(bytes) + " bytes, over the limit of " +
                         std::to_string(limit * 16) + " bytes (16 bytes a pixel of " + megapixels +
                         " megapixels; --max-megapixels raises it)");
    return {};
}

namespace {

Result<ImageData> readFrom(OIIO::ImageInput* in, const std::string& name) {
    const OIIO::ImageSpec& spec = in->spec();
    PixelType type = PixelType::F32;
    OIIO::TypeDesc td = OIIO::TypeDesc::FLOAT;
    if (spec.format == OIIO::TypeDesc::UINT8) type = PixelType::U8, td = OIIO::TypeDesc::UINT8;
    else if (spec.format == OIIO::TypeDesc::UINT16) type = PixelType::U16, td = OIIO::TypeDesc::UINT16;
    if (auto ok = checkImageSize(name, spec.width, spec.height, spec.nchannels, bytesPerSample(type)); !ok) return ok.error();
    ImageData img(spec.width, spec.height, spec.nchannels, type);
    if (!in->read_image(0, 0, 0, spec.nchannels, td, img.bytes.data()))
        return makeError(name + ": cannot decode image: " + in->geterror());
    return img;
}

} // namespace

// Samples as the file stores them: without this, OIIO premultiplies PNG/TIFF colour by alpha on read (and
// divides on write), which would change every texel with alpha < 1. glTF's PNG alpha is straight.
static OIIO::ImageSpec storedAlpha() {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    return config;
}

Result<ImageData> readImage(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(name + ": no such image file");
    const OIIO::ImageSpec config = storedAlpha();
    auto in = OIIO::ImageInput::open(name, &config);
    if (!in) return makeError(name + ": cannot read image: " + OIIO::geterror());
    return readFrom(in.get(), name);
}

// The format from the leading bytes (the "magic numbers" of each format's specification).
static const char* sniffFormat(std::span<const std::uint8_t> b) {
    auto starts = [&](std::initializer_list<int> m) {
        if (b.size() < m.size()) return false;
        size_t i = 0;
        for (int v : m)
            if (b[i++] != std::uint8_t(v)) return false;
        return true;
    };
    if (starts({0x89, 'P', 'N', 'G'})) return "png";
    if (starts({0xFF, 0xD8, 0xFF})) return "jpg";
    if (starts({'I', 'I', 42, 0}) || starts({'M', 'M', 0, 42})) return "tif";
    if (starts({0x76, 0x2F, 0x31, 0x01})) return "exr";
    if (starts({'#', '?'})) return "hdr";
    if (starts({'B', 'M'})) return "bmp";
    if (starts({'R', 'I', 'F', 'F'})) return "webp";
    return nullptr;
}

Result<ImageData> readImageFromMemory(std::span<const std::uint8_t> bytes, const std::string& name) {
    if (bytes.empty()) return makeError(name + ": image data is empty");
    const char* format = sniffFormat(bytes);
    if (!format) return makeError(name + ": not an image format this build can decode (png, jpeg, tiff, exr, hdr, bmp, webp)");
    OIIO::Filesystem::IOMemReader reader(const_cast<std::uint8_t*>(bytes.data()), bytes.size());
    OIIO::ImageSpec config = storedAlpha();
    OIIO::Filesystem::IOProxy* proxy = &reader; // with a config, OIIO takes the proxy from it
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    auto in = OIIO::ImageInput::open(std::string("memory.") + format, &config, &reader);
    if (!in) return makeError(name + ": cannot decode " + format + " image: " + OIIO::geterror());
    return readFrom(in.get(), name);
}

Result<void> writeImage(const std::filesystem::path& path, const ImageData& image) {
    if (image.empty() || image.bytes.size() != image.sampleCount() * bytesPerSample(image.type))
        return makeError(path.string() + ": refusing to write an empty or inconsistent image");
    return writeAtomically(path, [&](const std::filesystem::path& tmp) -> Result<void> {
        // The temporary keeps the final extension so that OIIO picks the right format.
        auto out = OIIO::ImageOutput::create(tmp.string());
        if (!out) return makeError(path.string() + ": no image writer for '" + path.extension().string() + "'");
        const OIIO::TypeDesc td = image.type == PixelType::U8    ? OIIO::TypeDesc::UINT8
                                  : image.type == PixelType::U16 ? OIIO::TypeDesc::UINT16
                                                                 : OIIO::TypeDesc::FLOAT;
        OIIO::ImageSpec spec(image.width, image.height, image.channels, td);
        if (path.extension() == ".exr") spec.attribute("compression", "zip");
        spec.attribute("oiio:UnassociatedAlpha", 1); // the samples are written as stored (see storedAlpha)
        if (!out->open(tmp.string(), spec) || !out->write_image(td, image.bytes.data()) || !out->close())
            return makeError(path.string() + ": cannot write image: " + out->geterror());
        return {};
    });
}

} // namespace vitrine
