#pragma once
// Shared by the colour tests: the reference set from data/colour, decoding a synthetic photo,
// and the true corner patch centres of a synthetic placement.
#include "synthetic_chart.h"

#include "vitrine/pipeline/colour/calibrate.h"

#include "testsupport.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace vitrine::test {

inline pipeline::colour::ChartReference colourReference(
    pipeline::colour::ReferenceSet set = pipeline::colour::ReferenceSet::XRite2014) {
    auto r = pipeline::colour::loadReference(set, sharedDataDir() / "colorchecker_refs.csv");
    EXPECT_TRUE(r.ok()) << (r ? "" : r.message());
    return r.ok() ? *r : pipeline::colour::ChartReference{};
}

// Writes an 8/16-bit image by its file name's extension (vitrine::writeImage asks OIIO for ".png"
// with the dot and gets no writer in OIIO 2.4).
inline bool writeTestImage(const std::filesystem::path& path, const ImageData& img) {
    auto out = OIIO::ImageOutput::create(path.filename().string());
    if (!out) return false;
    const OIIO::TypeDesc td = img.type == PixelType::U8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
    const OIIO::ImageSpec spec(img.width, img.height, img.channels, td);
    return out->open(path.string(), spec) && out->write_image(td, img.bytes.data()) && out->close();
}

inline pipeline::colour::LinearImage decodeSrgb(const ImageData& img) {
    pipeline::colour::LinearImage out(img.width, img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) out.pixel(x, y)[c] = float(colour::srgbDecode(img.get(x, y, c)));
    return out;
}

inline pipeline::colour::ChartCorners truthCorners(const Mat3& h) {
    pipeline::colour::ChartCorners c;
    int i = 0;
    for (auto [u, v] : {std::pair{0.0, 0.0}, {5.0, 0.0}, {5.0, 3.0}, {0.0, 3.0}}) {
        const auto p = project(h, u, v);
        c[i++] = {p[0], p[1]};
    }
    return c;
}

} // namespace vitrine::test
