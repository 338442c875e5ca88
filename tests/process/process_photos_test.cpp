// `vitrine process PHOTOS... --out DIR` (issue 15 part 5): photographs to a package in one command. A small
// rendered turntable set (tests/reconstruct/photo_set.h: the bumpy, textured object on a speckled turntable
// with the default sheet's ArUco markers) and a rendered ColorChecker shot (tests/colour/synthetic_chart.h) in
// one folder; the chain must find the chart, calibrate, correct, reconstruct in mm, cut the turntable away,
// and build the package, whose master must have the true object's size; then, without the chart shot, go on
// uncalibrated, say so and exit 1.
//
// The end-to-end test is in the suite `Process`, which CI's ASan stage leaves out (scripts/test.sh: a
// reconstruction under ASan would take most of its time budget); the bad-input tests are fast and run there.
#include "chart_shot.h"
#include "photo_set.h"
#include "testsupport.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/colour/reference.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/reconstruct/markers.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>

namespace vitrine {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    return s.append(p.string()).append(1, '\'');
}
int vitrine(const std::string& args, std::string* out) { return test::runCommand(q(test::vitrineBinary()).append(" ").append(args), out); }
json readJson(const fs::path& path) { return json::parse(test::readText(path)); }

bool writePng(const fs::path& path, const ImageData& img) {
    auto out = OIIO::ImageOutput::create("png");
    if (!out) return false;
    const OIIO::ImageSpec spec(img.width, img.height, img.channels, OIIO::TypeDesc::UINT8);
    return out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, img.bytes.data()) && out->close();
}

// The ColorChecker shot that goes with the set (chart_shot.h; the bundled sample's is made the same way).
ImageData chartShot(int w, int h) {
    auto ref = pipeline::colour::loadReference(pipeline::colour::ReferenceSet::XRite2014, test::sharedDataDir() / "colorchecker_refs.csv");
    EXPECT_TRUE(ref.ok()) << (ref ? "" : ref.message());
    return test::chartShot(ref ? ref->labD50 : std::array<colour::Vec3, 24>{}, w, h);
}

// The true object's bounding box above the cut (world y >= the turntable's top + the cut height), in the
// marker frame's axes: the test's markers are printed along world +X with +Y up (photo_set.h), so the axes
// agree and only the origin differs; sizes do not depend on it.
pipeline::master::Box trueBoxAbove(const test::PhotoSet& set, double cutMm) {
    pipeline::master::Box b;
    for (const auto& p : set.object.positions)
        if (p.y >= set.tableHeightMm + cutMm) b.extend(p);
    return b;
}

