// Foreground PSNR and CIEDE2000 between two renders (image_metrics.h).
#include "vitrine/pipeline/report/image_metrics.h"

#include "vitrine/colour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vitrine::pipeline::report {

using namespace vitrine::colour;

namespace {

Result<void> checkPair(const ImageData& a, const ImageData& b) {
    if (a.width != b.width || a.height != b.height) return makeError("compare: the images differ in size");
    for (const ImageData* im : {&a, &b})
        if (im->empty() || im->channels < 3 || im->type == PixelType::F32)
            return makeError("compare: expected 8- or 16-bit sRGB RGB(A) images");
    return {};
}

// PSNR and CIEDE2000 over the pixels `use` accepts.
template <typename Use> Result<ImageComparison> compare(const ImageData& a, const ImageData& b, Use use, const char* none) {
    double sq = 0;
    std::vector<double> de;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (!use(x, y)) continue;
            Vec3 ea, eb;
            for (int c = 0; c < 3; ++c) {
                ea[c] = a.get(x, y, c), eb[c] = b.get(x, y, c);
                sq += (ea[c] - eb[c]) * (ea[c] - eb[c]);
            }
            de.push_back(deltaE2000(xyzToLab(linearSrgbToXyz(srgbDecode(ea)), kWhiteD65),
                                    xyzToLab(linearSrgbToXyz(srgbDecode(eb)), kWhiteD65)));
        }
    if (de.empty()) return makeError(none);
    ImageComparison r;
    r.pixels = de.size();
    const double mse = sq / (3.0 * double(de.size()));
    r.psnrDb = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    double sum = 0;
    for (double v : de) sum += v;
    r.meanDeltaE00 = sum / double(de.size());
    const size_t k = std::min(de.size() - 1, size_t(0.95 * double(de.size())));
    std::nth_element(de.begin(), de.begin() + std::ptrdiff_t(k), de.end());
    r.p95DeltaE00 = de[k];
    return r;
}

} // namespace

Result<ImageComparison> compareForeground(const ImageData& a, const ImageData& b, float tol) {
    if (auto c = checkPair(a, b); !c) return c.error();
    const float bg[3] = {a.get(0, 0, 0), a.get(0, 0, 1), a.get(0, 0, 2)};
    auto isBackground = [&](const ImageData& im, int x, int y) {
        for (int c = 0; c < 3; ++c)
            if (std::abs(im.get(x, y, c) - bg[c]) > tol) return false;
        return true;
    };
    return compare(a, b, [&](int x, int y) { return !(isBackground(a, x, y) && isBackground(b, x, y)); },
                   "compare: no object pixel in either image (both are background)");
}

Result<ImageComparison> compareMasked(const ImageData& a, const ImageData& b, const std::vector<std::uint8_t>& mask) {
    if (auto c = checkPair(a, b); !c) return c.error();
    if (mask.size() != size_t(a.width) * size_t(a.height)) return makeError("compare: the mask's size differs from the images'");
    return compare(a, b, [&](int x, int y) { return mask[size_t(y) * size_t(a.width) + size_t(x)] != 0; }, "compare: the mask selects no pixel");
}

} // namespace vitrine::pipeline::report
