// Scale and orientation from ArUco markers (markers.h):
// - triangulation, scale, plane and frame on synthetic cameras with known corners and pixel noise (no
//   images): the scale error, the up axis and +X errors in degrees, the origin error in mm;
// - the detector on rendered photos (photo_set.h with markers on the turntable): ids found, corner error
//   in px against the true corners projected through the true cameras; then the whole library on those
//   photos with the true cameras (a truth workspace), whose unit is the mm: the scale must come out 1;
// - the CLI's bad --markers and --scale values: exit 2 before any work, nothing written.
// The end-to-end run through COLMAP is in reconstruct_sfm_test.cpp.
#include "photo_set.h"
#include "testsupport.h"

#include "vitrine/pipeline/reconstruct/markers.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

double angleDeg(const glm::dvec3& a, const glm::dvec3& b) {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// Cameras on two rings looking at (0, 20, 0), in the marker frame (mm, +Y up).
rc::SparseModel ringModel(int perRing, const std::vector<double>& elevationsDeg) {
    rc::SparseModel m;
    m.cameras.push_back({1, "PINHOLE", 640, 480, {660.0, 660.0, 320.0, 240.0}});
    const glm::dvec3 target(0, 20, 0);
    std::uint32_t id = 1;
    for (double el : elevationsDeg)
        for (int k = 0; k < perRing; ++k, ++id) {
            const double az = 2 * std::numbers::pi * (k + 0.3 * el / 40) / perRing, e = el * std::numbers::pi / 180;
            const glm::dvec3 C = target + 400.0 * glm::dvec3(std::sin(az) * std::cos(e), std::sin(e), std::cos(az) * std::cos(e));
            const glm::dvec3 f = glm::normalize(target - C), r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0))), d = glm::cross(f, r);
            rc::ModelImage im;
            im.id = id, im.cameraId = 1, im.name = "view_" + std::to_string(id) + ".jpg";
            im.R = glm::transpose(glm::dmat3(r, d, f));
            im.q = rc::quaternionFromRotation(im.R);
            im.R = rc::rotationFromQuaternion(im.q);
            im.t = -(im.R * C);
            m.images.push_back(im);
        }
    return m;
}

// 8 markers of 40 mm, upright as on one sheet, centres on a circle of 135 mm in the plane y = 0.
std::vector<TrueMarker> ringMarkers(double size = 40.0, int count = 8, double radius = 135.0) {
    std::vector<TrueMarker> out;
    for (int k = 0; k < count; ++k) {
        const double a = 2 * std::numbers::pi * (k + 0.5) / count;
        const glm::dvec3 c(radius * std::cos(a), 0, radius * std::sin(a));
        const double h = size / 2;
        out.push_back({k, {c + glm::dvec3(-h, 0, -h), c + glm::dvec3(h, 0, -h), c + glm::dvec3(h, 0, h), c + glm::dvec3(-h, 0, h)}});
    }
    return out;
}

bool project(const rc::ModelImage& im, const rc::CameraModel& cam, const glm::dvec3& X, glm::dvec2* px) {
    const glm::dvec3 p = im.R * X + im.t;
    if (p.z <= 0) return false;
    *px = {cam.fx() * p.x / p.z + cam.cx(), cam.fy() * p.y / p.z + cam.cy()};
    return px->x >= 0 && px->y >= 0 && px->x < cam.width && px->y < cam.height;
}

