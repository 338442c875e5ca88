// Camera-linear input (issue 8, "Input"): RAW/DNG through LibRaw developed linearly, 8/16-bit files
// through OpenImageIO with the encoding honoured or set, and clear errors for bad files.
#include "dng.h"
#include "test_helpers.h"

#include "vitrine/pipeline/colour/camera_image.h"

#include <tiffio.h>

#include <cmath>

using namespace vitrine;
using namespace vitrine::pipeline::colour;

namespace {

// The LinearRaw DNG writer is shared with the denoise tests (tests/support/dng.h).
bool writeLinearDng(const std::filesystem::path& path, const LinearImage& rgb) {
    return test::writeLinearDng(path, rgb.width, rgb.height, rgb.rgb);
}

// A Bayer DNG (PhotometricInterpretation 32803, CFA), RGGB 2x2 repeat, one 16-bit sample per pixel:
// the mosaic a camera would store, which LibRaw must demosaic.
bool writeBayerDng(const std::filesystem::path& path, const LinearImage& rgb) {
    TIFF* t = TIFFOpen(path.c_str(), "w");
    if (!t) return false;
    TIFFSetField(t, TIFFTAG_SUBFILETYPE, 0);
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, rgb.width);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, rgb.height);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, 32803);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, rgb.height);
    TIFFSetField(t, TIFFTAG_MAKE, "Vitrine");
    TIFFSetField(t, TIFFTAG_MODEL, "Synthetic Bayer");
    static const unsigned char version[4] = {1, 4, 0, 0}, backward[4] = {1, 1, 0, 0};
    TIFFSetField(t, TIFFTAG_DNGVERSION, version);
    TIFFSetField(t, TIFFTAG_DNGBACKWARDVERSION, backward);
    TIFFSetField(t, TIFFTAG_UNIQUECAMERAMODEL, "Vitrine Synthetic Bayer");
    std::uint16_t dim[2] = {2, 2};
    unsigned char pattern[4] = {0, 1, 1, 2}; // R G / G B
    TIFFSetField(t, TIFFTAG_CFAREPEATPATTERNDIM, dim);
    TIFFSetField(t, TIFFTAG_CFAPATTERN, 4, pattern);
    std::uint32_t white[1] = {65535};
    TIFFSetField(t, TIFFTAG_WHITELEVEL, 1, white);
    float matrix[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    TIFFSetField(t, TIFFTAG_COLORMATRIX1, 9, matrix);
    float neutral[3] = {1, 1, 1};
    TIFFSetField(t, TIFFTAG_ASSHOTNEUTRAL, 3, neutral);
    TIFFSetField(t, TIFFTAG_CALIBRATIONILLUMINANT1, 21);
    std::vector<std::uint16_t> row(size_t(rgb.width));
    bool ok = true;
    for (int y = 0; y < rgb.height && ok; ++y) {
        for (int x = 0; x < rgb.width; ++x) {
            const int c = (y % 2 == 0) ? (x % 2 == 0 ? 0 : 1) : (x % 2 == 0 ? 1 : 2);
            row[x] = std::uint16_t(std::lround(std::clamp(rgb.pixel(x, y)[c], 0.0f, 1.0f) * 65535));
        }
        ok = TIFFWriteScanline(t, row.data(), std::uint32_t(y), 0) == 1;
    }
    TIFFClose(t);
    return ok;
}

} // namespace

TEST(ColourInput, bayerDngIsDemosaicedLinearlyAndCalibratesToUnderOneDeltaE00) {
    const auto dir = test::scratchDir("colour-bayer-dng");
    test::SyntheticCamera cam;
    cam.p3Boost = false, cam.toneExponent = 1.0, cam.noise = 0.002, cam.sixteenBit = true, cam.exposure = 0.7;
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, 9, -0.01, 0.01);
    const LinearImage linear = test::decodeSrgb(test::renderChartPhoto(test::colourReference().labD50, cam, scene));
    ASSERT_TRUE(writeBayerDng(dir / "chart.dng", linear));
    auto img = readCameraImage(dir / "chart.dng");
    ASSERT_TRUE(img.ok()) << img.message();
    ASSERT_EQ(img->image.width, 256);
    // Inside the flat patches the demosaiced values equal the scene's (to noise), in every channel.
    for (int k = 0; k < kPatchCount; ++k) {
        const auto c = test::project(scene.chartToImage, k % 6, k / 6);
        for (int ch = 0; ch < 3; ++ch) {
            double a = 0, b = 0;
            for (int y = int(c[1]) - 3; y <= int(c[1]) + 3; ++y)
                for (int x = int(c[0]) - 3; x <= int(c[0]) + 3; ++x) a += img->image.pixel(x, y)[ch], b += linear.pixel(x, y)[ch];
            EXPECT_NEAR(a / 49, b / 49, 0.004 + 0.01 * b / 49) << "patch " << k + 1 << " channel " << ch;
        }
    }
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    s.corners = test::truthCorners(scene.chartToImage);
    auto cal = calibrateChart(img->image, s);
    ASSERT_TRUE(cal.ok()) << cal.message();
    EXPECT_LE(cal->report.de00LooMean, 1.0);
}

