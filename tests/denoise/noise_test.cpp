#include "vitrine/pipeline/denoise/noise.h"

#include "denoise_test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace vitrine;
using namespace vitrine::pipeline::denoise;
using namespace vitrine::test::denoise;

namespace {

ImageData toU16(const ImageData& f) {
    ImageData out(f.width, f.height, f.channels, PixelType::U16);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x)
            for (int c = 0; c < f.channels; ++c) out.set(x, y, c, f.get(x, y, c));
    return out;
}

ChartCorners cornersOf(const SyntheticChart& chart) {
    ChartCorners c;
    const int idx[4] = {0, 5, 23, 18}; // dark skin, bluish green, black, white
    for (int i = 0; i < 4; ++i) {
        const auto p = chart.centre(idx[i]);
        c[size_t(i)] = {p[0] + 0.5, p[1] + 0.5}; // pixel (i, j) covers [i, i+1): its centre is i + 0.5
    }
    return c;
}

// A chart under uneven light (+-25 % across the frame, which adds about 1.8 levels of spread inside a
// grey patch's sample) with sigma 3 noise, as a 16-bit image.
struct NoisyChart {
    SyntheticChart chart;
    ImageData image;
};
NoisyChart noisyChart(double sigma, unsigned seed) {
    NoisyChart n{makeChart(64, 56, 0.5, 0.6), {}};
    n.image = toU16(addGaussianNoise(n.chart.clean, sigma, seed));
    return n;
}

} // namespace

TEST(Noise, greyPatchRmsMatchesTheKnownSigmaWithinTenPercent) {
    constexpr double kSigma = 3.0;
    const NoisyChart n = noisyChart(kSigma, 21u);
    const ChartCorners corners = cornersOf(n.chart);
    auto r = measureNoise(n.image, &corners);
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_EQ(r->greyPatches.size(), 6u);
    // Y = 0.2126 R + 0.7152 G + 0.0722 B of independent channel noise has sigma * 0.7537.
    const double kY = std::sqrt(0.2126 * 0.2126 + 0.7152 * 0.7152 + 0.0722 * 0.0722);
    for (const auto& p : r->greyPatches) {
        EXPECT_GT(p.pixels, 500) << p.name;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.rms[size_t(c)], kSigma, 0.1 * kSigma) << p.name << " channel " << c;
        EXPECT_NEAR(p.rms[3], kSigma * kY, 0.1 * kSigma * kY) << p.name << " Y";
        EXPECT_NEAR(p.snrDb[1], 20 * std::log10(p.mean[1] / kSigma), 0.9) << p.name;
    }
    // Eq. 3 and Eq. 6 against the values the known sigma gives.
    for (int c = 0; c < 3; ++c) {
        const double range = r->greyPatches[0].mean[size_t(c)] - r->greyPatches[5].mean[size_t(c)];
        EXPECT_NEAR(r->noisePercent[size_t(c)], 100 * kSigma / range, 0.1 * 100 * kSigma / range);
        EXPECT_NEAR(r->snrBwDb[size_t(c)], 20 * std::log10(range / kSigma), 0.9); // 10 % of sigma is 0.83 dB
    }
}

TEST(Noise, planeRemovalTakesOutTheIlluminationGradient) {
    // Without noise, what is left after the plane is only the 16-bit rounding (0.0011 levels).
    const SyntheticChart chart = makeChart(64, 56, 0.5, 0.6);
    const ImageData image = toU16(chart.clean);
    const ChartCorners corners = cornersOf(chart);
    auto r = measureNoise(image, &corners);
    ASSERT_TRUE(r.ok()) << r.message();
    for (const auto& p : r->greyPatches)
        for (int c = 0; c < 3; ++c) EXPECT_LT(p.rms[size_t(c)], 0.01) << p.name;
}

TEST(Noise, chartFreeEstimateIsWithinTenPercentOnTheChartAndFivePercentOnFlatNoise) {
    const NoisyChart n = noisyChart(3.0, 22u);
    auto s = estimateNoiseSigma(n.image);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_NEAR(*s, 3.0, 0.3);
    for (double sigma : {1.0, 5.0, 20.0}) {
        ImageData flat(200, 150, 3, PixelType::F32);
        for (size_t i = 0; i < flat.sampleCount(); ++i) reinterpret_cast<float*>(flat.bytes.data())[i] = 0.5f;
        auto e = estimateNoiseSigma(addGaussianNoise(flat, sigma, 23u));
        ASSERT_TRUE(e.ok());
        EXPECT_NEAR(*e, sigma, 0.05 * sigma);
    }
}

TEST(Noise, jsonReportHasTheIssueKeys) {
    const NoisyChart n = noisyChart(3.0, 24u);
    const ChartCorners corners = cornersOf(n.chart);
    auto r = measureNoise(n.image, &corners);
    ASSERT_TRUE(r.ok()) << r.message();
    const auto j = nlohmann::json::parse(noiseReportJson(*r));
    for (const char* key : {"noise_percent", "snr_db", "snr_bw_db", "sigma_estimate"}) EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_NEAR(j["snr_db"]["neutral 5"]["Y"].get<double>(), r->greyPatches[3].snrDb[3], 1e-9);
    EXPECT_NEAR(j["snr_bw_db"]["G"].get<double>(), r->snrBwDb[1], 1e-9);
    auto noChart = measureNoise(n.image, nullptr);
    ASSERT_TRUE(noChart.ok());
    EXPECT_TRUE(nlohmann::json::parse(noiseReportJson(*noChart))["snr_bw_db"].is_null());
}

TEST(Noise, rejectsBadCornersAndBadImages) {
    const NoisyChart n = noisyChart(3.0, 25u);
    ChartCorners outside = cornersOf(n.chart);
    outside[2] = {5000.0, 5000.0};
    auto r1 = measureNoise(n.image, &outside);
    EXPECT_FALSE(r1.ok());
    ChartCorners swapped = cornersOf(n.chart);
    std::swap(swapped[2], swapped[3]); // black <-> white: the quadrilateral folds over
    EXPECT_FALSE(measureNoise(n.image, &swapped).ok());
    ChartCorners mirrored = cornersOf(n.chart); // upside down: row 3 is now the colourful top row
    std::swap(mirrored[0], mirrored[3]);
    std::swap(mirrored[1], mirrored[2]);
    auto r3 = measureNoise(n.image, &mirrored);
    EXPECT_FALSE(r3.ok() && r3->greyPatches[0].mean[1] > r3->greyPatches[5].mean[1] && r3->greyPatches[0].rms[1] < 4.0)
        << "an upside-down chart must not read as a clean grey row";
    EXPECT_FALSE(estimateNoiseSigma(ImageData(2, 2, 1, PixelType::U8)).ok());
    ImageData nan(8, 8, 1, PixelType::F32);
    nan.set(1, 1, 0, std::nanf(""));
    EXPECT_FALSE(estimateNoiseSigma(nan).ok());
}