TEST(Markers, TriangulationScaleAndPlaneOnSyntheticCameras) {
    rc::SparseModel model = ringModel(10, {15.0, 40.0});
    // Object points on a sphere of radius 60 mm around (0, 70, 0) (Fibonacci lattice): the origin must
    // land under its centre, on the marker plane.
    for (int i = 0; i < 400; ++i) {
        const double z = 1 - 2 * (i + 0.5) / 400, phi = i * std::numbers::pi * (3 - std::sqrt(5.0));
        rc::ModelPoint p;
        p.id = std::uint64_t(i + 1);
        p.xyz = glm::dvec3(0, 70, 0) + 60.0 * glm::dvec3(std::sqrt(1 - z * z) * std::cos(phi), z, std::sqrt(1 - z * z) * std::sin(phi));
        model.points.push_back(p);
    }
    const auto truth = ringMarkers();
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.3); // px, about what sub-pixel ArUco corners give
    std::vector<std::vector<rc::DetectedMarker>> detections(model.images.size());
    for (size_t i = 0; i < model.images.size(); ++i)
        for (const auto& m : truth) {
            rc::DetectedMarker d;
            d.id = m.id;
            bool inside = true;
            for (int k = 0; k < 4; ++k) {
                inside &= project(model.images[i], model.cameras[0], m.corners[size_t(k)], &d.corners[size_t(k)]);
                d.corners[size_t(k)] += glm::dvec2(noise(rng), noise(rng));
            }
            if (inside) detections[i].push_back(d);
        }
    detections[3].at(0).corners[2] += glm::dvec2(12.0, -7.0); // one gross outlier: must be rejected, not averaged in

    // The structure from motion's frame: an arbitrary similarity of the marker frame.
    rc::Similarity toSfm;
    toSfm.scale = 0.0137;
    toSfm.rotation = glm::dmat3(glm::rotate(glm::dmat4(1.0), 1.1, glm::normalize(glm::dvec3(0.3, -0.8, 0.5))));
    toSfm.translation = glm::dvec3(0.4, -1.3, 2.2);
    rc::transformModel(model, toSfm);

    rc::MarkerSettings s;
    s.spec = {"4X4_50", 40.0};
    s.distance = rc::KnownDistance{0, 4, 270.0}; // markers 0 and 4 are opposite: 2 x 135 mm apart
    auto r = rc::scaleFromDetections(model, detections, s);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->markers.size(), 8u);
    EXPECT_EQ(r->cornersTriangulated, 32u);
    EXPECT_EQ(r->observationsRejected, 1u);
    ASSERT_TRUE(r->sizeScale && r->distanceScale);
    const double sizeErr = *r->sizeScale * toSfm.scale - 1, distErr = *r->distanceScale * toSfm.scale - 1;
    EXPECT_EQ(r->scaleSource, "--scale 0:4");
    // Composite marker frame -> SfM -> recovered marker frame: the identity when all is right.
    const glm::dmat3 A = r->toMarkerFrame.rotation * toSfm.rotation;
    const double upErr = angleDeg(A * glm::dvec3(0, 1, 0), {0, 1, 0}), xErr = angleDeg(A * glm::dvec3(1, 0, 0), {1, 0, 0});
    const double originErr = glm::length(r->toMarkerFrame.apply(toSfm.apply(glm::dvec3(0.0))));
    std::printf("synthetic (20 cameras, 0.3 px noise): size scale error %+.4f %%, --scale error %+.4f %%, edge residual rms %.3f %% max %.3f %%, "
                "corner rms %.3f px, plane rms %.4f mm, up error %.4f deg, +X error %.4f deg, origin error %.3f mm (%s), +X from %zu markers\n",
                100 * sizeErr, 100 * distErr, r->edgeResidualRmsPercent, r->edgeResidualMaxPercent, r->cornerReprojectionRmsPx, r->planeRmsMm, upErr, xErr,
                originErr, r->originFrom.c_str(), r->markersAlongX);
    EXPECT_LT(std::abs(sizeErr), 0.002);
    EXPECT_LT(std::abs(distErr), 0.0005);
    EXPECT_NEAR(r->distanceMeasuredWithSizeScaleMm, 270.0, 0.5);
    EXPECT_LT(r->edgeResidualMaxPercent, 1.0);
    EXPECT_GT(r->edgeResidualRmsPercent, 0.0);
    EXPECT_LT(r->planeRmsMm, 0.1);
    EXPECT_LT(upErr, 0.05);
    EXPECT_LT(xErr, 0.2);
    EXPECT_LT(originErr, 1.0);
    EXPECT_EQ(r->originFrom, "object points");
    EXPECT_EQ(r->markersAlongX, 8u);

    // Without --scale the size is used; an unknown marker in --scale falls back to it and says why.
    s.distance = rc::KnownDistance{0, 31, 270.0};
    auto f = rc::scaleFromDetections(model, detections, s);
    ASSERT_TRUE(f.ok()) << f.message();
    EXPECT_EQ(f->scaleSource, "marker size");
    EXPECT_NEAR(f->scale, *r->sizeScale, 1e-12);
    EXPECT_TRUE(contains(f->distanceProblem, "marker 31 was not detected")) << f->distanceProblem;

    // Each marker in one photo only: nothing can be triangulated.
    std::vector<std::vector<rc::DetectedMarker>> once(model.images.size());
    std::set<int> placed;
    for (size_t i = 0; i < detections.size(); ++i)
        for (const auto& d : detections[i])
            if (placed.insert(d.id).second) once[i].push_back(d);
    auto g = rc::scaleFromDetections(model, once, s);
    ASSERT_FALSE(g.ok());
    EXPECT_TRUE(contains(g.message(), "corners could be triangulated")) << g.message();
    auto none = rc::scaleFromDetections(model, std::vector<std::vector<rc::DetectedMarker>>(model.images.size()), s);
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.message(), "no ArUco markers of dictionary 4X4_50 (40 mm) found in the 20 photos");
}

