// The bundled sample (assets/turntable/, made by scripts/make-sample-photos.sh): the photo set that
// scripts/sample.sh hands to `vitrine process`. Fast (headers, one chart detection, the markers of 16 views): it
// catches a commit that loses, truncates or replaces photos, not whether the set still reconstructs (the
// suite `Process` proves that on a set made the same way).
#include "testsupport.h"

#include "vitrine/pipeline/colour/camera_image.h"
#include "vitrine/pipeline/colour/chart_detect.h"
#include "vitrine/pipeline/reconstruct/markers.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <set>

namespace vitrine {
namespace {

namespace fs = std::filesystem;

// What make_sample_photos wrote (its defaults; assets/turntable/README.md): two rings of 8 views and the chart.
constexpr int kPhotos = 16, kWidth = 480, kHeight = 360;
constexpr std::uintmax_t kMaxBytes = 15u << 20; // the bound for the committed set

fs::path sampleDir() { return test::sourceDir() / "assets" / "turntable"; }

TEST(SamplePhotos, theCommittedSetHasItsPhotosAtTheirSizeAndTheChartShot) {
    const fs::path dir = sampleDir();
    ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing: scripts/make-sample-photos.sh makes it";
    ASSERT_TRUE(fs::is_regular_file(dir / "README.md")) << dir / "README.md";
    std::set<std::string> photos;
    std::uintmax_t bytes = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name == "README.md") continue;
        ASSERT_TRUE(e.path().extension() == ".jpg") << e.path() << ": only the JPEG photos and README.md belong there";
        bytes += fs::file_size(e.path());
        if (name != "chart.jpg") photos.insert(name);
        auto in = OIIO::ImageInput::open(e.path().string());
        ASSERT_TRUE(in) << e.path() << ": " << OIIO::geterror();
        EXPECT_STREQ(in->format_name(), "jpeg") << e.path();
        EXPECT_EQ(in->spec().width, kWidth) << e.path();
        EXPECT_EQ(in->spec().height, kHeight) << e.path();
        EXPECT_EQ(in->spec().nchannels, 3) << e.path();
    }
    EXPECT_EQ(photos.size(), size_t(kPhotos));
    for (int i = 0; i < kPhotos; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "photo_%03d.jpg", i);
        EXPECT_TRUE(photos.count(name)) << dir / name << " is missing";
    }
    EXPECT_LT(bytes, kMaxBytes) << dir;
}

// The chart shot is a ColorChecker that the detector finds (what `vitrine process` looks for), and every view
// shows some of the turntable's markers, all eight between them (the scale in mm and the frame).
TEST(SamplePhotos, theChartIsFoundAndTheViewsShowTheMarkers) {
    const fs::path chart = sampleDir() / "chart.jpg";
    auto img = pipeline::colour::readCameraImage(chart);
    ASSERT_TRUE(img.ok()) << img.message();
    auto found = pipeline::colour::detectChartDetailed(img->image);
    ASSERT_TRUE(found.ok()) << chart << ": " << found.message();
    EXPECT_LT(found->fitDe00, 3.0) << chart;

    auto dict = pipeline::reconstruct::arucoDictionary("4X4_50");
    ASSERT_TRUE(dict.ok()) << dict.message();
    std::set<int> ids;
    for (int i = 0; i < kPhotos; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "photo_%03d.jpg", i);
        const fs::path view = sampleDir() / name;
        auto markers = pipeline::reconstruct::detectArucoMarkers(view, *dict);
        ASSERT_TRUE(markers.ok()) << markers.message();
        EXPECT_GE(markers->size(), 1u) << view << " shows no marker";
        for (const auto& m : *markers) ids.insert(m.id);
    }
    EXPECT_EQ(ids, (std::set<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

} // namespace
} // namespace vitrine
