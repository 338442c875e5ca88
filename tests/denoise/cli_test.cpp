// `vitrine denoise` and `vitrine noise` end to end: files in, files out, exit codes.
#include "vitrine/image.h"
#include "vitrine/pipeline/denoise/tiff_output.h"

#include "denoise_test_util.h"
#include "testsupport.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

using namespace vitrine;
using namespace vitrine::test::denoise;
namespace fs = std::filesystem;

namespace {

int runVitrine(const std::string& args, std::string* output = nullptr) {
    std::string out;
    const int rc = test::runCommand(vitrineBin().string() + " " + args + " 2>&1", &out);
    if (output) *output = out;
    return rc;
}

ImageData toU16(const ImageData& f) {
    ImageData out(f.width, f.height, f.channels, PixelType::U16);
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x)
            for (int c = 0; c < f.channels; ++c) out.set(x, y, c, f.get(x, y, c));
    return out;
}

} // namespace

TEST(DenoiseCli, writesSixteenBitTiffsThatAreCleanerThanTheInput) {
    const fs::path dir = scratch("cli_denoise");
    auto img = readImage(skimageImage("astronaut"));
    ASSERT_TRUE(img.ok()) << img.message();
    const ImageData clean = cropFloat(*img, 200, 60, 96, 96, 3);
    const ImageData noisy = toU16(addGaussianNoise(clean, 15.0, 31u));
    ASSERT_TRUE(vitrine::pipeline::denoise::writeTiff(dir / "in.tif", noisy).ok());
    std::string out;
    ASSERT_EQ(runVitrine("denoise " + (dir / "in.tif").string() + " --out " + (dir / "out").string() + " --sigma 15 --threads 2", &out), 0) << out;
    EXPECT_NE(out.find("profile medium"), std::string::npos) << out;
    auto result = readImage(dir / "out" / "in.tif");
    ASSERT_TRUE(result.ok()) << result.message();
    EXPECT_EQ(result->type, PixelType::U16);
    EXPECT_EQ(result->width, 96);
    EXPECT_GE(psnrDb(*result, clean) - psnrDb(noisy, clean), 5.0);
    // No temporary file is left beside the output: the TIFF and the folder's manifest (output_folder.h).
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir / "out")) files += e.is_regular_file() && e.path().filename() != ".vitrine-package";
    EXPECT_EQ(files, 1);
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / ".vitrine-package"));

    // --sigma auto estimates and says so.
    ASSERT_EQ(runVitrine("denoise " + (dir / "in.tif").string() + " --out " + (dir / "auto").string(), &out), 0) << out;
    EXPECT_NE(out.find("estimated"), std::string::npos) << out;
}

TEST(DenoiseCli, badArgumentsAndInputsExitTwoWithAMessage) {
    const fs::path dir = scratch("cli_denoise_bad");
    std::string out;
    EXPECT_EQ(runVitrine("denoise --out " + dir.string(), &out), 2);
    EXPECT_NE(out.find("no input"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("denoise x.png", &out), 2);
    EXPECT_NE(out.find("--out"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("denoise x.png --out " + dir.string() + " --sigma nan", &out), 2);
    EXPECT_EQ(runVitrine("denoise x.png --out " + dir.string() + " --sigma 300", &out), 2);
    EXPECT_NE(out.find("0..255"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("denoise x.png --out " + dir.string() + " --profile extreme", &out), 2);
    EXPECT_EQ(runVitrine("denoise " + (dir / "missing.png").string() + " --out " + dir.string(), &out), 2);
    EXPECT_NE(out.find("missing.png"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("denoise a/x.png b/x.png --out " + dir.string(), &out), 2);
    EXPECT_NE(out.find("x.tif"), std::string::npos) << out;
}

TEST(NoiseCli, chartReportHasTheMeasuredSigma) {
    const fs::path dir = scratch("cli_noise");
    const SyntheticChart chart = makeChart(64, 56, 0.5, 0.6);
    ASSERT_TRUE(vitrine::pipeline::denoise::writeTiff(dir / "chart.tif", toU16(addGaussianNoise(chart.clean, 4.0, 41u))).ok());
    std::ostringstream corners;
    for (int i : {0, 5, 23, 18}) corners << (i ? "," : "") << chart.centre(i)[0] + 0.5 << "," << chart.centre(i)[1] + 0.5;
    std::string out;
    ASSERT_EQ(runVitrine("noise " + (dir / "chart.tif").string() + " --corners " + corners.str() + " --report " +
                          (dir / "noise.json").string(), &out), 0) << out;
    std::ifstream f(dir / "noise.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_NEAR(j["sigma_estimate"].get<double>(), 4.0, 0.4);
    for (const auto& p : j["patches"]) EXPECT_NEAR(p["rms"]["G"].get<double>(), 4.0, 0.4) << p["name"];
    EXPECT_TRUE(j["snr_db"].contains("neutral 6.5"));
    EXPECT_TRUE(j["noise_percent"].contains("Y"));

    EXPECT_NEAR(j["sigma_chart"].get<double>(), 4.0, 0.4);

    // The report drives the denoiser: sigma from the chart, profile from SNR_BW (Y).
    ASSERT_EQ(runVitrine("denoise " + (dir / "chart.tif").string() + " --out " + (dir / "out").string() + " --noise-report " +
                             (dir / "noise.json").string(), &out), 0) << out;
    EXPECT_NE(out.find("noise.json"), std::string::npos) << out;
    EXPECT_NE(out.find("profile low"), std::string::npos) << out; // SNR_BW ~ 30 dB at sigma 4
    EXPECT_TRUE(fs::exists(dir / "out" / "chart.tif"));
    test::writeText(dir / "bad.json", "{\"chart\": true, \"sigma_chart\": \"x\"}");
    EXPECT_EQ(runVitrine("denoise " + (dir / "chart.tif").string() + " --out " + (dir / "out").string() + " --noise-report " +
                             (dir / "bad.json").string(), &out), 2);
    EXPECT_NE(out.find("sigma_chart"), std::string::npos) << out;

    EXPECT_EQ(runVitrine("noise " + (dir / "chart.tif").string() + " --corners 1,2,3", &out), 2);
    EXPECT_EQ(runVitrine("noise " + (dir / "chart.tif").string() + " --corners 0,0,1e6,0,1e6,1e6,0,1e6", &out), 2);
    EXPECT_EQ(runVitrine("noise", &out), 2);
}