TEST(Markers, TriangulatedPointRejectsOutliersAndNearlyParallelRays) {
    const rc::SparseModel m = ringModel(6, {30.0});
    const glm::dvec3 X(12.0, 3.0, -7.0);
    std::vector<rc::PixelObservation> obs;
    for (const auto& im : m.images) {
        rc::PixelObservation o{{660, 660, 320, 240, im.R, im.t}, {}};
        ASSERT_TRUE(project(im, m.cameras[0], X, &o.xy));
        obs.push_back(o);
    }
    obs[2].xy += glm::dvec2(5, 0);
    auto p = rc::triangulatePoint(obs);
    ASSERT_TRUE(p);
    EXPECT_LT(glm::length(p->X - X), 1e-6);
    EXPECT_EQ(p->rejected, 1u);
    EXPECT_EQ(p->used, 5u);
    // Two nearly parallel rays (the same camera twice, 0.1 mm apart): refused.
    std::vector<rc::PixelObservation> narrow{obs[0], obs[0]};
    narrow[1].view.t += glm::dvec3(0.1, 0, 0);
    ASSERT_TRUE(project(m.images[0], m.cameras[0], X, &narrow[0].xy));
    narrow[1].xy = narrow[0].xy + glm::dvec2(660 * 0.1 / glm::length(m.images[0].R * X + m.images[0].t), 0);
    EXPECT_FALSE(rc::triangulatePoint(narrow));
}

