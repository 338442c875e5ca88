#include "vitrine/pipeline/denoise/cbm3d.h"

#include "denoise_test_util.h"
#include "testsupport.h"
#include "vitrine/colour.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace vitrine;
using namespace vitrine::pipeline::denoise;
using namespace vitrine::test::denoise;

namespace {

// 256x256 crops at (128, 64) of skimage's 512x512 images: the cameraman and the astronaut's face.
ImageData loadCrop(const std::string& name, int channels, int size = 256) {
    auto img = readImage(skimageImage(name));
    EXPECT_TRUE(img.ok()) << (img.ok() ? "" : img.message()) << " (python3-skimage is in scripts/setup.sh)";
    if (!img) return {};
    return cropFloat(*img, 128, 64, size, size, channels);
}

struct Quality {
    double noisy, basic, final;
};

Quality denoiseQuality(const ImageData& clean, double sigma, unsigned seed) {
    const ImageData noisy = addGaussianNoise(clean, sigma, seed);
    DenoiseSettings s;
    s.sigma = sigma;
    auto out = denoiseCbm3d(noisy, s);
    s.wienerStep = false;
    auto basic = denoiseCbm3d(noisy, s);
    EXPECT_TRUE(out.ok() && basic.ok());
    if (!out || !basic) return {};
    return {psnrDb(noisy, clean), psnrDb(basic->image, clean), psnrDb(out->image, clean)};
}

colour::Vec3 labOfMean(const ImageData& img, int x0, int y0, int size) {
    colour::Vec3 m{0, 0, 0};
    for (int y = y0; y < y0 + size; ++y)
        for (int x = x0; x < x0 + size; ++x)
            for (int c = 0; c < 3; ++c) m[size_t(c)] += img.get(x, y, c);
    for (auto& v : m) v /= double(size) * size;
    return colour::linearSrgbToLabD50(colour::srgbDecode(m));
}

} // namespace

// The full 512x512 images give, in bench/denoise (`denoise_bench quality`), camera 29.86 dB at
// sigma 25 against the IPOL reference's 29.95 (0.09 dB below, inside the 0.2 dB). On this
// crop and seed the same build measured 30.59 dB (basic estimate 30.20); the floor leaves 0.14 dB,
// so a change that costs more than the remaining 0.11 dB of the band on the full image fails here.
TEST(Cbm3d, greyCameraCropAtSigma25ReachesThePsnrFloor) {
    const ImageData clean = loadCrop("camera", 1);
    ASSERT_FALSE(clean.empty());
    const Quality q = denoiseQuality(clean, 25.0, 7u);
    EXPECT_NEAR(q.noisy, 20.8, 0.2); // the noise really is sigma 25
    EXPECT_GE(q.final, 30.45);
    EXPECT_GE(q.final - q.basic, 0.2) << "the Wiener step must improve on the basic estimate";
}

// Colour: the full astronaut gives 30.90 dB at sigma 25 against the reference's 30.93 when the noisy
// image is clipped and rounded to 8 bits (32.59 dB unclipped, which this test uses). The crop
// measured 31.98 dB (basic 31.51); the floor leaves 0.13 dB.
TEST(Cbm3d, colourAstronautCropAtSigma25ReachesThePsnrFloor) {
    const ImageData clean = loadCrop("astronaut", 3);
    ASSERT_FALSE(clean.empty());
    const Quality q = denoiseQuality(clean, 25.0, 7u);
    EXPECT_NEAR(q.noisy, 20.8, 0.2);
    EXPECT_GE(q.final, 31.85);
    EXPECT_GE(q.final - q.basic, 0.2);
}

TEST(Cbm3d, highProfileAtSigma50GainsOverTenDecibels) {
    const ImageData clean = loadCrop("camera", 1, 128);
    const ImageData noisy = addGaussianNoise(clean, 50.0, 11u);
    DenoiseSettings s;
    s.sigma = 50.0;
    auto out = denoiseCbm3d(noisy, s);
    ASSERT_TRUE(out.ok()) << out.message();
    EXPECT_EQ(out->profile, DenoiseProfile::High);
    EXPECT_GE(psnrDb(out->image, clean) - psnrDb(noisy, clean), 10.0);
}

