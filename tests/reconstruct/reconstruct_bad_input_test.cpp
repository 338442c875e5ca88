// Bad input to the reconstruction, each refused with one clear message (and exit code 2 at the CLI):
// too few photos, an unreadable photo, photos of different sizes, a set that does not register, COLMAP
// missing, an --out that is in use. The photos here are written directly (no renderer), so these run in
// seconds; the set that does not register is independent random noise, which SIFT finds features in
// but no two photos share a geometry.
#include "testsupport.h"

#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <random>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

fs::path noiseJpeg(const fs::path& path, int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(0, 255);
    // Blocky noise (4x4 px cells) so that SIFT finds many features at the first octaves.
    std::vector<std::uint8_t> px(size_t(w) * h * 3);
    std::vector<std::uint8_t> cells(size_t((w + 3) / 4) * ((h + 3) / 4) * 3);
    for (auto& c : cells) c = std::uint8_t(u(rng));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) px[(size_t(y) * w + x) * 3 + c] = cells[((size_t(y / 4) * ((w + 3) / 4)) + x / 4) * 3 + c];
    auto out = OIIO::ImageOutput::create(path.string());
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close()) << path;
    return path;
}

rc::ReconstructSettings fastSettings() {
    rc::ReconstructSettings s;
    s.colmap.threads = 2;
    s.maxFeatures = 1000;
    return s;
}

TEST(ReconstructBadInput, TooFewPhotos) {
    const auto dir = scratchDir("rc_few");
    const std::vector<fs::path> photos{noiseJpeg(dir / "a.jpg", 200, 150, 1), noiseJpeg(dir / "b.jpg", 200, 150, 2)};
    auto r = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("2 photo(s) given; structure from motion needs at least 3"), std::string::npos) << r.message();
}

TEST(ReconstructBadInput, UnreadableAndMissingPhotosAreNamed) {
    const auto dir = scratchDir("rc_unreadable");
    std::vector<fs::path> photos{noiseJpeg(dir / "a.jpg", 200, 150, 1), noiseJpeg(dir / "b.jpg", 200, 150, 2), dir / "broken.jpg"};
    writeText(dir / "broken.jpg", "this is not a JPEG");
    auto r = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find((dir / "broken.jpg").string() + ": cannot read it as an image"), std::string::npos) << r.message();
    photos[2] = dir / "absent.jpg";
    auto m = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.message().find((dir / "absent.jpg").string() + ": no such photo"), std::string::npos) << m.message();
    EXPECT_FALSE(fs::exists(dir / "ws")) << "nothing is written before the photos are checked";
    photos[2] = dir;
    auto f = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(f.ok());
    EXPECT_NE(f.message().find(dir.string() + ": is a folder; give the photos themselves"), std::string::npos) << f.message();
}

TEST(ReconstructBadInput, PhotosOfDifferentSizes) {
    const auto dir = scratchDir("rc_sizes");
    const std::vector<fs::path> photos{noiseJpeg(dir / "a.jpg", 200, 150, 1), noiseJpeg(dir / "b.jpg", 200, 150, 2), noiseJpeg(dir / "c.jpg", 150, 200, 3)};
    auto r = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("photos of different sizes: " + (dir / "a.jpg").string() + " is 200x150 px, " + (dir / "c.jpg").string() + " is 150x200 px"),
              std::string::npos)
        << r.message();
}

TEST(ReconstructBadInput, ColmapMissing) {
    const auto dir = scratchDir("rc_nocolmap");
    const std::vector<fs::path> photos{noiseJpeg(dir / "a.jpg", 200, 150, 1), noiseJpeg(dir / "b.jpg", 200, 150, 2), noiseJpeg(dir / "c.jpg", 200, 150, 3)};
    auto s = fastSettings();
    s.colmap.binary = (dir / "bin" / "colmap").string();
    auto r = rc::reconstructSparse(photos, dir / "ws", s);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find((dir / "bin" / "colmap").string() + ": no such program"), std::string::npos) << r.message();
}

TEST(ReconstructBadInput, NonEmptyWorkspaceIsRefused) {
    const auto dir = scratchDir("rc_busy");
    const std::vector<fs::path> photos{noiseJpeg(dir / "a.jpg", 200, 150, 1), noiseJpeg(dir / "b.jpg", 200, 150, 2), noiseJpeg(dir / "c.jpg", 200, 150, 3)};
    writeText(dir / "ws" / "keep.txt", "an earlier result");
    auto r = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("the workspace folder must be empty"), std::string::npos) << r.message();
    EXPECT_EQ(readText(dir / "ws" / "keep.txt"), "an earlier result");
}

TEST(ReconstructBadInput, UnrelatedPhotosDoNotRegister) {
    const auto dir = scratchDir("rc_noregister");
    std::vector<fs::path> photos;
    for (unsigned i = 0; i < 5; ++i) photos.push_back(noiseJpeg(dir / ("noise_" + std::to_string(i) + ".jpg"), 320, 240, 10 + i));
    auto r = rc::reconstructSparse(photos, dir / "ws", fastSettings());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("0 of 5 photos registered: "), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("too little overlap or texture"), std::string::npos) << r.message();
    EXPECT_LT(r.message().size(), 400u) << r.message();
}

TEST(ReconstructBadInput, CliExitsWithTwoAndWritesNothing) {
    const auto dir = scratchDir("rc_cli");
    noiseJpeg(dir / "a.jpg", 200, 150, 1), noiseJpeg(dir / "b.jpg", 200, 150, 2);
    std::string out;
    const std::string bin = vitrineBinary().string();
    EXPECT_EQ(runCommand(bin + " reconstruct " + (dir / "a.jpg").string() + " " + (dir / "b.jpg").string() + " --out " + (dir / "out").string(), &out), 2);
    EXPECT_NE(out.find("vitrine reconstruct: reconstruct: 2 photo(s) given"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "out"));
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".out.partial"), std::string::npos) << "staging left behind";
    writeText(dir / "busy" / "x.txt", "x");
    EXPECT_EQ(runCommand(bin + " reconstruct " + (dir / "a.jpg").string() + " --out " + (dir / "busy").string(), &out), 2);
    EXPECT_NE(out.find("did not make"), std::string::npos) << out;
    EXPECT_EQ(readText(dir / "busy" / "x.txt"), "x");
    EXPECT_EQ(runCommand(bin + " reconstruct " + (dir / "a.jpg").string() + " --out " + (dir / "o2").string() + " --matcher fancy", &out), 2);
    EXPECT_NE(out.find("--matcher must be exhaustive or sequential"), std::string::npos) << out;
    EXPECT_EQ(runCommand(bin + " reconstruct --help", &out), 0);
    EXPECT_NE(out.find("usage: vitrine reconstruct PHOTOS... --out DIR"), std::string::npos) << out;
}

} // namespace
} // namespace vitrine::test
