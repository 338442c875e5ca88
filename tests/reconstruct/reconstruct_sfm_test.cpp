// Structure from motion end to end through the CLI: `vitrine reconstruct` on a rendered turntable set
// (photo_set.h: 20 photos, 640x480, two rings) must register every photo and recover the true cameras up
// to a similarity. The recovered camera centres are aligned to the true ones (Umeyama 1991, "Least-squares
// estimation of transformation parameters between two point patterns"); then each camera's rotation error
// (degrees) and centre error (mm, and relative to the object's size) are measured. The same photos then
// go through the sequential matcher. The turntable carries 8 ArUco markers of the default sheet's
// dictionary and size (4X4_50, 40 mm) and the run gives --scale between two opposite ones, so the scan
// must come out in mm in the marker frame (+Y up, origin on the turntable): the similarity to the truth
// must then be the identity up to a turn about +Y... and since the test's markers are printed upright
// along world +X, up to nothing: its scale error, up-axis and +X errors, and origin error are measured.
#include "photo_set.h"
#include "surface_samples.h"
#include "testsupport.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/reconstruct/markers.h"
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
// The scan's extent above the marker plane against the true object's bounding box, per axis (mm). These
// catch a wrong unit or frame, not the scale's last tenth of a per cent (that is scaleErr's job). The fused
// points came within 1.9 mm in three runs (bound 3 mm: 2 % of the 150 mm object). The trimmed Poisson
// surface is patchy (docs/notes/issue14.md, "Coverage") and, COLMAP's threads not being repeatable, fell
// 3.5, 7.1 and 10.9 mm short on one side in three runs: it may be up to 15 mm (10 %) smaller than the
// object, and at most 3 mm larger.
constexpr double kMaxFusedSizeErrorMm = 3.0;
constexpr double kMaxScanShortfallMm = 15.0, kMaxScanExcessMm = 3.0;

