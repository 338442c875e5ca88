// Structure from motion end to end through the CLI: `vitrine reconstruct` on a rendered turntable set
// (photo_set.h: 20 photos, 640x480, two rings) must register every photo and recover the true cameras up
// to a similarity. The recovered camera centres are aligned to the true ones (Umeyama 1991, "Least-squares
// estimation of transformation parameters between two point patterns"); then each camera's rotation error
// (degrees) and centre error (mm, and relative to the object's size) are measured. The same photos then
// go through the sequential matcher.
#include "photo_set.h"
#include "surface_samples.h"
#include "testsupport.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

double rotationAngleDeg(const glm::dmat3& A, const glm::dmat3& B) {
    const glm::dmat3 D = glm::transpose(A) * B;
    const double c = std::clamp((D[0][0] + D[1][1] + D[2][2] - 1.0) / 2.0, -1.0, 1.0);
    return std::acos(c) * 180.0 / 3.14159265358979323846;
}

// Thresholds: COLMAP on clean synthetic photos typically lands within a few hundredths of a degree and a
// fraction of a millimetre; these leave a margin of about ten times that for JPEG, noise and vignetting,
// and still fail on a wrong focal length, a mirrored or mis-ordered pose or a lost photo.
constexpr double kMaxRotationErrorDeg = 0.5;
constexpr double kMaxCentreErrorRel = 0.01;  // of the object's bounding-box diagonal
constexpr double kMaxFocalErrorRel = 0.01;

