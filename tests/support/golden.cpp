#include "golden.h"

#include "testsupport.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace vitrine::test {

GoldenUpdate goldenUpdateMode() {
    const char* update = std::getenv("VITRINE_UPDATE_GOLDENS");
    if (!update || std::string(update) != "1") return GoldenUpdate::Off;
    return underCi() ? GoldenUpdate::RefusedUnderCi : GoldenUpdate::Write;
}

::testing::AssertionResult goldenUpdateRefused(const std::string& what) {
    return ::testing::AssertionFailure() << "VITRINE_UPDATE_GOLDENS=1 is set, but golden updates are not allowed under CI (CI="
                                         << std::getenv("CI") << "): " << what
                                         << " was not rewritten. Goldens change only through scripts/update-goldens.sh on a "
                                            "developer machine; unset VITRINE_UPDATE_GOLDENS in the CI environment.";
}

void reportGoldenWritten(const std::filesystem::path& path, const std::string& change) {
    std::printf("golden written: %s (%s)\n", path.string().c_str(), change.c_str());
    std::fflush(stdout);
}

ImageDiff compareImages(const ImageData& a, const ImageData& b, int channelTolerance) {
    ImageDiff d;
    if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
        d.sizeMismatch = true;
        return d;
    }
    double sse = 0, sad = 0;
    size_t over = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            bool pixelOver = false;
            for (int c = 0; c < a.channels; ++c) {
                const double diff = std::abs(double(a.get(x, y, c)) - double(b.get(x, y, c))) * 255.0;
                const int q = int(std::lround(diff));
                d.maxDiff = std::max(d.maxDiff, q);
                pixelOver |= q > channelTolerance;
                sse += diff * diff;
                sad += diff;
            }
            over += pixelOver;
        }
    const double n = double(a.sampleCount());
    d.fractionOver = double(over) / (double(a.width) * a.height);
    d.meanDiff = sad / n;
    d.psnr = sse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / (sse / n));
    return d;
}

static ImageData diffImage(const ImageData& a, const ImageData& b) {
    ImageData out(a.width, a.height, 3, PixelType::U8);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            float m = 0;
            for (int c = 0; c < std::min(a.channels, 3); ++c) m = std::max(m, std::abs(a.get(x, y, c) - b.get(x, y, c)));
            // Amplified x10 in red over a dimmed copy of the render, so small differences are visible.
            const float base = 0.25f * a.get(x, y, 0);
            out.set(x, y, 0, std::min(1.0f, base + 10.0f * m));
            out.set(x, y, 1, base);
            out.set(x, y, 2, base);
        }
    return out;
}

::testing::AssertionResult matchesGolden(const std::string& name, const ImageData& image, const ImageTolerance& tol) {
    const auto goldenPath = sourceDir() / "tests" / "goldens" / (name + ".png");
    switch (goldenUpdateMode()) {
    case GoldenUpdate::RefusedUnderCi: return goldenUpdateRefused(goldenPath.string());
    case GoldenUpdate::Write: {
        std::string change = "new";
        if (auto old = readImage(goldenPath)) {
            const ImageDiff d = compareImages(image, *old, tol.maxChannelDiff);
            char text[160];
            if (d.sizeMismatch) std::snprintf(text, sizeof text, "size changed");
            else std::snprintf(text, sizeof text, "%.4f %% of pixels beyond %d/255, mean diff %.4f/255 from the one replaced",
                               d.fractionOver * 100.0, tol.maxChannelDiff, d.meanDiff);
            change = text;
        }
        auto w = writeImage(goldenPath, image);
        if (!w) return ::testing::AssertionFailure() << w.message();
        reportGoldenWritten(goldenPath, change);
        return ::testing::AssertionSuccess() << "golden written: " << goldenPath;
    }
    case GoldenUpdate::Off: break;
    }
    const auto failDir = outputDir() / "goldens";
    const auto actualPath = failDir / (name + ".actual.png");
    auto golden = readImage(goldenPath);
    if (!golden) {
        (void)writeImage(actualPath, image);
        return ::testing::AssertionFailure() << "no golden " << goldenPath << " (" << golden.message()
                                             << "); render written to " << actualPath
                                             << "; look at it, then run scripts/update-goldens.sh";
    }
    const ImageDiff d = compareImages(image, *golden, tol.maxChannelDiff);
    if (!d.sizeMismatch && d.fractionOver <= tol.maxFractionOver && d.meanDiff <= tol.maxMeanDiff)
        return ::testing::AssertionSuccess();
    (void)writeImage(actualPath, image);
    const auto diffPath = failDir / (name + ".diff.png");
    if (!d.sizeMismatch) (void)writeImage(diffPath, diffImage(image, *golden));
    auto failure = ::testing::AssertionFailure();
    if (d.sizeMismatch)
        failure << name << ": size " << image.width << "x" << image.height << "x" << image.channels
                << " differs from golden " << golden->width << "x" << golden->height << "x" << golden->channels;
    else
        failure << name << ": " << d.fractionOver * 100.0 << "% of pixels differ by more than " << tol.maxChannelDiff
                << "/255 (allowed " << tol.maxFractionOver * 100.0 << "%), max diff " << d.maxDiff
                << "/255, mean diff " << d.meanDiff << "/255 (allowed " << tol.maxMeanDiff << "), PSNR " << d.psnr << " dB";
    return failure << "\n  golden: " << goldenPath << "\n  render: " << actualPath << "\n  diff:   " << diffPath;
}

} // namespace vitrine::test