TEST(ReconstructSfm, TurntableSetRegistersAndRecoversTheTrueCameras) {
    PhotoSetSpec spec;
    spec.width = 640, spec.height = 480;
    spec.photosPerRing = 10;
    spec.markerSizeMm = rc::kDefaultMarkerSizeMm;
    const auto dir = scratchDir("rc_sfm");
    const auto t0 = std::chrono::steady_clock::now();
    auto set = makePhotoSet(dir / "photos", spec);
    ASSERT_TRUE(set.ok()) << set.message();
    const auto t1 = std::chrono::steady_clock::now();

    std::string cmd = vitrineBinary().string() + " reconstruct";
    for (const auto& p : set->photos) cmd += " " + p.string();
    // The depth maps at half the photos' size, from 4 sources each, keep the dense stage to about a minute.
    cmd += " --out " + (dir / "out").string() + " --threads 2 --max-features 1500 --max-image-size 320 --sources 4";
    const double knownMm = 2 * spec.markerRingRadiusMm; // markers 0 and 4 are opposite on the ring
    cmd += " --scale 0:4=" + std::to_string(knownMm);
    std::string output;
    const int rc = runCommand(cmd, &output);
    const auto t2 = std::chrono::steady_clock::now();
    ASSERT_EQ(rc, 0) << output; // written, in mm (docs/reconstruct.md)
    EXPECT_NE(output.find("20 of 20 photos registered"), std::string::npos) << output;
    EXPECT_NE(output.find("in mm, in the marker frame"), std::string::npos) << output;
    const std::string report = readText(dir / "out" / "report.json");
    EXPECT_NE(report.find("\"photos_registered\": 20,"), std::string::npos) << report;
    EXPECT_NE(report.find("\"photos_given\": 20,"), std::string::npos) << report;
    EXPECT_NE(report.find("\"fused_points\""), std::string::npos) << report;
    EXPECT_NE(report.find("\"units\": \"mm\""), std::string::npos) << report;
    EXPECT_NE(report.find("\"scale_source\": \"--scale 0:4\""), std::string::npos) << report;
    auto reportNumber = [&](const std::string& key) {
        const size_t at = report.find("\"" + key + "\": ");
        return at == std::string::npos ? NAN : std::strtod(report.c_str() + at + key.size() + 4, nullptr);
    };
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
    // The marker frame against the truth's (world y shifted to the turntable's top): the similarity found
    // above must be the identity.
    const double scaleErr = 1.0 / scale - 1.0; // recovered mm per true mm, minus one
    const double sizeScaleErr = reportNumber("size_scale") / reportNumber("distance_scale") / scale - 1.0;
    const double upErr = std::acos(std::clamp(A[1][1], -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
    const double xErr = std::acos(std::clamp(A[0][0], -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
    const Eigen::Vector3d originInTruth = T.block<3, 1>(0, 3); // where the recovered origin lands in the true world
    const double originHorizontal = std::hypot(originInTruth.x(), originInTruth.z()), originHeight = originInTruth.y() - set->tableHeightMm;
    std::printf("markers: %g corners triangulated, scale error %+.4f %% (--scale 0:4=%g), by the marker size %+.4f %%; edge residual rms %.3f %% "
                "max %.3f %%; plane rms %.3f mm; up-axis error %.4f deg, +X error %.4f deg; origin %.2f mm off the object's axis, %.3f mm off the table\n",
                reportNumber("corners_triangulated"), 100 * scaleErr, knownMm,
                100 * sizeScaleErr, reportNumber("edge_residual_rms_percent"), reportNumber("edge_residual_max_percent"), reportNumber("plane_rms_mm"), upErr,
                xErr, originHorizontal, originHeight);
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
    // The scan's size in mm: the extent (0.5th to 99.5th percentile per axis) of what stands above the
    // marker plane (y > 3 mm), fused points and scan.ply's vertices, against the true object's bounding box
    // in the marker frame (world y minus the table's height).
    const auto trueBox = pipeline::master::bounds(set->object);
    auto extent = [&](const std::vector<glm::dvec3>& pts, const char* what) {
        std::array<std::vector<double>, 3> axis;
        for (const auto& p : pts)
            if (p.y > 3.0)
                for (int k = 0; k < 3; ++k) axis[size_t(k)].push_back(p[k]);
        if (axis[0].size() < 100) return glm::dvec3(0.0);
        glm::dvec3 size;
        for (int k = 0; k < 3; ++k) {
            auto& v = axis[size_t(k)];
            std::sort(v.begin(), v.end());
            size[k] = k == 1 ? v[v.size() * 995 / 1000] : v[v.size() * 995 / 1000] - v[v.size() * 5 / 1000];
        }
        std::printf("     %s above the plane: %.1f x %.1f (height) x %.1f mm; true object %.1f x %.1f x %.1f mm\n", what, size.x, size.y, size.z,
                    trueBox.max.x - trueBox.min.x, trueBox.max.y - set->tableHeightMm, trueBox.max.z - trueBox.min.z);
        return size;
    };
    std::vector<glm::dvec3> fusedMm;
    for (const auto& p : *fusedPoints) fusedMm.push_back(glm::dvec3(p.position));
    const glm::dvec3 fusedSize = extent(fusedMm, "fused.ply");
    auto scanMesh = readPly(dir / "out" / "scan.ply");
    ASSERT_TRUE(scanMesh.ok()) << scanMesh.message();
    std::vector<glm::dvec3> scanMm;
    for (const auto& m : scanMesh->meshes)
        for (const auto& p : m.primitives)
            for (const auto& v : p.positions) scanMm.push_back(glm::dvec3(v));
    const glm::dvec3 scanSize = extent(scanMm, "scan.ply");
    const glm::dvec3 trueSize(trueBox.max.x - trueBox.min.x, trueBox.max.y - set->tableHeightMm, trueBox.max.z - trueBox.min.z);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(fusedSize[k], trueSize[k], kMaxFusedSizeErrorMm) << "fused.ply, axis " << k;
        EXPECT_GT(scanSize[k], trueSize[k] - kMaxScanShortfallMm) << "scan.ply, axis " << k;
        EXPECT_LT(scanSize[k], trueSize[k] + kMaxScanExcessMm) << "scan.ply, axis " << k;
    }
    EXPECT_LT(std::abs(scaleErr), 0.002);
    EXPECT_LT(std::abs(sizeScaleErr), 0.02);
    EXPECT_LT(upErr, 0.2);
    EXPECT_LT(xErr, 0.5);
    EXPECT_LT(originHorizontal, 10.0);
    EXPECT_LT(std::abs(originHeight), 1.0);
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
    // ring, then the second) and fewer features, through the CLI with --sparse-only, looking for markers
    // of another dictionary: every photo must still register, and without a marker scale the command
    // exits 1, naming the markers it looked for.
    std::string seqCmd = vitrineBinary().string() + " reconstruct";
    for (const auto& p : set->photos) seqCmd += " " + p.string();
    seqCmd += " --out " + (dir / "sequential").string() + " --threads 2 --max-features 1000 --max-image-size 640 --matcher sequential --sparse-only" +
              " --markers aruco:6X6_250:40";
    std::string seqOut;
    EXPECT_EQ(runCommand(seqCmd, &seqOut), 1) << seqOut;
    EXPECT_TRUE(contains(seqOut, "20 of 20 photos registered")) << seqOut;
    EXPECT_TRUE(contains(seqOut, "no ArUco markers of dictionary 6X6_250 (40 mm) found in the 20 photos")) << seqOut;
    const std::string seqReport = readText(dir / "sequential" / "report.json");
    EXPECT_TRUE(contains(seqReport, "\"sequential_matcher\"")) << seqReport;
    EXPECT_TRUE(contains(seqReport, "\"units\": \"structure from motion (arbitrary)\"")) << seqReport;
    EXPECT_FALSE(contains(seqReport, "\"markers\":")) << seqReport;
    auto seqModel = rc::readTextModel(dir / "sequential" / "sparse");
    ASSERT_TRUE(seqModel.ok()) << seqModel.message();
    EXPECT_EQ(seqModel->images.size(), set->photos.size());
    std::printf("     sequential, 1000 features, --sparse-only: %zu/%zu registered, %zu points, mean reprojection error %.3f px; %s\n", seqModel->images.size(),
                set->photos.size(), seqModel->points.size(), seqModel->meanReprojectionError(),
                seqReport.substr(seqReport.find("\"seconds\""), seqReport.find('}', seqReport.find("\"seconds\"")) - seqReport.find("\"seconds\"") + 1).c_str());
}

} // namespace
} // namespace vitrine::test
