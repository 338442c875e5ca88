#include "vitrine/pipeline/denoise/tiff_output.h"

#include "vitrine/atomic_file.h"

#include <OpenImageIO/imageio.h>

namespace vitrine::pipeline::denoise {

Result<void> writeTiff(const std::filesystem::path& path, const ImageData& image) {
    if (image.empty() || image.channels <= 0 || image.bytes.size() != image.sampleCount() * bytesPerSample(image.type))
        return makeError(path.string() + ": refusing to write an empty or inconsistent image");
    const OIIO::TypeDesc type = image.type == PixelType::U8    ? OIIO::TypeDesc::UINT8
                                : image.type == PixelType::U16 ? OIIO::TypeDesc::UINT16
                                                               : OIIO::TypeDesc::FLOAT;
    return writeAtomically(path, [&](const std::filesystem::path& tmp) -> Result<void> {
        auto out = OIIO::ImageOutput::create("tif");
        if (!out) return makeError(path.string() + ": no TIFF writer: " + OIIO::geterror());
        OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
        spec.attribute("compression", "zip");
        if (!out->open(tmp.string(), spec)) return makeError(path.string() + ": " + out->geterror());
        if (!out->write_image(type, image.bytes.data())) return makeError(path.string() + ": " + out->geterror());
        if (!out->close()) return makeError(path.string() + ": " + out->geterror());
        return {};
    });
}

} // namespace vitrine::pipeline::denoise