TEST(Cbm3d, outputIsBitIdenticalForOneTwoAndThreeThreads) {
    for (int channels : {1, 3}) {
        // 160 rows: four bands of reference rows, so both phases run more than one band.
        const ImageData clean = loadCrop(channels == 1 ? "camera" : "astronaut", channels, 160);
        const ImageData noisy = addGaussianNoise(clean, 20.0, 3u);
        std::vector<ImageData> outs;
        for (int threads : {1, 2, 3}) {
            DenoiseSettings s;
            s.sigma = 20.0;
            s.threads = threads;
            auto out = denoiseCbm3d(noisy, s);
            ASSERT_TRUE(out.ok()) << out.message();
            outs.push_back(out->image);
        }
        EXPECT_EQ(outs[0].bytes, outs[1].bytes) << channels << " channels, 1 vs 2 threads";
        EXPECT_EQ(outs[0].bytes, outs[2].bytes) << channels << " channels, 1 vs 3 threads";
    }
}

// Issue 9 "Quality": chroma is kept. A synthetic ColorChecker with sigma 10 noise, stored as a 16-bit
// image: the mean CIEDE2000 between each patch's mean colour before and after denoising is <= 0.3.
TEST(Cbm3d, flatPatchMeansMoveUnderPointThreeDeltaE00) {
    // 56 px patches, measured on their inner 32 px: BM3D's ringing at an edge reaches under one patch
    // width (8 px) into a flat area, and the chart in a photograph has patches of 100 px and more.
    const SyntheticChart chart = makeChart(64, 56);
    ImageData noisy16(chart.clean.width, chart.clean.height, 3, PixelType::U16);
    const ImageData noisyF = addGaussianNoise(chart.clean, 10.0, 5u);
    for (int y = 0; y < noisy16.height; ++y)
        for (int x = 0; x < noisy16.width; ++x)
            for (int c = 0; c < 3; ++c) noisy16.set(x, y, c, noisyF.get(x, y, c));
    DenoiseSettings s;
    s.sigma = 10.0;
    auto out = denoiseCbm3d(noisy16, s);
    ASSERT_TRUE(out.ok()) << out.message();
    ASSERT_EQ(out->image.type, PixelType::U16);
    // "Before" is the noisy image as stored (its 16-bit clipping at 1.0 already moves the white patch),
    // "after" the denoised one; the clean chart is reported beside it.
    double sum = 0, worst = 0, sumClean = 0;
    int worstPatch = -1;
    for (int i = 0; i < 24; ++i) {
        const auto c = chart.centre(i);
        const int x0 = int(c[0]) - 16, y0 = int(c[1]) - 16; // inner 32x32 of each 56 px patch
        const colour::Vec3 after = labOfMean(out->image, x0, y0, 32);
        const double de = colour::deltaE2000(labOfMean(noisy16, x0, y0, 32), after);
        sumClean += colour::deltaE2000(labOfMean(chart.clean, x0, y0, 32), after);
        sum += de;
        if (de > worst) worst = de, worstPatch = i;
    }
    std::printf("flat patches: mean dE00 before/after %.3f (worst %.3f, patch %d); against the clean chart %.3f\n",
                sum / 24, worst, worstPatch, sumClean / 24);
    EXPECT_LE(sum / 24, 0.3) << "worst patch " << worstPatch << ": " << worst;
    // And the noise is gone: the residual on the patches is a small fraction of sigma.
    EXPECT_GE(psnrDb(out->image, chart.clean) - psnrDb(noisy16, chart.clean), 8.0);
}

TEST(Cbm3d, sixteenBitInputGivesSixteenBitOutputAndAlphaIsCopied) {
    ImageData rgba(32, 32, 4, PixelType::U8);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            for (int c = 0; c < 3; ++c) rgba.set(x, y, c, float((x * 7 + y * 3 + c * 50) % 256) / 255.0f);
            rgba.set(x, y, 3, float(x) / 31.0f);
        }
    DenoiseSettings s;
    s.sigma = 5;
    auto out = denoiseCbm3d(rgba, s);
    ASSERT_TRUE(out.ok()) << out.message();
    EXPECT_EQ(out->image.type, PixelType::U16);
    EXPECT_EQ(out->image.channels, 4);
    for (int x = 0; x < 32; ++x) EXPECT_NEAR(out->image.get(x, 5, 3), rgba.get(x, 5, 3), 1e-4);
}

TEST(Cbm3d, autoSigmaUsesTheChartFreeEstimate) {
    const ImageData clean = loadCrop("camera", 1, 128);
    const ImageData noisy = addGaussianNoise(clean, 20.0, 9u);
    auto out = denoiseCbm3d(noisy, {});
    ASSERT_TRUE(out.ok()) << out.message();
    EXPECT_NEAR(out->sigma, 20.0, 3.0); // Immerkaer reads a little high on a textured image
    EXPECT_GE(psnrDb(out->image, clean) - psnrDb(noisy, clean), 7.0);
}

