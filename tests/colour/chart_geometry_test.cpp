// Chart geometry from four corners and robust patch sampling (issue 8, "Finding the chart").
#include "test_helpers.h"

#include "vitrine/pipeline/colour/chart_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::pipeline::colour;

TEST(ColourChart, homographyPutsEveryPatchCentreWhereThePerspectivePhotoHasIt) {
    const test::Mat3 h = test::chartPlacement(300, 200, 40, 23, 0.03, -0.02);
    auto H = chartHomography(test::truthCorners(h), 600, 400);
    ASSERT_TRUE(H.ok()) << H.message();
    const auto centres = patchCentres(*H);
    for (int k = 0; k < kPatchCount; ++k) {
        const auto t = test::project(h, k % 6, k / 6);
        EXPECT_NEAR(centres[k].x, t[0], 1e-6) << "patch " << k + 1;
        EXPECT_NEAR(centres[k].y, t[1], 1e-6) << "patch " << k + 1;
    }
}

TEST(ColourChart, trimmedMeanRecoversPatchColourDespiteNoiseAndHotPixels) {
    const auto ref = test::colourReference();
    test::SyntheticCamera cam;
    cam.mixing = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    cam.whiteBalanceError = {1, 1, 1};
    cam.exposure = 1.0, cam.p3Boost = false, cam.toneExponent = 1.0, cam.vignetting = 0, cam.noise = 0.01;
    cam.sixteenBit = true;
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, -12);
    ImageData photo = test::renderChartPhoto(ref.labD50, cam, scene);
    // 3 % of the pixels of every patch become hot or dead (dust, defects).
    for (int y = 0; y < photo.height; ++y)
        for (int x = 0; x < photo.width; ++x)
            if ((x * 7919 + y * 104729) % 33 == 0)
                for (int c = 0; c < 3; ++c) photo.set(x, y, c, (x + y) % 2 ? 1.0f : 0.0f);
    const LinearImage img = test::decodeSrgb(photo);
    auto H = chartHomography(test::truthCorners(scene.chartToImage), img.width, img.height);
    ASSERT_TRUE(H.ok()) << H.message();
    auto samples = samplePatches(img, *H);
    ASSERT_TRUE(samples.ok()) << samples.message();
    for (int k = 0; k < kPatchCount; ++k) {
        const auto lab = colour::linearSrgbToLabD50((*samples)[k].rgb);
        // The expected colour is the reference clipped to the sRGB gamut (cyan lies outside it), as
        // the renderer writes it. Encoded noise of 0.01 averaged over ~200 pixels, the outliers
        // trimmed: within 0.5 ΔE00.
        auto clipped = colour::labD50ToLinearSrgb(ref.labD50[k]);
        for (double& v : clipped) v = std::clamp(v, 0.0, 1.0);
        EXPECT_LT(colour::deltaE2000(lab, colour::linearSrgbToLabD50(clipped)), 0.5) << "patch " << k + 1;
        EXPECT_GT((*samples)[k].pixels, 150);
    }
    EXPECT_TRUE(checkNeutralRow(*samples).ok());
}

TEST(ColourChart, flagsGlareOnOnePatchAndSaturationOfAnOverexposedWhite) {
    const auto ref = test::colourReference();
    test::SyntheticCamera cam;
    cam.whiteBalanceError = {1, 1, 1};
    cam.p3Boost = false;
    cam.exposure = 1.2; // the white patch clips, the others do not
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, 5);
    scene.glarePatch = 8; // moderate red
    const LinearImage img = test::decodeSrgb(test::renderChartPhoto(ref.labD50, cam, scene));
    auto H = chartHomography(test::truthCorners(scene.chartToImage), img.width, img.height);
    ASSERT_TRUE(H.ok());
    auto samples = samplePatches(img, *H);
    ASSERT_TRUE(samples.ok()) << samples.message();
    int flagged = 0;
    for (int k = 0; k < kPatchCount; ++k) {
        flagged += (*samples)[k].glare || (*samples)[k].saturated;
        if ((*samples)[k].glare || (*samples)[k].saturated)
            std::printf("patch %d: glare %d saturated %d spread %.3f\n", k + 1, int((*samples)[k].glare),
                        int((*samples)[k].saturated), (*samples)[k].spread);
    }
    EXPECT_TRUE((*samples)[8].glare);
    EXPECT_TRUE((*samples)[kWhitePatch].saturated);
    EXPECT_LE(flagged, 3) << "only the glare patch, white (and at most one more bright patch) are flagged";
    // The calibration leaves the flagged patches out and still meets the target on the rest.
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    s.corners = test::truthCorners(scene.chartToImage);
    auto cal = calibrateChart(img, s);
    ASSERT_TRUE(cal.ok()) << cal.message();
    EXPECT_FALSE(cal->report.patches[8].used);
    EXPECT_FALSE(cal->report.patches[kWhitePatch].used);
    EXPECT_LE(cal->report.de00LooMean, 1.0);
}

