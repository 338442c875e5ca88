#pragma once
// Image comparison for the report's evidence (issue 7, "Evidence"): how close a render of a derived
// model is to the render of the master from the same camera. Only the object's pixels count: a pixel
// is compared when, in either image, it differs from the background colour (taken from the reference
// image's top-left pixel, which the evidence renders leave as uniform background) by more than
// `backgroundTolerance` in some channel. Both images are 8- or 16-bit sRGB-encoded RGB(A).
//   PSNR = 10 log10(1 / MSE) over the compared pixels' RGB samples in [0,1] (encoded values);
//   ΔE00 = CIEDE2000 between the two pixels' CIELAB (D65 white), mean and 95th percentile.
#include "vitrine/image.h"
#include "vitrine/result.h"

#include <cstdint>
#include <vector>

namespace vitrine::pipeline::report {

struct ImageComparison {
    double psnrDb = 0;         // +inf when identical
    double meanDeltaE00 = 0;
    double p95DeltaE00 = 0;
    size_t pixels = 0;         // pixels compared
};

// Error when the sizes differ, an image is not 3/4-channel U8/U16, or no pixel differs from the background.
Result<ImageComparison> compareForeground(const ImageData& reference, const ImageData& test, float backgroundTolerance = 2.0f / 255.0f);

// The same figures over the pixels where mask (width * height, row-major) is nonzero: a photo, whose
// background is not uniform, against a render of the model from its camera. Errors: sizes differ, an image
// is not 3/4-channel U8/U16, the mask is empty.
Result<ImageComparison> compareMasked(const ImageData& reference, const ImageData& test, const std::vector<std::uint8_t>& mask);

} // namespace vitrine::pipeline::report
