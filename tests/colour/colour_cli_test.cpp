// `vitrine color calibrate|apply` end to end (issue 8): profile, report keys, overlay, corrected
// 16-bit sRGB TIFFs with an ICC profile, and loud failures with exit code 2 for every bad input.
#include "test_helpers.h"

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>

using namespace vitrine;
using namespace vitrine::pipeline::colour;

namespace {

std::string quoted(const std::filesystem::path& p) { return "'" + p.string() + "'"; }
std::string vitrineCmd() { return quoted(test::vitrineBinary()); }

nlohmann::json readJson(const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in, nullptr, false);
}

struct Photo {
    std::filesystem::path path;
    test::Mat3 placement;
};

Photo writeChartPhoto(const std::filesystem::path& dir, const std::string& name, double rotation) {
    test::SyntheticScene scene;
    scene.chartToImage = test::chartPlacement(128, 128, 36, rotation, 0.01, -0.01);
    const ImageData img = test::renderChartPhoto(test::colourReference().labD50, {}, scene);
    const auto path = dir / name;
    EXPECT_TRUE(test::writeTestImage(path, img)) << path;
    return {path, scene.chartToImage};
}

} // namespace

TEST(ColourCli, calibrateWritesProfileReportAndOverlayAndApplyCorrectsTheSet) {
    const auto dir = test::scratchDir("colour-cli");
    const Photo chart = writeChartPhoto(dir, "chart.png", 6);
    const Photo other = writeChartPhoto(dir, "frame2.png", -9);
    std::string out;
    const std::string calibrate = vitrineCmd() + " color calibrate " + quoted(chart.path) + " --out " + quoted(dir / "p.json") +
                                  " --corners " + test::cornersArgument(chart.placement) + " --report " +
                                  quoted(dir / "r.json") + " --overlay " + quoted(dir / "overlay.png");
    ASSERT_EQ(test::runCommand(calibrate, &out), 0) << out;
    EXPECT_NE(out.find("leave-one-out mean"), std::string::npos) << out;
    EXPECT_NE(out.find("dark skin"), std::string::npos) << out;

    const auto report = readJson(dir / "r.json");
    ASSERT_TRUE(report.is_object());
    std::set<std::string> keys;
    for (auto it = report.begin(); it != report.end(); ++it) keys.insert(it.key());
    EXPECT_EQ(keys, (std::set<std::string>{"reference", "method", "de00_mean", "de00_max", "de00_loo_mean", "de00_loo_max",
                                           "delta_L_mean", "exposure_error_stops", "patches"}));
    EXPECT_EQ(report["reference"], "xrite2014");
    EXPECT_LE(report["de00_loo_mean"].get<double>(), 1.0);
    EXPECT_LE(report["de00_mean"].get<double>(), report["de00_loo_mean"].get<double>() + 1e-9);
    ASSERT_EQ(report["patches"].size(), 24u);
    EXPECT_TRUE(report["patches"][0].contains("de00"));
    EXPECT_LT(std::abs(report["exposure_error_stops"].get<double>()), 0.1);

    // The profile also records the exposure error of the uncorrected photo (about -0.07 stops for
    // this camera: exposure 0.85 through a 0.92 tone exponent and the channel mixing); the
    // correction must leave less than that.
    const auto profile = readJson(dir / "p.json");
    ASSERT_TRUE(profile.contains("input_exposure_stops"));
    EXPECT_GT(std::abs(profile["input_exposure_stops"].get<double>()), std::abs(report["exposure_error_stops"].get<double>()));

    auto overlay = readImage(dir / "overlay.png");
    ASSERT_TRUE(overlay.ok()) << overlay.message();
    EXPECT_EQ(overlay->width, 256);

    const std::string apply = vitrineCmd() + " color apply --profile " + quoted(dir / "p.json") + " " + quoted(chart.path) +
                              " " + quoted(other.path) + " --out " + quoted(dir / "out");
    ASSERT_EQ(test::runCommand(apply, &out), 0) << out;
    ASSERT_EQ(test::runCommand(apply + "-linear --linear", &out), 0) << out;

    // The other frame, corrected with the chart's profile: its patches match the reference.
    auto in = OIIO::ImageInput::open((dir / "out" / "frame2.tif").string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec spec = in->spec();
    EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT16);
    EXPECT_EQ(spec.nchannels, 3);
    const auto* icc = spec.find_attribute("ICCProfile");
    ASSERT_NE(icc, nullptr) << "no ICC profile embedded";
    EXPECT_GT(icc->type().size(), 400u);
    std::vector<std::uint16_t> px(size_t(spec.width) * spec.height * 3);
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT16, px.data()));
    auto linear = readImage(dir / "out-linear" / "frame2.tif");
    ASSERT_TRUE(linear.ok()) << linear.message();
    const auto ref = test::colourReference();
    double sum = 0;
    for (int k = 0; k < kPatchCount; ++k) {
        const auto c = test::project(other.placement, k % 6, k / 6);
        colour::Vec3 mean{0, 0, 0}, meanLinear{0, 0, 0};
        int n = 0;
        for (int y = int(c[1]) - 4; y <= int(c[1]) + 4; ++y)
            for (int x = int(c[0]) - 4; x <= int(c[0]) + 4; ++x, ++n)
                for (int i = 0; i < 3; ++i) {
                    mean[i] += colour::srgbDecode(px[(size_t(y) * spec.width + x) * 3 + i] / 65535.0);
                    meanLinear[i] += linear->get(x, y, i);
                }
        for (int i = 0; i < 3; ++i) mean[i] /= n, meanLinear[i] /= n;
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(mean[i], meanLinear[i], 2e-4) << "linear and sRGB outputs disagree";
        const double de = colour::deltaE2000(colour::linearSrgbToLabD50(mean), ref.labD50[k]);
        sum += de;
        // Cyan (18) lies outside sRGB: the synthetic camera clipped it before the correction saw it.
        if (k != 17) {
            EXPECT_LT(de, 3.0) << "patch " << k + 1;
        }
    }
    EXPECT_LT(sum / kPatchCount, 1.2) << "mean ΔE00 of the corrected second frame";
}

