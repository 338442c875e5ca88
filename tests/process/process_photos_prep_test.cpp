// The photographs' first stage of `vitrine process PHOTOS...` (pipeline/process/photos.h, preparePhotos), on
// small synthetic shots (tests/colour/synthetic_chart.h) through a camera with a warm cast and channel
// mixing: a grey card photographed with noise, and one ColorChecker shot among the photos. Fast: no
// reconstruction.
#include "synthetic_chart.h"
#include "testsupport.h"

#include "vitrine/image.h"
#include "vitrine/pipeline/colour/reference.h"
#include "vitrine/pipeline/denoise/noise.h"
#include "vitrine/pipeline/process/photos.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace vitrine {
namespace {

namespace fs = std::filesystem;
namespace pp = pipeline::process;

bool writePng(const fs::path& path, const ImageData& img) {
    auto out = OIIO::ImageOutput::create("png");
    if (!out) return false;
    const OIIO::ImageSpec spec(img.width, img.height, img.channels, OIIO::TypeDesc::UINT8);
    return out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, img.bytes.data()) && out->close();
}

const std::array<colour::Vec3, 24>& labD50() {
    static const auto ref = pipeline::colour::loadReference(pipeline::colour::ReferenceSet::XRite2014, test::sharedDataDir() / "colorchecker_refs.csv");
    static const std::array<colour::Vec3, 24> none{};
    EXPECT_TRUE(ref.ok()) << (ref ? "" : ref.message());
    return ref ? ref->labD50 : none;
}

// The same camera for every shot (synthetic_chart.h's default: channel mixing, a warm cast, a P3 boost, a
// tone curve), with `noise` in encoded units.
test::SyntheticCamera camera(double noise, std::uint32_t seed) {
    test::SyntheticCamera cam;
    cam.noise = noise;
    cam.seed = seed;
    cam.vignetting = 0; // a flat card: its mean colour is the card's
    return cam;
}

// A mid-grey card filling the frame (the chart placed far outside it).
ImageData greyCard(double noise, std::uint32_t seed) {
    test::SyntheticScene scene;
    scene.width = 160, scene.height = 120;
    scene.background = {0.18, 0.18, 0.18};
    scene.chartToImage = test::chartPlacement(5000, 5000, 10, 0);
    return test::renderChartPhoto(labD50(), camera(noise, seed), scene);
}

ImageData chartShot(double noise) {
    test::SyntheticScene scene;
    scene.width = 320, scene.height = 240;
    scene.chartToImage = test::chartPlacement(160, 120, std::sqrt(0.15 * 320 * 240 / 26.46), 6, 0.01, 0.0);
    return test::renderChartPhoto(labD50(), camera(noise, 99), scene);
}

// Mean of each channel of an image, as stored (0..1).
glm::dvec3 meanRgb(const ImageData& img) {
    glm::dvec3 s(0.0);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) s += glm::dvec3(img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2));
    return s / double(img.width * img.height);
}

pp::PhotoSettings settings() {
    pp::PhotoSettings s;
    s.calibrate.referenceCsv = test::sharedDataDir() / "colorchecker_refs.csv";
    return s;
}