TEST(ReconstructSfm, TurntableSetRegistersAndRecoversTheTrueCameras) {
    PhotoSetSpec spec;
    spec.width = 640, spec.height = 480;
    spec.photosPerRing = 10;
    const auto dir = scratchDir("rc_sfm");
    const auto t0 = std::chrono::steady_clock::now();
    auto set = makePhotoSet(dir / "photos", spec);
    ASSERT_TRUE(set.ok()) << set.message();
    const auto t1 = std::chrono::steady_clock::now();

    std::string cmd = vitrineBinary().string() + " reconstruct";
    for (const auto& p : set->photos) cmd += " " + p.string();
    // The depth maps at half the photos' size, from 4 sources each, keep the dense stage to about a minute.
    cmd += " --out " + (dir / "out").string() + " --threads 2 --max-features 1500 --max-image-size 320 --sources 4";
    std::string output;
    const int rc = runCommand(cmd, &output);
    const auto t2 = std::chrono::steady_clock::now();
    ASSERT_EQ(rc, 1) << output; // written, but without a marker scale (exit 1, docs/reconstruct.md)
    EXPECT_NE(output.find("20 of 20 photos registered"), std::string::npos) << output;
    EXPECT_NE(output.find("arbitrary unit"), std::string::npos) << output;
    const std::string report = readText(dir / "out" / "report.json");
    EXPECT_NE(report.find("\"photos_registered\": 20,"), std::string::npos) << report;
    EXPECT_NE(report.find("\"photos_given\": 20,"), std::string::npos) << report;
    EXPECT_NE(report.find("\"fused_points\""), std::string::npos) << report;
    for (const char* f : {"images/photo_000.jpg", "stereo/fusion.cfg", "stereo/patch-match.cfg", "stereo/depth_maps/photo_000.jpg.geometric.bin",
                          "stereo/normal_maps/photo_000.jpg.geometric.bin", "colmap/colmap.log", "scan.ply", "fused.ply", ".vitrine-package"})
        EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
    EXPECT_FALSE(fs::exists(dir / "out" / "sparse" / "cameras.bin")) << "the workspace's model should be text only";

    auto model = rc::readTextModel(dir / "out" / "sparse");
    ASSERT_TRUE(model.ok()) << model.message();
    ASSERT_EQ(model->images.size(), set->cameras.size());
    ASSERT_EQ(model->cameras.size(), 1u);
    EXPECT_EQ(model->cameras[0].model, "PINHOLE");
    // The workspace's camera is the undistorted one, at the dense size (320 of 640 px).
    const double sizeRatio = double(set->cameras[0].width) / double(model->cameras[0].width);
    EXPECT_NEAR(sizeRatio, 2.0, 0.02);
    EXPECT_NEAR(model->cameras[0].fx() * sizeRatio / set->cameras[0].fx, 1.0, kMaxFocalErrorRel) << "recovered focal " << model->cameras[0].fx() << " px, true " << set->cameras[0].fx;

    Eigen::Matrix3Xd src(3, model->images.size()), dst(3, model->images.size());
    std::vector<const TruthCamera*> truth;
    for (size_t i = 0; i < model->images.size(); ++i) {
        const rc::ModelImage& im = model->images[i];
        const TruthCamera* t = nullptr;
        for (const auto& c : set->cameras)
            if (c.name == im.name) t = &c;
        ASSERT_NE(t, nullptr) << im.name;
        truth.push_back(t);
        const glm::dvec3 a = im.centre(), b = t->centre();
        src.col(Eigen::Index(i)) = Eigen::Vector3d(a.x, a.y, a.z);
        dst.col(Eigen::Index(i)) = Eigen::Vector3d(b.x, b.y, b.z);
    }
    const Eigen::Matrix4d T = Eigen::umeyama(src, dst, true);
    const Eigen::Matrix3d sA = T.block<3, 3>(0, 0);
    const double scale = std::cbrt(sA.determinant());
    glm::dmat3 A;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) A[c][r] = sA(r, c) / scale;
    double maxRot = 0, sumRot = 0, maxCentre = 0, sumCentre = 0;
    for (size_t i = 0; i < model->images.size(); ++i) {
        const Eigen::Vector3d aligned = sA * src.col(Eigen::Index(i)) + T.block<3, 1>(0, 3);
        const double dc = (aligned - dst.col(Eigen::Index(i))).norm();
        // World-to-camera rotation in the true frame: x_cam = R_m A^T (X - b) / s + t_m.
        const double dr = rotationAngleDeg(truth[i]->R, model->images[i].R * glm::transpose(A));
        maxRot = std::max(maxRot, dr), sumRot += dr;
        maxCentre = std::max(maxCentre, dc), sumCentre += dc;
    }
    const double n = double(model->images.size());
    const double t3 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
    std::printf("SfM: %zu/%zu registered, %zu points, mean reprojection error %.3f px, mean track length %.2f; focal %.2f px (true %.2f)\n"
                "     rotation error mean %.4f max %.4f deg; centre error mean %.3f max %.3f mm (object %.1f mm: max %.3f %%)\n"
                "     render %.1f s, vitrine reconstruct %.1f s, check %.1f s\n",
                model->images.size(), set->cameras.size(), model->points.size(), model->meanReprojectionError(), model->meanTrackLength(),
                model->cameras[0].fx(), set->cameras[0].fx, sumRot / n, maxRot, sumCentre / n, maxCentre, set->objectSizeMm,
                100 * maxCentre / set->objectSizeMm, std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(), t3);
    std::printf("     report: %s\n", report.substr(report.find("\"seconds\""), report.find('}', report.find("\"seconds\"")) - report.find("\"seconds\"") + 1).c_str());
    // The scan in the true frame (the similarity above): accuracy of its fused points in mm, DTU-style.
    auto fusedPoints = rc::readFusedPly(dir / "out" / "fused.ply");
    ASSERT_TRUE(fusedPoints.ok()) << fusedPoints.message();
    const pipeline::master::AabbTree truthTree(set->surface);
    std::vector<double> acc;
    for (const auto& p : *fusedPoints) {
        const Eigen::Vector3d x = sA * Eigen::Vector3d(p.position.x, p.position.y, p.position.z) + T.block<3, 1>(0, 3);
        acc.push_back(std::sqrt(truthTree.closest(glm::dvec3(x.x(), x.y(), x.z())).distance2));
    }
    std::sort(acc.begin(), acc.end());
    ASSERT_GT(acc.size(), 5000u);
    const double accMedian = acc[acc.size() / 2], accP90 = acc[acc.size() * 9 / 10];
    std::printf("     dense: %zu fused points, accuracy median %.3f mm, p90 %.3f mm (about %.2f mm per pixel at 320 px)\n", acc.size(), accMedian, accP90,
                2.0 * 400.0 / set->cameras[0].fx);
    EXPECT_LT(accMedian, 1.0);
    EXPECT_LT(accP90, 3.0);
    // Coverage of the scan, DTU-style: area samples of the true surface that two or more cameras see, to
    // the fused points and to scan.ply (in the true frame), object and turntable apart.
    std::vector<glm::dvec3> cloud;
    for (const auto& p : *fusedPoints) {
        const Eigen::Vector3d x =
            sA * Eigen::Vector3d(p.position.x, p.position.y, p.position.z) + T.block<3, 1>(0, 3);
        cloud.push_back({x.x(), x.y(), x.z()});
    }
    auto scanScene = readScene(dir / "out" / "scan.ply");
    ASSERT_TRUE(scanScene.ok()) << scanScene.message();
    auto scan = pipeline::master::meshFromScene(*scanScene);
    ASSERT_TRUE(scan.ok()) << scan.message();
    for (auto& v : scan->positions) {
        const Eigen::Vector3d x = sA * Eigen::Vector3d(v.x, v.y, v.z) + T.block<3, 1>(0, 3);
        v = {x.x(), x.y(), x.z()};
    }
    const auto samples = visibleSurfaceSamples(*set, 100000, 2);
    const auto toCloud = distancesToPoints(samples, cloud);
    const pipeline::master::AabbTree scanTree(*scan);
    std::vector<double> toScan(samples.size());
    for (size_t i = 0; i < samples.size(); ++i)
        toScan[i] = std::sqrt(scanTree.closest(samples[i].position).distance2);
    const Completeness points2 = completenessWithin(samples, toCloud, 2.0),
                       scan05 = completenessWithin(samples, toScan, 0.5),
                       scan2 = completenessWithin(samples, toScan, 2.0);
    std::printf("     coverage of the true surface (%zu object, %zu turntable samples): fused points within "
                "2 mm: object %.3f, turntable %.3f; "
                "scan.ply (%zu faces) within 0.5 mm: object %.3f, turntable %.3f; within 2 mm: object %.3f, "
                "turntable %.3f\n",
                scan2.objectSamples, scan2.turntableSamples, points2.object, points2.turntable,
                scan->faces.size(), scan05.object, scan05.turntable, scan2.object, scan2.turntable);
    // Measured (docs/reconstruct.md, "Coverage"; shared 2-core machine): scan.ply within 2 mm of 0.687 of the
    // object and 0.966 of the turntable, the fused points of 0.712 and 0.970. With fusion's former 2 px
    // reprojection error the scan covered 0.39 and 0.01 (a pixel of the 320 px maps is about 1.2 mm); the
    // object's underside, seen at grazing angles by the low ring alone, is most of what is left.
    EXPECT_GT(scan2.object, 0.6);
    EXPECT_GT(scan2.turntable, 0.85);
    EXPECT_GT(points2.object, 0.6);
    EXPECT_LT(maxRot, kMaxRotationErrorDeg);
    EXPECT_LT(maxCentre, kMaxCentreErrorRel * set->objectSizeMm);
    EXPECT_LT(model->meanReprojectionError(), 1.0);
    EXPECT_GT(model->points.size(), 2000u);

    // The same photos with the sequential matcher (each photo with the next 10 in name order: the first
    // ring, then the second) and fewer features, through the library: every photo must still register.
    rc::ReconstructSettings seq;
    seq.colmap.threads = 2;
    seq.maxFeatures = 1000;
    seq.maxImageSize = 640;
    seq.matcher = rc::Matcher::Sequential;
    auto r = rc::reconstructSparse(set->photos, dir / "sequential", seq);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->photosRegistered, set->photos.size());
    EXPECT_TRUE(r->unregistered.empty());
    EXPECT_EQ(r->model.images.size(), set->photos.size());
    bool sawSequential = false;
    std::string stages;
    for (const auto& st : r->stages) {
        sawSequential |= st.stage == "sequential_matcher";
        char b[64];
        std::snprintf(b, sizeof b, " %s %.1f s", st.stage.c_str(), st.seconds);
        stages += b;
    }
    EXPECT_TRUE(sawSequential);
    std::printf("     sequential, 1000 features: %zu/%zu registered, %zu points, mean reprojection error %.3f px;%s\n", r->photosRegistered,
                r->photosGiven, r->model.points.size(), r->model.meanReprojectionError(), stages.c_str());
}

} // namespace
} // namespace vitrine::test
