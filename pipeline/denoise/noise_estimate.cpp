// Chart-free noise estimate: Immerkaer 1996 (noise.h [1]).
#include "vitrine/pipeline/denoise/noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vitrine::pipeline::denoise {

Result<double> estimateNoiseSigmaChannel(const ImageData& image, int channel) {
    if (image.empty()) return makeError("noise estimate: empty image");
    if (image.width < 3 || image.height < 3) return makeError("noise estimate: image smaller than 3x3");
    if (channel < 0 || channel >= image.channels) return makeError("noise estimate: no channel " + std::to_string(channel));
    const int w = image.width, h = image.height;
    std::vector<float> p(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = image.get(x, y, channel);
            if (!std::isfinite(v)) return makeError("noise estimate: NaN or infinite sample");
            p[size_t(y) * w + x] = v * 255.0f;
        }
    // [1] Eq. 3's mask N = [1 -2 1; -2 4 -2; 1 -2 1], the difference of two Laplacians, cancels any
    // locally linear image and leaves white noise with variance 36 sigma^2 (the sum of N^2). [1]
    // averages |I * N|; the median of it (0.6745 standard deviations for a Gaussian) ignores the
    // minority of pixels on edges and texture, which the mean lets through.
    std::vector<float> response;
    response.reserve(size_t(w - 2) * (h - 2));
    for (int y = 1; y < h - 1; ++y) {
        const float* a = p.data() + size_t(y - 1) * w;
        const float* b = a + w;
        const float* c = b + w;
        for (int x = 1; x < w - 1; ++x) {
            const float v = (a[x - 1] - 2 * a[x] + a[x + 1]) - 2 * (b[x - 1] - 2 * b[x] + b[x + 1]) +
                            (c[x - 1] - 2 * c[x] + c[x + 1]);
            response.push_back(std::abs(v));
        }
    }
    const auto mid = response.begin() + response.size() / 2;
    std::nth_element(response.begin(), mid, response.end());
    return double(*mid) / (0.6744897501960817 * 6.0);
}

Result<double> estimateNoiseSigma(const ImageData& image) {
    const int colour = image.channels >= 3 ? 3 : 1;
    double sumSq = 0;
    for (int c = 0; c < colour; ++c) {
        auto s = estimateNoiseSigmaChannel(image, c);
        if (!s) return s.error();
        sumSq += *s * *s;
    }
    return std::sqrt(sumSq / colour);
}

} // namespace vitrine::pipeline::denoise
