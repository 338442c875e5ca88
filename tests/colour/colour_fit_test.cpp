// The fit on synthetic chart photographs (issue 8, "Quality"): the leave-one-out mean ΔE00 after
// correction must be at most 1.0 for a camera with every defect the issue lists.
#include "test_helpers.h"

#include "vitrine/pipeline/colour/calibrate.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::pipeline::colour;

namespace {

ChartReference reference() { return test::colourReference(); }
LinearImage decode(const ImageData& img) { return test::decodeSrgb(img); }
ChartCorners truthCorners(const test::Mat3& h) { return test::truthCorners(h); }

} // namespace

TEST(ColourFit, linearCameraIsRecoveredExactlyByTheLinearModel) {
    // A camera that is a pure 3x3 of XYZ: the linear model must reproduce every patch, also when
    // each patch is predicted by a fit that never saw it.
    const auto ref = reference();
    const double mix[9] = {0.6, 0.3, 0.1, 0.2, 0.7, 0.1, 0.05, 0.15, 0.8};
    std::array<colour::Vec3, kPatchCount> cam;
    std::array<bool, kPatchCount> use;
    for (int k = 0; k < kPatchCount; ++k) {
        const auto s = colour::labD50ToLinearSrgb(ref.labD50[k]);
        for (int i = 0; i < 3; ++i) cam[k][i] = 0.7 * (mix[3 * i] * s[0] + mix[3 * i + 1] * s[1] + mix[3 * i + 2] * s[2]);
        use[k] = true;
    }
    FitSettings fs;
    fs.method = FitMethod::Linear;
    auto fit = fitColourModel(cam, use, ref, fs);
    ASSERT_TRUE(fit.ok()) << fit.message();
    EXPECT_LT(fit->score.trainMax, 0.01);
    EXPECT_LT(fit->score.looMax, 0.01);
}

TEST(ColourFit, syntheticPhoneCameraIsCorrectedToUnderOneDeltaE00LeaveOneOut) {
    const auto ref = reference();
    test::SyntheticCamera cam;
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, 8, 0.01, -0.015);
    const ImageData photo = test::renderChartPhoto(ref.labD50, cam, scene);
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    s.corners = truthCorners(scene.chartToImage);
    auto cal = calibrateChart(decode(photo), s);
    ASSERT_TRUE(cal.ok()) << cal.message();
    const auto& r = cal->report;
    for (const auto& m : r.scores)
        std::printf("  %-10s tone %d LOO mean %.3f max %.3f | train mean %.3f max %.3f\n", fitMethodName(m.method).c_str(),
                    int(m.tone), m.looMean, m.looMax, m.trainMean, m.trainMax);
    std::printf("chosen %s: LOO mean %.3f max %.3f, train mean %.3f, |dL| %.3f, exposure %.3f stops\n", r.method.c_str(),
                r.de00LooMean, r.de00LooMax, r.de00Mean, r.deltaLMean, r.exposureErrorStops);
    EXPECT_LE(r.de00LooMean, 1.0);
    // The choice is by leave-one-out error: no other method tried has a lower LOO mean.
    for (const auto& m : r.scores) EXPECT_GE(m.looMean, r.de00LooMean - 1e-12) << fitMethodName(m.method);
    // Uncorrected (white balance only) must be clearly worse, or the test would not measure anything.
    for (const auto& m : r.scores)
        if (m.method == FitMethod::WhiteBalance && !m.tone) {
            EXPECT_GT(m.looMean, 3.0);
        }
    EXPECT_EQ(r.reference, "xrite2014");
}

TEST(ColourFit, aNonLinearSaturationBoostIsLeftToTheModelThatPredictsItBest) {
    // A "vivid" phone pushes chroma on the encoded values: not a 3x3 of linear light. The 3x3 must
    // then lose on leave-one-out, and the chosen model must still meet the target.
    const auto ref = reference();
    test::SyntheticCamera cam;
    cam.encodedSaturation = 1.25;
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, -4, 0.01, 0.01);
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    s.corners = truthCorners(scene.chartToImage);
    auto cal = calibrateChart(decode(test::renderChartPhoto(ref.labD50, cam, scene)), s);
    ASSERT_TRUE(cal.ok()) << cal.message();
    const auto& r = cal->report;
    double linearLoo = 1e9;
    for (const auto& m : r.scores)
        if (m.method == FitMethod::Linear) linearLoo = std::min(linearLoo, m.looMean);
    std::printf("chosen %s: LOO mean %.3f max %.3f; best linear LOO mean %.3f\n", r.method.c_str(), r.de00LooMean,
                r.de00LooMax, linearLoo);
    EXPECT_NE(r.method.rfind("linear", 0), 0u) << r.method;
    EXPECT_LT(r.de00LooMean, linearLoo - 0.2);
    EXPECT_LE(r.de00LooMean, 1.0);
}