TEST(ColourCli, failsLoudlyWithExitCode2OnBadInput) {
    const auto dir = test::scratchDir("colour-cli-errors");
    const Photo chart = writeChartPhoto(dir, "chart.png", 0);
    const std::string corners = test::cornersArgument(chart.placement);
    test::writeText(dir / "broken.png", "this is not a PNG file");
    std::string out;
    struct Case {
        std::string args, message;
    };
    const std::string chartArg = quoted(chart.path) + " --out " + quoted(dir / "p.json");
    const auto coffee = std::filesystem::path("/usr/lib/python3/dist-packages/skimage/data/coffee.png");
    std::vector<Case> cases = {
        {"color calibrate " + quoted(dir / "broken.png") + " --out " + quoted(dir / "p.json"), "broken.png"},
        {"color calibrate " + quoted(dir / "missing.png") + " --out " + quoted(dir / "p.json"), "no such image file"},
        {"color calibrate " + chartArg + " --corners 10,10,20,20,30,30", "expected 8"},
        {"color calibrate " + chartArg + " --corners 40,40,200,200,200,40,40,200", "not convex"},
        {"color calibrate " + chartArg + " --corners " + corners + " --reference xrite1999", "unknown reference set"},
        {"color calibrate " + chartArg + " --corners " + corners + " --method cubic", "unknown fit method"},
        {"color calibrate " + quoted(chart.path), "needs --out"},
        {"color apply --profile " + quoted(dir / "broken.png") + " " + quoted(chart.path) + " --out " + quoted(dir / "o"),
         "not a JSON colour profile"},
        {"color frobnicate", "unknown subcommand"},
    };
    // A real photograph without a chart (skimage's coffee cup): the detector must find none. A missing
    // file fails the test; it must not silently drop the case.
    ASSERT_TRUE(test::requireFile(coffee, "python3-skimage"));
    cases.push_back({"color calibrate " + quoted(coffee) + " --out " + quoted(dir / "p.json"), "no ColorChecker"});
    for (const auto& c : cases) {
        EXPECT_EQ(test::runCommand(vitrineCmd() + " " + c.args, &out), 2) << c.args << "\n" << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << c.args << "\n" << out;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "p.json")) << "a failed calibration must not leave a profile";
}

// `vitrine` copied into an unrelated folder and run from another one (no source tree, no data file beside
// it, no environment variable) still finds its ColorChecker reference; --reference-file reads another file
// of the same form, and a missing one is an error naming it.
TEST(ColourCli, aCopiedProgramRunFromElsewhereFindsItsReferenceData) {
    const auto dir = test::scratchDir("colour-cli-copied");
    const auto bin = dir / "bin" / "vitrine", work = dir / "work";
    std::filesystem::create_directories(bin.parent_path());
    std::filesystem::create_directories(work);
    std::filesystem::copy_file(test::vitrineBinary(), bin);
    const Photo chart = writeChartPhoto(dir, "chart.png", 4);
    const std::string calibrate = "cd " + quoted(work) + " && env -u VITRINE_SHARED_DATA " + quoted(bin) + " color calibrate " +
                                  quoted(chart.path) + " --corners " + test::cornersArgument(chart.placement);
    std::string out;
    ASSERT_EQ(test::runCommand(calibrate + " --out p.json", &out), 0) << out;
    EXPECT_NE(out.find("dark skin"), std::string::npos) << out;
    EXPECT_TRUE(std::filesystem::is_regular_file(work / "p.json"));

    test::writeText(dir / "refs.csv", test::readText(test::sharedDataDir() / "colorchecker_refs.csv"));
    EXPECT_EQ(test::runCommand(calibrate + " --out p2.json --reference-file " + quoted(dir / "refs.csv"), &out), 0) << out;
    EXPECT_EQ(test::runCommand(calibrate + " --out p3.json --reference-file " + quoted(dir / "none.csv"), &out), 2) << out;
    EXPECT_NE(out.find("none.csv: cannot open the ColorChecker reference file"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(work / "p3.json"));
}

TEST(ColourCli, maxDe00TurnsAPoorFitIntoExitCode1) {
    const auto dir = test::scratchDir("colour-cli-check");
    const Photo chart = writeChartPhoto(dir, "chart.png", 3);
    std::string out;
    const std::string cmd = vitrineCmd() + " color calibrate " + quoted(chart.path) + " --out " + quoted(dir / "p.json") +
                            " --corners " + test::cornersArgument(chart.placement) + " --method wb --max-de00 1.0";
    EXPECT_EQ(test::runCommand(cmd, &out), 1) << out; // white balance alone cannot reach 1.0 on this camera
    EXPECT_NE(out.find("exceeds"), std::string::npos) << out;
}