TEST(ColourChart, rejectsCornersThatAreNotAChart) {
    const auto good = test::truthCorners(test::chartPlacement(128, 128, 36, 0));
    auto crossed = good;
    std::swap(crossed[1], crossed[2]); // dark skin, black, bluish green, white: self-intersecting
    auto r = chartHomography(crossed, 256, 256);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("not convex"), std::string::npos) << r.message();
    auto outside = good;
    outside[2].x = 400;
    r = chartHomography(outside, 256, 256);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("outside"), std::string::npos) << r.message();
    ChartCorners tiny{{{10, 10}, {15, 10}, {15, 13}, {10, 13}}};
    r = chartHomography(tiny, 256, 256);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("too small"), std::string::npos) << r.message();
    auto nan = good;
    nan[0].x = std::nan("");
    EXPECT_FALSE(chartHomography(nan, 256, 256).ok());
}

TEST(ColourChart, cornersInTheWrongOrderAreCaughtByTheNeutralRow) {
    // Rotated by 180 degrees (black, white, dark skin, bluish green): a convex quadrilateral, but the
    // bottom row then holds the first row's colours.
    const auto ref = test::colourReference();
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, 0);
    const LinearImage img = test::decodeSrgb(test::renderChartPhoto(ref.labD50, {}, scene));
    const auto t = test::truthCorners(scene.chartToImage);
    CalibrateSettings s;
    s.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    s.corners = ChartCorners{t[2], t[3], t[0], t[1]};
    auto cal = calibrateChart(img, s);
    ASSERT_FALSE(cal.ok());
    EXPECT_NE(cal.message().find("corner order"), std::string::npos) << cal.message();
}

TEST(ColourReference, loadsEachSetAndRejectsUnknownNamesAndMissingFiles) {
    const auto csv = test::sharedDataDir() / "colorchecker_refs.csv";
    auto a = loadReference(ReferenceSet::XRite2014, csv);
    auto b = loadReference(ReferenceSet::XRite2005, csv);
    auto c = loadReference(ReferenceSet::BabelColor, csv);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    EXPECT_NEAR(a->labD50[kWhitePatch][0], 95.19, 1e-9);
    EXPECT_NEAR(b->labD50[kWhitePatch][0], 96.539, 1e-9);
    EXPECT_NEAR(c->labD50[0][0], 38.44, 1e-9);
    EXPECT_EQ(a->patchNames[kBlackPatch], "black 2 (1.5 D)");
    EXPECT_EQ(c->name, "babelcolor");
    EXPECT_FALSE(parseReferenceSet("xrite2010").ok());
    auto missing = loadReference(ReferenceSet::XRite2014, test::outputDir() / "no-such.csv");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.message().find("no-such.csv"), std::string::npos);
    const auto dir = test::scratchDir("colour-bad-csv");
    test::writeText(dir / "bad.csv", "name,L,a,b,source\n\"dark skin\",nan,1,2,X-Rite_after_Nov2014_D50\n");
    auto bad = loadReference(ReferenceSet::XRite2014, dir / "bad.csv");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.message().find("not a finite number"), std::string::npos) << bad.message();
}

// The program carries data/colour/colorchecker_refs.csv compiled in (pipeline/colour/deps.cmake), so an
// installed or copied `vitrine` needs no data file: the built-in copy must be that file, byte for byte,
// and an empty path (every Settings' default) must read it.
TEST(ColourReference, theBuiltInCopyIsTheRepositoryFileAndTheDefault) {
    const auto csv = test::sharedDataDir() / "colorchecker_refs.csv";
    EXPECT_EQ(std::string(builtInReferenceCsv()), test::readText(csv));
    for (auto set : {ReferenceSet::XRite2014, ReferenceSet::XRite2005, ReferenceSet::BabelColor}) {
        auto builtIn = loadReference(set), file = loadReference(set, csv);
        ASSERT_TRUE(builtIn.ok() && file.ok()) << (builtIn ? "" : builtIn.message());
        EXPECT_EQ(builtIn->labD50, file->labD50);
        EXPECT_EQ(builtIn->patchNames, file->patchNames);
        EXPECT_EQ(builtIn->source, file->source);
    }
    EXPECT_TRUE(CalibrateSettings{}.referenceCsv.empty());
}