// Rendered photos (640x480, one ring at 35 degrees) of the turntable with 8 markers of 40 mm.
TEST(Markers, DetectorOnRenderedPhotosAndScaleWithTheTrueCameras) {
    PhotoSetSpec spec;
    spec.width = 640, spec.height = 480;
    spec.ringElevationsDeg = {35.0};
    spec.photosPerRing = 6;
    spec.markerSizeMm = 40.0;
    const auto dir = scratchDir("rc_markers_detect");
    auto set = makePhotoSet(dir / "photos", spec);
    ASSERT_TRUE(set.ok()) << set.message();
    ASSERT_EQ(set->markers.size(), 8u);
    auto dict = rc::arucoDictionary("4X4_50");
    ASSERT_TRUE(dict.ok());
    std::vector<double> errs, borderErrs;
    size_t visible = 0, found = 0, wrong = 0, withBorder = 0;
    for (size_t i = 0; i < set->photos.size(); ++i) {
        const TruthCamera& c = set->cameras[i];
        auto det = rc::detectArucoMarkers(set->photos[i], *dict);
        ASSERT_TRUE(det.ok()) << det.message();
        for (const auto& m : set->markers) {
            // Visible: every corner in frame (5 px margin) and not hidden by the object.
            std::array<glm::dvec2, 4> px;
            bool seen = true;
            for (int k = 0; k < 4; ++k) {
                const glm::dvec3 X = m.corners[size_t(k)], p = c.R * X + c.t;
                px[size_t(k)] = {c.fx * p.x / p.z + c.cx, c.fy * p.y / p.z + c.cy};
                seen &= p.z > 0 && px[size_t(k)].x > 5 && px[size_t(k)].y > 5 && px[size_t(k)].x < c.width - 5 && px[size_t(k)].y < c.height - 5;
                const glm::dvec3 C = c.centre(), d = glm::normalize(X - C);
                seen &= std::abs(set->rays->cast(C, d, nullptr) - glm::length(X - C)) < 0.5;
            }
            const rc::DetectedMarker* d = nullptr;
            for (const auto& x : *det)
                if (x.id == m.id) d = &x;
            if (!seen) continue;
            ++visible;
            if (!d) continue;
            ++found;
            for (int k = 0; k < 4; ++k) errs.push_back(glm::length(d->corners[size_t(k)] - px[size_t(k)]));
            // The border's centre square: the true corners pulled towards the centre to 5/6 of the side.
            if (d->borderFraction > 0) {
                ++withBorder;
                EXPECT_NEAR(d->borderFraction, 5.0 / 6.0, 1e-12);
                glm::dvec3 mc(0.0);
                for (const auto& X : m.corners) mc += X / 4.0;
                for (int k = 0; k < 4; ++k) {
                    const glm::dvec3 X = mc + d->borderFraction * (m.corners[size_t(k)] - mc), p = c.R * X + c.t;
                    borderErrs.push_back(glm::length(d->borderCorners[size_t(k)] - glm::dvec2(c.fx * p.x / p.z + c.cx, c.fy * p.y / p.z + c.cy)));
                }
            }
        }
        for (const auto& x : *det) wrong += x.id < 0 || x.id >= int(set->markers.size());
    }
    ASSERT_FALSE(errs.empty());
    std::sort(errs.begin(), errs.end());
    const double med = errs[errs.size() / 2], p90 = errs[errs.size() * 9 / 10], mx = errs.back();
    ASSERT_FALSE(borderErrs.empty());
    std::sort(borderErrs.begin(), borderErrs.end());
    const double bmed = borderErrs[borderErrs.size() / 2], bmax = borderErrs.back();
    std::printf("detector (6 photos 640x480, 40 mm markers at about 1.6 px/mm): %zu of %zu unoccluded markers found, %zu wrong ids; corner error median %.3f "
                "p90 %.3f max %.3f px; border centre square in %zu of them, corner error median %.3f max %.3f px\n",
                found, visible, wrong, med, p90, mx, withBorder, bmed, bmax);
    EXPECT_GE(double(withBorder), 0.9 * double(found));
    EXPECT_LT(bmed, 0.3);
    EXPECT_LT(bmax, 1.0);
    EXPECT_EQ(wrong, 0u);
    EXPECT_GE(double(found), 0.9 * double(visible));
    EXPECT_LT(med, 0.3);
    EXPECT_LT(mx, 1.0);

    // The library on the same photos with the true cameras (whose unit is the mm): scale 1, +Y up.
    ASSERT_TRUE(writeTruthWorkspace(*set, dir / "ws", false).ok());
    rc::MarkerSettings s;
    s.spec = {"4X4_50", 40.0};
    auto r = rc::scaleFromMarkers(dir / "ws", s);
    ASSERT_TRUE(r.ok()) << r.message();
    const double upErr = angleDeg(r->upInModel, {0, 1, 0});
    const glm::dvec3 origin = r->toMarkerFrame.apply(glm::dvec3(0, set->tableHeightMm, 0)); // the table under the object's centre
    std::printf("truth workspace: %zu markers, %zu corners (%.3f px rms), %zu of %zu edges from border squares, scale %.5f (error %+.3f %%), edge residual rms %.3f %% max %.3f %%, plane rms "
                "%.3f mm, up error %.4f deg, origin error %.2f mm (%s)\n",
                r->markers.size(), r->cornersTriangulated, r->cornerReprojectionRmsPx, r->edgesFromBorder, r->edges, r->scale, 100 * (r->scale - 1), r->edgeResidualRmsPercent,
                r->edgeResidualMaxPercent, r->planeRmsMm, upErr, glm::length(origin), r->originFrom.c_str());
    EXPECT_EQ(r->markers.size(), 8u);
    // The goal, 0.2 %. From the outer squares alone the size scale kept a bias of +0.31 % here
    // (the photos' tone curve moves the edges' half-level crossings into the black); the border's centre
    // squares do not move with it.
    EXPECT_GE(2 * r->edgesFromBorder, r->edges);
    EXPECT_LT(std::abs(r->scale - 1), 0.002);
    EXPECT_LT(upErr, 0.2);
    EXPECT_LT(r->planeRmsMm, 0.2);
    // The origin is the median of the sparse points above the plane: within 10 mm of the lumpy object's
    // nominal centre (its mean radius is 75 mm).
    EXPECT_LT(glm::length(origin), 10.0);
    EXPECT_LT(angleDeg(r->toMarkerFrame.rotation * glm::dvec3(1, 0, 0), {1, 0, 0}), 0.5);

    s.distance = rc::KnownDistance{0, 4, 2 * spec.markerRingRadiusMm}; // opposite markers
    auto d = rc::scaleFromMarkers(dir / "ws", s);
    ASSERT_TRUE(d.ok()) << d.message();
    std::printf("truth workspace, --scale 0:4=%g: scale %.5f (error %+.3f %%); the size gives %.3f mm\n", 2 * spec.markerRingRadiusMm, d->scale,
                100 * (d->scale - 1), d->distanceMeasuredWithSizeScaleMm);
    EXPECT_EQ(d->scaleSource, "--scale 0:4");
    EXPECT_LT(std::abs(d->scale - 1), 0.002);

    s.distance.reset();
    s.spec.dictionary = "6X6_250";
    auto none = rc::scaleFromMarkers(dir / "ws", s);
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.message(), "no ArUco markers of dictionary 6X6_250 (40 mm) found in the 6 photos");
}