TEST(Cbm3d, rejectsBadInputWithAMessage) {
    ImageData tiny(8, 8, 3, PixelType::U8);
    auto r1 = denoiseCbm3d(tiny, {});
    ASSERT_FALSE(r1.ok());
    EXPECT_NE(r1.message().find("16x16"), std::string::npos) << r1.message();

    ImageData nanImage(32, 32, 1, PixelType::F32);
    nanImage.set(3, 4, 0, std::nanf(""));
    DenoiseSettings s;
    s.sigma = 10;
    auto r2 = denoiseCbm3d(nanImage, s);
    ASSERT_FALSE(r2.ok());
    EXPECT_NE(r2.message().find("NaN"), std::string::npos) << r2.message();

    s.sigma = 300;
    auto r3 = denoiseCbm3d(ImageData(32, 32, 1, PixelType::U16), s);
    ASSERT_FALSE(r3.ok());
    EXPECT_NE(r3.message().find("sigma"), std::string::npos);

    ImageData five(32, 32, 5, PixelType::U8);
    EXPECT_FALSE(denoiseCbm3d(five, {}).ok());
    EXPECT_FALSE(parseDenoiseProfile("extreme").ok());
}

TEST(Cbm3d, profilesFollowTheSnr) {
    EXPECT_EQ(profileForSnr(snrDbForSigma(5)), DenoiseProfile::Low);
    EXPECT_EQ(profileForSnr(snrDbForSigma(25)), DenoiseProfile::Medium);
    EXPECT_EQ(profileForSnr(snrDbForSigma(50)), DenoiseProfile::High);
    EXPECT_EQ(cbm3dParams(DenoiseProfile::High, 50, 1).hard.patchSize, 12);
    EXPECT_EQ(cbm3dParams(DenoiseProfile::Medium, 25, 3).wiener.maxGroup, 32);
    EXPECT_FLOAT_EQ(cbm3dParams(DenoiseProfile::Medium, 25, 1).hard.tauMatch, 7500.0f); // [3]: 3 x 2500 in grey
}

namespace {

// 10-90 % rise distance, pixels, of the G channel across the vertical edge at column `edge` (the
// first column of the brighter side), averaged over rows y0..y0+rows-1.
double riseDistance(const ImageData& img, int edge, int y0, int rows) {
    std::vector<double> p(16, 0.0);
    for (int i = 0; i < 16; ++i) {
        for (int y = y0; y < y0 + rows; ++y) p[size_t(i)] += img.get(edge - 8 + i, y, 1);
        p[size_t(i)] /= rows;
    }
    const double lo = (p[0] + p[1] + p[2] + p[3]) / 4, hi = (p[12] + p[13] + p[14] + p[15]) / 4;
    auto crossing = [&](double level) {
        for (int i = 0; i + 1 < 16; ++i)
            if (p[size_t(i)] < level && p[size_t(i + 1)] >= level)
                return i + (level - p[size_t(i)]) / (p[size_t(i + 1)] - p[size_t(i)]);
        return 100.0;
    };
    return crossing(lo + 0.9 * (hi - lo)) - crossing(lo + 0.1 * (hi - lo));
}

} // namespace

// Issue 9 "Quality": edges are kept. The surround-to-white edge of the synthetic chart (a one-pixel
// step, 0.8 px from 10 % to 90 %) with sigma 10 noise stays under 2 px after denoising; a Gaussian
// blur of 1 px radius would already take it to about 2.6 px.
TEST(Cbm3d, edgesStaySharp) {
    const SyntheticChart chart = makeChart(64, 56);
    DenoiseSettings s;
    s.sigma = 10.0;
    auto out = denoiseCbm3d(addGaussianNoise(chart.clean, 10.0, 13u), s);
    ASSERT_TRUE(out.ok()) << out.message();
    const auto c = chart.centre(18); // white, bottom-left
    const int edge = chart.margin;   // its left edge
    const int y0 = int(c[1]) - 16;
    const double clean = riseDistance(chart.clean, edge, y0, 32);
    const double denoised = riseDistance(out->image, edge, y0, 32);
    std::printf("edge 10-90%% rise: clean %.2f px, denoised %.2f px\n", clean, denoised);
    EXPECT_LT(clean, 1.0);
    EXPECT_LT(denoised, 2.0);
}