TEST(ColourInput, linearDngIsDevelopedLinearlyAndCalibratesToUnderOneDeltaE00) {
    const auto dir = test::scratchDir("colour-dng");
    // A RAW camera: channel mixing and a cast, linear, 16-bit, little noise (no tone curve, no P3).
    test::SyntheticCamera cam;
    cam.p3Boost = false, cam.toneExponent = 1.0, cam.noise = 0.002, cam.sixteenBit = true, cam.exposure = 0.7;
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, -7, 0.01, 0.01);
    const LinearImage linear = test::decodeSrgb(test::renderChartPhoto(test::colourReference().labD50, cam, scene));
    ASSERT_TRUE(writeLinearDng(dir / "chart.dng", linear));
    auto img = readCameraImage(dir / "chart.dng");
    ASSERT_TRUE(img.ok()) << img.message();
    EXPECT_EQ(img->decoder, "libraw");
    ASSERT_EQ(img->image.width, 256);
    ASSERT_EQ(img->image.height, 256);
    // Linear development: one constant scale for every channel and pixel (no curve, no balance).
    double num = 0, den = 0, worst = 0;
    for (size_t i = 0; i < linear.rgb.size(); i += 7) num += img->image.rgb[i] * linear.rgb[i], den += linear.rgb[i] * linear.rgb[i];
    const double scale = num / den;
    for (size_t i = 0; i < linear.rgb.size(); i += 7)
        if (linear.rgb[i] > 0.02 && linear.rgb[i] * scale < 0.95)
            worst = std::max(worst, std::abs(img->image.rgb[i] / (scale * linear.rgb[i]) - 1.0));
    EXPECT_LT(worst, 0.01) << "LibRaw's output is not proportional to the raw data (scale " << scale << ")";
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    s.corners = test::truthCorners(scene.chartToImage);
    auto cal = calibrateChart(img->image, s);
    ASSERT_TRUE(cal.ok()) << cal.message();
    EXPECT_LE(cal->report.de00LooMean, 1.0);
}

TEST(ColourInput, encodingIsHonouredOrSetByTheFlag) {
    const auto dir = test::scratchDir("colour-encoding");
    ImageData img(4, 2, 1, PixelType::U16); // grey: replicated to RGB
    for (int x = 0; x < 4; ++x) img.set(x, 0, 0, 0.5f), img.set(x, 1, 0, 0.2f);
    ASSERT_TRUE(test::writeTestImage(dir / "grey.tif", img));
    auto autoEnc = readCameraImage(dir / "grey.tif");
    ASSERT_TRUE(autoEnc.ok()) << autoEnc.message();
    EXPECT_EQ(autoEnc->encoding, InputEncoding::Srgb);
    EXPECT_NEAR(autoEnc->image.pixel(1, 0)[2], colour::srgbDecode(0.5), 1e-4);
    InputSettings lin;
    lin.encoding = InputEncoding::Linear;
    auto linear = readCameraImage(dir / "grey.tif", lin);
    ASSERT_TRUE(linear.ok());
    EXPECT_NEAR(linear->image.pixel(1, 1)[0], 0.2, 1e-4);
    EXPECT_FALSE(parseInputEncoding("gamma22").ok());
}

TEST(ColourInput, badFilesGiveErrorsNamingTheFile) {
    const auto dir = test::scratchDir("colour-bad-input");
    test::writeText(dir / "fake.dng", "not a raw file");
    auto raw = readCameraImage(dir / "fake.dng");
    ASSERT_FALSE(raw.ok());
    EXPECT_NE(raw.message().find("fake.dng"), std::string::npos) << raw.message();
    test::writeText(dir / "fake.jpg", "not a jpeg");
    auto jpg = readCameraImage(dir / "fake.jpg");
    ASSERT_FALSE(jpg.ok());
    EXPECT_NE(jpg.message().find("fake.jpg"), std::string::npos) << jpg.message();
    auto missing = readCameraImage(dir / "nothing.png");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.message().find("no such image file"), std::string::npos);
}