TEST(Process, photosToPackageInMillimetres) {
    const auto dir = test::scratchDir("process_photos");
    test::PhotoSetSpec spec;
    spec.width = 480, spec.height = 360;
    spec.photosPerRing = 8; // two rings: 16 photos
    spec.markerSizeMm = pipeline::reconstruct::kDefaultMarkerSizeMm;
    const auto t0 = std::chrono::steady_clock::now();
    auto set = test::makePhotoSet(dir / "photos", spec);
    ASSERT_TRUE(set.ok()) << set.message();
    ASSERT_TRUE(writePng(dir / "photos" / "chart.png", chartShot(spec.width, spec.height)));
    const auto t1 = std::chrono::steady_clock::now();

    std::string out;
    const int rc = vitrine("process " + q(dir / "photos") + " --out " + q(dir / "pkg") +
                               " --threads 2 --max-features 1500 --max-image-size 320 --sources 4 --lod low:2000 --size 256 --picture-size 128",
                           &out);
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("%s\n", out.c_str());
    ASSERT_EQ(rc, 0) << out; // calibrated and in mm: every check passed
    const fs::path pkg = dir / "pkg";
    for (const char* f : {"reconstruction/scan.ply", "reconstruction/object.ply", "reconstruction/sparse/images.txt", "master.glb", "master.ply",
                          "derived/low.glb", "textures/low_diffuse.png", "textures/low_normal.ktx2", "report.json", "report.html",
                          "pictures/chart.png", "pictures/master.png", "photos/photo_000.tif", ".vitrine-package"})
        EXPECT_TRUE(fs::is_regular_file(pkg / f)) << f;
    EXPECT_FALSE(fs::exists(pkg / "photos" / "chart.tif")) << "the chart shot is not a view of the artefact";

    const json r = readJson(pkg / "report.json");
    // Colour: the chart found among the photos, and the calibration's figures.
    ASSERT_TRUE(r.contains("colour")) << r.dump(1);
    EXPECT_TRUE(r["colour"]["calibrated"].get<bool>());
    EXPECT_EQ(fs::path(r["colour"]["chart_photo"].get<std::string>()).filename(), "chart.png");
    EXPECT_EQ(r["colour"]["chart_from"], "detected");
    EXPECT_EQ(r["colour"]["charts_found"], 1);
    EXPECT_LT(r["colour"]["calibration"]["de00_mean"].get<double>(), 2.0);
    // Noise: measured on every view, the decision recorded.
    ASSERT_TRUE(r.contains("noise"));
    EXPECT_EQ(r["noise"]["photos"].size(), 16u);
    const double sigma = r["noise"]["sigma_median"].get<double>();
    EXPECT_GT(sigma, 0.0);
    EXPECT_EQ(r["noise"]["denoised"].get<bool>(), sigma > r["noise"]["threshold_sigma"].get<double>());
    // Structure from motion: every view registered, in mm.
    ASSERT_TRUE(r.contains("reconstruct"));
    EXPECT_EQ(r["reconstruct"]["photos_given"], 16);
    EXPECT_EQ(r["reconstruct"]["photos_registered"], 16);
    EXPECT_EQ(r["reconstruct"]["units"], "mm");
    ASSERT_TRUE(r["reconstruct"].contains("markers"));
    // Geometry and texture.
    for (const char* s : {"turntable_cut", "master", "derived", "bake", "texture", "evidence", "process"}) EXPECT_TRUE(r.contains(s)) << s;
    EXPECT_EQ(r["process"]["input"], "photos");
    // The source names the photos, not the staging folder's reconstruction (gone once the package is published).
    EXPECT_EQ(r["source"].get<std::string>().find(".partial"), std::string::npos) << r["source"];
    EXPECT_NE(r["source"].get<std::string>().find("17 photos in "), std::string::npos) << r["source"];
    // The cut's scraps of the turntable are counted (turntable_cut.cpp).
    EXPECT_TRUE(r["turntable_cut"].contains("scraps_removed")) << r["turntable_cut"].dump();
    // The diffuse maps and the master's vertex colours from the photos, the shading divided out.
    EXPECT_EQ(r["texture"]["source"], "photos");
    EXPECT_EQ(r["texture"]["views_given"], 16);
    EXPECT_EQ(r["texture"]["views"], 14); // two held out (PhotoSettings::heldOutEvery 8)
    EXPECT_GT(r["texture"]["faces_seen"].get<double>(), 0.8 * r["texture"]["faces"].get<double>());
    EXPECT_LT(r["texture"]["seam_log_after"].get<double>(), r["texture"]["seam_log_before"].get<double>());
    EXPECT_TRUE(r["texture"]["lighting"]["removed"].get<bool>());
    std::printf("texture: %s\n", r["texture"].dump().c_str());
    EXPECT_EQ(r["texture"]["held_out"], 2);
    ASSERT_TRUE(r.contains("held_out"));
    std::printf("held out: %s\n", r["held_out"].dump().c_str());
    EXPECT_EQ(r["held_out"]["photos"].size(), 2u);

    // The master's size against the true object's above the cut.
    auto masterScene = readPly(pkg / "master.ply");
    ASSERT_TRUE(masterScene.ok()) << masterScene.message();
    auto master = pipeline::master::meshFromScene(*masterScene);
    ASSERT_TRUE(master.ok()) << master.message();
    const auto got = pipeline::master::bounds(*master);
    const auto truth = trueBoxAbove(*set, r["turntable_cut"]["height_mm"].get<double>());
    const glm::dvec3 gs = got.size(), ts = truth.size();
    const double heightErr = (got.max.y - truth.max.y + set->tableHeightMm) / (truth.max.y - set->tableHeightMm); // top above the marker plane
    const double diagErr = got.diagonal() / truth.diagonal() - 1;
    std::printf("master %.2f x %.2f x %.2f mm (diagonal %.2f), true object above the cut %.2f x %.2f x %.2f mm (diagonal %.2f): "
                "size %+.2f %% (diagonal), top above the plane %+.2f %%, per axis %+.2f %+.2f %+.2f %%\n",
                gs.x, gs.y, gs.z, got.diagonal(), ts.x, ts.y, ts.z, truth.diagonal(), 100 * diagErr, 100 * heightErr, 100 * (gs.x / ts.x - 1),
                100 * (gs.y / ts.y - 1), 100 * (gs.z / ts.z - 1));
    // The width (x), the depth (z) and the top's height above the turntable are within 2 % of the truth (the
    // markers' size scale at 320 px carries a bias of +0.2 to +0.6 %, docs/reconstruct.md "Markers"). The
    // lowest part is not: the reconstruction misses the object's underside, below about 20 degrees under its
    // equator, which only grazing views see (docs/reconstruct.md, "Coverage"), so the master's y extent and
    // diagonal are short by that (measured: y 112 of 156 mm, diagonal -8 %); they may not be longer.
    EXPECT_LT(std::abs(gs.x / ts.x - 1), 0.02);
    EXPECT_LT(std::abs(gs.z / ts.z - 1), 0.02);
    EXPECT_LT(std::abs(heightErr), 0.02);
    EXPECT_LT(gs.y, 1.02 * ts.y);
    EXPECT_LT(diagErr, 0.02);
    std::printf("render %.1f s, vitrine process %.1f s\n", std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count());

    // Without the chart shot the chain goes on uncalibrated, says so and exits 1: the decision is tested fast
    // on synthetic shots (ProcessPhotosPrep.withoutAChartTheViewsGoOnUncorrectedAndItIsSaid); a second
    // reconstruction here would cost CI 90 s for the exit code alone.
}

