// Automatic chart detection (issue 8): a chart filling ~10 % of the frame, rotated, in perspective,
// under a colour cast, found with no help and labelled in the right orientation.
#include "test_helpers.h"

#include "vitrine/pipeline/colour/chart_detect.h"

#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::pipeline::colour;

namespace {

// The chart's outer frame is 6.24 x 4.24 pitches (synthetic_chart.cpp), so its area is 26.5 pitch^2.
double pitchForFraction(int w, int h, double fraction) { return std::sqrt(fraction * w * h / 26.46); }

void expectFoundAt(const LinearImage& img, const test::Mat3& placement, double pitch) {
    DetectSettings ds;
    ds.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    auto d = detectChartDetailed(img, ds);
    ASSERT_TRUE(d.ok()) << d.message();
    const auto truth = test::truthCorners(placement);
    for (int i = 0; i < 4; ++i) {
        const double err = std::hypot(d->corners[i].x - truth[i].x, d->corners[i].y - truth[i].y);
        std::printf("corner %d: found (%.1f, %.1f), true (%.1f, %.1f): %.2f px = %.3f pitch\n", i + 1, d->corners[i].x,
                    d->corners[i].y, truth[i].x, truth[i].y, err, err / pitch);
        // A tenth of a pitch (the refinement reaches ~0.04) keeps every sample square well inside its patch.
        EXPECT_LT(err, 0.1 * pitch) << "corner " << i + 1;
    }
}

} // namespace

TEST(ColourDetect, findsARotatedTiltedChartUnderAColourCastAtTenPercentOfTheFrame) {
    const int w = 640, h = 480;
    const double pitch = pitchForFraction(w, h, 0.10);
    test::SyntheticCamera cam;
    cam.whiteBalanceError = {1.25, 1.0, 0.7}; // a strong warm cast
    test::SyntheticScene scene;
    scene.width = w, scene.height = h;
    scene.background = {0.25, 0.2, 0.15};
    scene.chartToImage = test::chartPlacement(380, 210, pitch, 27, 0.025, -0.02);
    const LinearImage img = test::decodeSrgb(test::renderChartPhoto(test::colourReference().labD50, cam, scene));
    expectFoundAt(img, scene.chartToImage, pitch);
    // And the whole calibration from the detected chart meets the quality target.
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    auto cal = calibrateChart(img, s);
    ASSERT_TRUE(cal.ok()) << cal.message();
    EXPECT_EQ(cal->report.chart, "detected");
    EXPECT_LE(cal->report.de00LooMean, 1.0);
}

TEST(ColourDetect, labelsAnUpsideDownChartFromItsColours) {
    const int w = 480, h = 360;
    const double pitch = pitchForFraction(w, h, 0.14);
    test::SyntheticScene scene;
    scene.width = w, scene.height = h;
    scene.chartToImage = test::chartPlacement(230, 190, pitch, 168, -0.015, 0.02);
    const LinearImage img = test::decodeSrgb(test::renderChartPhoto(test::colourReference().labD50, {}, scene));
    expectFoundAt(img, scene.chartToImage, pitch);
}

TEST(ColourDetect, reportsNoChartInAPhotoWithoutOne) {
    // A synthetic frame with the backdrop only (texture, vignetting, noise): nothing to find.
    test::SyntheticScene scene;
    scene.width = 320, scene.height = 240;
    scene.chartToImage = test::chartPlacement(5000, 5000, 10, 0);
    const LinearImage img = test::decodeSrgb(test::renderChartPhoto(test::colourReference().labD50, {}, scene));
    auto d = detectChartDetailed(img);
    ASSERT_FALSE(d.ok());
    EXPECT_NE(d.message().find("no ColorChecker found"), std::string::npos) << d.message();
}
