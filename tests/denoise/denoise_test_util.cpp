#include "denoise_test_util.h"

#include "testsupport.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

namespace vitrine::test::denoise {

// The shared test support knows the paths (tests/support/testsupport.h); these keep the stage's names.
std::filesystem::path sharedData() { return test::sharedDataDir(); }

std::filesystem::path vitrineBin() { return test::vitrineBinary(); }

std::filesystem::path scratch(const std::string& name) { return test::scratchDir("denoise/" + name); }

std::filesystem::path skimageImage(const std::string& name) {
    const auto path = std::filesystem::path("/usr/lib/python3/dist-packages/skimage/data") / (name + ".png");
    EXPECT_TRUE(test::requireFile(path, "python3-skimage")); // missing: the test that reads it fails
    return path;
}

ImageData cropFloat(const ImageData& in, int x0, int y0, int w, int h, int channels) {
    ImageData out(w, h, channels, PixelType::F32);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < channels; ++c) out.set(x, y, c, in.get(x0 + x, y0 + y, std::min(c, in.channels - 1)));
    return out;
}

ImageData addGaussianNoise(const ImageData& clean, double sigma8, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.0f, float(sigma8 / 255.0));
    ImageData out = clean;
    for (int y = 0; y < clean.height; ++y)
        for (int x = 0; x < clean.width; ++x)
            for (int c = 0; c < clean.channels; ++c) out.set(x, y, c, clean.get(x, y, c) + n(rng));
    return out;
}

double psnrDb(const ImageData& a, const ImageData& b) {
    double se = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < a.channels; ++c) {
                const double d = (std::clamp(double(a.get(x, y, c)), 0.0, 1.0) - std::clamp(double(b.get(x, y, c)), 0.0, 1.0)) * 255.0;
                se += d * d;
            }
    return 10.0 * std::log10(255.0 * 255.0 * double(a.sampleCount()) / se);
}

} // namespace vitrine::test::denoise

#include "testsupport.h"
#include "vitrine/colour.h"

namespace vitrine::test::denoise {

SyntheticChart makeChart(int pitch, int patch, double gradient, double gain) {
    SyntheticChart chart;
    chart.pitch = pitch;
    chart.patch = patch;
    chart.margin = pitch / 2;
    const auto csv = test::readCsv(sharedData() / "colorchecker_refs.csv");
    const int w = 2 * chart.margin + 5 * pitch + patch, h = 2 * chart.margin + 3 * pitch + patch;
    chart.clean = ImageData(w, h, 3, PixelType::F32);
    for (int i = 0; i < 24 && i < int(csv.rows.size()); ++i)
        chart.lab[size_t(i)] = {std::stod(csv.rows[size_t(i)][1]), std::stod(csv.rows[size_t(i)][2]), std::stod(csv.rows[size_t(i)][3])};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            colour::Vec3 lin{0.03, 0.03, 0.03}; // the chart's black surround, roughly
            const int px = x - chart.margin, py = y - chart.margin;
            if (px >= 0 && py >= 0 && px % pitch < patch && py % pitch < patch && px / pitch < 6 && py / pitch < 4)
                lin = colour::labD50ToLinearSrgb(chart.lab[size_t(py / pitch * 6 + px / pitch)]);
            const double g = gain * (1.0 + gradient * (double(x) / (w - 1) - 0.5));
            for (int c = 0; c < 3; ++c) chart.clean.set(x, y, c, float(colour::srgbEncode(std::clamp(lin[size_t(c)], 0.0, 1.0)) * g));
        }
    return chart;
}

} // namespace vitrine::test::denoise