// ---- Bad input: one clear message, exit 2, nothing written (no reconstruction runs) ----

bool writeTinyJpeg(const fs::path& path) {
    ImageData img(96, 96, 3, PixelType::U8);
    for (size_t i = 0; i < img.bytes.size(); ++i) img.bytes[i] = std::uint8_t(i * 37 % 251);
    auto out = OIIO::ImageOutput::create("jpg");
    if (!out) return false;
    const OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
    return out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, img.bytes.data()) && out->close();
}

void expectRefused(const std::string& args, const fs::path& out, const std::string& named) {
    std::string log;
    EXPECT_EQ(vitrine("process " + args + " --out " + q(out), &log), 2) << args << "\n" << log;
    EXPECT_NE(log.find(named), std::string::npos) << "the message must name " << named << ":\n" << log;
    EXPECT_FALSE(fs::exists(out)) << out;
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find("partial"), std::string::npos) << e.path();
}

TEST(ProcessPhotosBadInput, aFolderWithoutPhotos) {
    const auto dir = test::scratchDir("process_photos_empty");
    fs::create_directories(dir / "photos");
    test::writeText(dir / "photos" / "notes.txt", "not a photo\n");
    expectRefused(q(dir / "photos"), dir / "pkg", "a folder without photos");
}

TEST(ProcessPhotosBadInput, aMissingPhoto) {
    const auto dir = test::scratchDir("process_photos_missing");
    ASSERT_TRUE(writeTinyJpeg(dir / "a.jpg"));
    expectRefused(q(dir / "a.jpg") + " " + q(dir / "b.jpg"), dir / "pkg", "b.jpg");
}