TEST(ProcessPhotosPrep, findsTheChartCalibratesDenoisesAndCorrectsTheViews) {
    const auto dir = test::scratchDir("process_prep");
    std::vector<fs::path> photos;
    for (int i = 0; i < 4; ++i) {
        photos.push_back(dir / "in" / ("card_" + std::to_string(i) + ".png"));
        fs::create_directories(photos.back().parent_path());
        ASSERT_TRUE(writePng(photos.back(), greyCard(0.03, std::uint32_t(i + 1)))); // 0.03 encoded = 7.6 codes
    }
    photos.insert(photos.begin() + 2, dir / "in" / "chart.png");
    ASSERT_TRUE(writePng(photos[2], chartShot(0.004)));

    std::vector<std::string> warnings;
    pp::Callbacks cb;
    cb.warn = [&](const std::string& m) { warnings.push_back(m); };
    auto r = pp::preparePhotos(photos, dir / "stage", settings(), cb);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    EXPECT_TRUE(r->calibrated);
    ASSERT_EQ(r->chartPhotos.size(), 1u);
    EXPECT_EQ(r->chartPhotos[0].filename(), "chart.png");
    ASSERT_EQ(r->corrected.size(), 4u); // the chart shot is not a view
    for (const auto& s : r->sources) EXPECT_NE(s.filename(), "chart.png");
    EXPECT_GT(r->sigmaMedian, 5.0);
    EXPECT_TRUE(r->denoised);
    EXPECT_TRUE(fs::is_regular_file(dir / "stage" / "pictures" / "chart.png"));

    for (size_t i = 0; i < r->corrected.size(); ++i) {
        auto before = readImage(r->sources[i]);
        auto after = readImage(r->corrected[i]);
        ASSERT_TRUE(before.ok() && after.ok());
        EXPECT_EQ(after->type, PixelType::U8);
        EXPECT_EQ(after->width, before->width);
        // The warm cast is gone: the grey card comes out grey (within 2 % of its green), which it was not.
        const glm::dvec3 b = meanRgb(*before), a = meanRgb(*after);
        std::printf("%s: mean RGB before %.3f %.3f %.3f, after %.3f %.3f %.3f\n", r->sources[i].filename().c_str(), b.x, b.y, b.z, a.x, a.y, a.z);
        EXPECT_GT(std::abs(b.x - b.z) / b.y, 0.1);
        EXPECT_LT(std::abs(a.x - a.y) / a.y, 0.02);
        EXPECT_LT(std::abs(a.z - a.y) / a.y, 0.02);
        // 0.18 linear is sRGB 0.461: the exposure is corrected too (within 3 codes).
        EXPECT_NEAR(a.y, 0.461, 3.0 / 255);
        // And denoised: a third of the noise or less is left.
        auto sb = pipeline::denoise::estimateNoiseSigma(*before), sa = pipeline::denoise::estimateNoiseSigma(*after);
        ASSERT_TRUE(sb.ok() && sa.ok());
        EXPECT_LT(*sa, *sb / 3) << "noise " << *sb << " -> " << *sa;
    }
    ASSERT_EQ(r->sections.size(), 2u);
    const auto colourJson = nlohmann::json::parse(r->sections[0].second);
    EXPECT_EQ(r->sections[0].first, "colour");
    EXPECT_TRUE(colourJson["calibrated"].get<bool>());
    EXPECT_LT(colourJson["calibration"]["de00_mean"].get<double>(), 2.0);
    const auto noiseJson = nlohmann::json::parse(r->sections[1].second);
    EXPECT_EQ(r->sections[1].first, "noise");
    EXPECT_TRUE(noiseJson["denoised"].get<bool>());
    EXPECT_EQ(noiseJson["photos"].size(), 4u);
    EXPECT_TRUE(noiseJson["chart"].is_object()); // the chart's own noise figures (seed Eq. 3 and 6)
}

TEST(ProcessPhotosPrep, withoutAChartTheViewsGoOnUncorrectedAndItIsSaid) {
    const auto dir = test::scratchDir("process_prep_nochart");
    std::vector<fs::path> photos;
    for (int i = 0; i < 3; ++i) {
        photos.push_back(dir / "in" / ("card_" + std::to_string(i) + ".png"));
        fs::create_directories(photos.back().parent_path());
        ASSERT_TRUE(writePng(photos.back(), greyCard(0.004, std::uint32_t(i + 1))));
    }
    std::vector<std::string> warnings;
    pp::Callbacks cb;
    cb.warn = [&](const std::string& m) { warnings.push_back(m); };
    auto s = settings();
    s.denoise = pp::DenoiseMode::Auto;
    auto r = pp::preparePhotos(photos, dir / "stage", s, cb);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_FALSE(r->calibrated);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("no ColorChecker found"), std::string::npos) << warnings[0];
    EXPECT_FALSE(r->denoised); // 0.004 encoded is about 1 code: under the threshold
    EXPECT_LT(r->sigmaMedian, s.denoiseAboveSigma);
    ASSERT_EQ(r->corrected.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
        auto before = readImage(photos[i]), after = readImage(r->corrected[i]);
        ASSERT_TRUE(before.ok() && after.ok());
        double maxDiff = 0;
        for (size_t k = 0; k < before->bytes.size(); ++k) maxDiff = std::max(maxDiff, std::abs(double(before->bytes[k]) - double(after->bytes[k])));
        EXPECT_LE(maxDiff, 1.0); // as they were (the sRGB round trip through float)
    }
    EXPECT_FALSE(nlohmann::json::parse(r->sections[0].second)["calibrated"].get<bool>());
}

TEST(ProcessPhotosPrep, refusesAChartImageWithoutAChartAndTwoPhotosOfOneName) {
    const auto dir = test::scratchDir("process_prep_bad");
    fs::create_directories(dir / "a");
    fs::create_directories(dir / "b");
    ASSERT_TRUE(writePng(dir / "a" / "card.png", greyCard(0.004, 1)));
    ASSERT_TRUE(writePng(dir / "b" / "card.png", greyCard(0.004, 2)));
    auto s = settings();
    s.chart = dir / "a" / "card.png";
    auto r = pp::preparePhotos({dir / "b" / "card.png"}, dir / "stage", s);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("a/card.png"), std::string::npos) << r.message();
    auto twice = pp::preparePhotos({dir / "a" / "card.png", dir / "b" / "card.png"}, dir / "stage2", settings());
    ASSERT_FALSE(twice.ok());
    EXPECT_NE(twice.message().find("same name"), std::string::npos) << twice.message();
}

} // namespace
} // namespace vitrine