TEST(Markers, OptionParsing) {
    auto a = rc::parseMarkerSpec("aruco:5X5_100:25.5");
    ASSERT_TRUE(a.ok()) << a.message();
    EXPECT_EQ(a->dictionary, "5X5_100");
    EXPECT_EQ(a->sizeMm, 25.5);
    auto b = rc::parseMarkerSpec("aruco:ARUCO_ORIGINAL");
    ASSERT_TRUE(b.ok()) << b.message();
    EXPECT_EQ(b->sizeMm, 0.0);
    auto d = rc::parseKnownDistance("3:11=250.25");
    ASSERT_TRUE(d.ok()) << d.message();
    EXPECT_EQ(d->a, 3);
    EXPECT_EQ(d->b, 11);
    EXPECT_EQ(d->mm, 250.25);
}

TEST(ReconstructMarkers, BadMarkerAndScaleValuesExit2BeforeAnyWork) {
    const auto dir = scratchDir("rc_marker_flags");
    const std::string base = vitrineBinary().string() + " reconstruct " + (dir / "a.jpg").string() + " " + (dir / "b.jpg").string() + " " +
                             (dir / "c.jpg").string() + " --out " + (dir / "out").string();
    const std::vector<std::pair<std::string, std::string>> cases{
        {"--markers aruco:9X9_7:40", "--markers: unknown ArUco dictionary '9X9_7'; valid: 4X4_50, 4X4_100"},
        {"--markers aruco:4X4_50:-3", "--markers: the marker size must be a positive number of millimetres; got '-3'"},
        {"--markers aruco:4X4_50:inf", "the marker size must be a positive number"},
        {"--markers aruco:4X4_50:40mm", "the marker size must be a positive number"},
        {"--markers apriltag:36h11", "--markers must be aruco:DICT[:SIZE_MM]"},
        {"--markers aruco:6X6_250", "--markers 6X6_250 without a size needs --scale A:B=MM"},
        {"--scale 2:2=100", "--scale: the two markers must differ"},
        {"--scale 0:x=100", "--scale: marker ids must be whole numbers"},
        {"--scale 0:5=nan", "--scale: the distance must be a positive number"},
        {"--scale 0:5=0", "--scale: the distance must be a positive number"},
        {"--scale 250", "--scale must be A:B=MM"},
    };
    for (const auto& [flags, message] : cases) {
        std::string out;
        EXPECT_EQ(runCommand(base + " " + flags, &out), 2) << flags << "\n" << out;
        EXPECT_TRUE(contains(out, message)) << flags << "\n" << out;
        EXPECT_FALSE(fs::exists(dir / "out")) << flags;
    }
    std::string out;
    runCommand(base + " --markers aruco:9X9_7:40", &out);
    EXPECT_TRUE(contains(out, "6X6_250") && contains(out, "ARUCO_ORIGINAL")) << "the message lists the valid names: " << out;
}

} // namespace
} // namespace vitrine::test