TEST(ProcessPhotosBadInput, aScanMixedWithPhotos) {
    const auto dir = test::scratchDir("process_photos_mixed");
    ASSERT_TRUE(writeTinyJpeg(dir / "a.jpg"));
    test::writeText(dir / "scan.ply", "ply\nformat ascii 1.0\nelement vertex 0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n");
    expectRefused(q(dir / "scan.ply") + " " + q(dir / "a.jpg"), dir / "pkg", "a scan given with photos");
}

TEST(ProcessPhotosBadInput, anUnreadablePhoto) {
    const auto dir = test::scratchDir("process_photos_unreadable");
    ASSERT_TRUE(writeTinyJpeg(dir / "a.jpg"));
    test::writeText(dir / "b.jpg", "this is not a JPEG\n");
    expectRefused(q(dir / "a.jpg") + " " + q(dir / "b.jpg"), dir / "pkg", "b.jpg");
}

TEST(ProcessPhotosBadInput, aChartImageWithoutAChart) {
    const auto dir = test::scratchDir("process_photos_nochart");
    ASSERT_TRUE(writeTinyJpeg(dir / "a.jpg"));
    ASSERT_TRUE(writeTinyJpeg(dir / "c.jpg"));
    ASSERT_TRUE(writeTinyJpeg(dir / "chart.jpg"));
    expectRefused(q(dir / "a.jpg") + " " + q(dir / "c.jpg") + " --chart " + q(dir / "chart.jpg"), dir / "pkg", "chart.jpg");
}

TEST(ProcessPhotosBadInput, photoOptionsWithAScanAndScanOptionsWithPhotos) {
    const auto dir = test::scratchDir("process_photos_options");
    ASSERT_TRUE(writeTinyJpeg(dir / "a.jpg"));
    test::writeText(dir / "scan.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
    expectRefused(q(dir / "scan.ply") + " --chart " + q(dir / "a.jpg"), dir / "pkg", "--chart applies to PHOTOS only");
    expectRefused(q(dir / "a.jpg") + " --units m", dir / "pkg", "--units applies to a SCAN only");
    expectRefused(q(dir / "a.jpg") + " --denoise maybe", dir / "pkg", "--denoise must be");
}

TEST(ProcessPhotosBadInput, anInputInsideTheOutputFolder) {
    const auto dir = test::scratchDir("process_photos_inside");
    fs::create_directories(dir / "pkg");
    ASSERT_TRUE(writeTinyJpeg(dir / "pkg" / "a.jpg"));
    std::string log;
    EXPECT_EQ(vitrine("process " + q(dir / "pkg" / "a.jpg") + " --out " + q(dir / "pkg"), &log), 2) << log;
    EXPECT_NE(log.find("pkg"), std::string::npos) << log;
    EXPECT_TRUE(fs::is_regular_file(dir / "pkg" / "a.jpg")); // never deleted
    EXPECT_FALSE(fs::exists(dir / "pkg" / ".vitrine-package"));
}

TEST(ProcessPhotosHelp, listsBothInputsAndTheSharedReconstructionOptions) {
    std::string help;
    ASSERT_EQ(vitrine("process --help", &help), 0);
    for (const char* s : {"vitrine process PHOTOS... --out DIR", "--chart IMAGE", "--denoise auto|on|off", "--marker-scale A:B=MM",
                          "--keep-turntable", "2.6 codes", "no ColorChecker"})
        EXPECT_NE(help.find(s), std::string::npos) << s << "\n" << help;
    ASSERT_EQ(vitrine("reconstruct --help", &help), 0);
    for (const char* s : {"--max-image-size N", "--markers aruco:DICT[:SIZE_MM]", "--scale A:B=MM", "--sparse-only"})
        EXPECT_NE(help.find(s), std::string::npos) << s << "\n" << help;
    EXPECT_EQ(help.find("cat "), std::string::npos) << help;
}

} // namespace
} // namespace vitrine
