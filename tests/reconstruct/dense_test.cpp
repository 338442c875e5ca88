// The dense stage through COLMAP's fusion, on the true cameras: our PatchMatch stereo (estimateDense)
// writes its maps into a truth workspace (photo_set.h: the rendered photos, the true poses and sparse
// points), `colmap stereo_fusion` fuses them and `colmap poisson_mesher` meshes the points. Measured in the
// sense of the DTU benchmark (Aanæs et al. 2016): accuracy, the distance of each fused point to the true
// surface; completeness, the fraction of the true object's visible surface within 0.5 mm of the mesh.
#include "photo_set.h"
#include "surface_samples.h"
#include "testsupport.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/reconstruct/dense.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

TEST(ReconstructDense, patchMatchMapsFuseIntoTheTrueSurface) {
    // 12 photos of 640x480 around a 150 mm object at 400 mm: about 0.6 mm per pixel, so the figures
    // below are about a pixel's footprint; the 0.15 mm/px set scales them down (docs/reconstruct.md).
    PhotoSetSpec spec;
    spec.width = 640, spec.height = 480;
    spec.ringElevationsDeg = {20.0, 45.0};
    spec.photosPerRing = 6;
    const fs::path dir = scratchDir("rc_dense");
    auto set = makePhotoSet(dir / "photos", spec);
    ASSERT_TRUE(set.ok()) << set.message();
    ASSERT_TRUE(writeTruthWorkspace(*set, dir / "ws", false));

    const auto t0 = std::chrono::steady_clock::now();
    rc::DenseSettings ds;
    ds.mvs.threads = 2;
    ds.mvs.maxSourceViews = 4;
    ds.selection.maxSourceViews = 4;
    auto dense = rc::estimateDense(dir / "ws", ds);
    ASSERT_TRUE(dense.ok()) << dense.message();
    const double mvsSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Each stage's time as it ends, so that a run killed at its time limit still says where the time went.
    std::printf("dense: the MVS took %.1f s\n", mvsSeconds);
    std::fflush(stdout);
    ASSERT_EQ(dense->views.size(), set->cameras.size());
    double meanCoverage = 0;
    for (const auto& v : dense->views) {
        EXPECT_GE(v.sources, 2) << v.image;
        meanCoverage += v.coverage / double(dense->views.size());
    }

    rc::FuseSettings fs_;
    fs_.colmap.threads = 2;
    fs_.poissonDepth = 9;
    const auto t1 = std::chrono::steady_clock::now();
    auto fused = rc::fuseAndMesh(dir / "ws", fs_);
    ASSERT_TRUE(fused.ok()) << fused.message();
    std::printf("dense: fusion and Poisson meshing took %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    std::fflush(stdout);
    auto points = rc::readFusedPly(fused->fusedPly);
    ASSERT_TRUE(points.ok()) << points.message();

    // Accuracy: fused points to the true surface (object and turntable).
    const pipeline::master::AabbTree truth(set->surface);
    std::vector<double> acc;
    for (const auto& p : *points) acc.push_back(std::sqrt(truth.closest(glm::dvec3(p.position)).distance2));
    double meanAcc = 0;
    for (double d : acc) meanAcc += d / double(acc.size());

    // Completeness: area samples of the true surface that at least two cameras see (object and turntable
    // apart), to the Poisson mesh and to the fused points.
    auto meshScene = readScene(fused->meshPly);
    ASSERT_TRUE(meshScene.ok()) << meshScene.message();
    auto mesh = pipeline::master::meshFromScene(*meshScene);
    ASSERT_TRUE(mesh.ok()) << mesh.message();
    const pipeline::master::AabbTree recon(*mesh);
    const auto samples = visibleSurfaceSamples(*set, 100000, 2);
    std::vector<double> toMesh(samples.size());
    for (size_t i = 0; i < samples.size(); ++i)
        toMesh[i] = std::sqrt(recon.closest(samples[i].position).distance2);
    std::vector<glm::dvec3> cloud;
    for (const auto& p : *points)
        cloud.push_back(glm::dvec3(p.position));
    const auto toCloud = distancesToPoints(samples, cloud);
    // The DTU-style thresholds: 0.5 mm (the issue's), and 2 mm, about 3 px of this set's 0.6 mm footprint
    // (0.5 mm at the 0.15 mm/px).
    const Completeness mesh05 = completenessWithin(samples, toMesh, 0.5),
                       mesh2 = completenessWithin(samples, toMesh, 2.0);
    const Completeness points05 = completenessWithin(samples, toCloud, 0.5),
                       points2 = completenessWithin(samples, toCloud, 2.0);
    std::printf("dense: %zu views, mean coverage %.3f, %.1f s (%.2f CPU-s per MP per source); fused %zu "
                "points, accuracy mean %.3f mm, "
                "median %.3f, p90 %.3f mm; Poisson %zu faces\n",
                dense->views.size(), meanCoverage, mvsSeconds, dense->cpuSecondsPerMegapixelPerSource,
                points->size(), meanAcc, percentile(acc, 0.5), percentile(acc, 0.9), mesh->faces.size());
    std::printf("completeness (%zu object, %zu turntable samples): mesh within 0.5 mm object %.3f turntable "
                "%.3f, within 2 mm object %.3f "
                "turntable %.3f; fused points within 0.5 mm object %.3f turntable %.3f, within 2 mm object "
                "%.3f turntable %.3f\n",
                mesh2.objectSamples, mesh2.turntableSamples, mesh05.object, mesh05.turntable, mesh2.object,
                mesh2.turntable, points05.object, points05.turntable, points2.object, points2.turntable);
    // Measured (shared 2-core machine): 130,040 points, accuracy median 0.031 mm, p90 0.099 mm, mean 0.076
    // mm; fused points within 0.5 mm of 0.476 of the object and 0.618 of the turntable, within 2 mm of 0.768
    // and 0.968; the mesh within 0.5 mm of 0.728 and 0.962, within 2 mm of 0.743 and 0.970. With fusion's
    // former 2 px reprojection error: 63,760 points, mean 0.102 mm, points within 0.5 mm of 0.333 and 0.281
    // (one point per about 4x4 pixels; docs/reconstruct.md, "Coverage"), within 2 mm of 0.791 and 0.969, the
    // mesh of 0.786 and 0.971 within 2 mm. The object's loss is its underside, seen at grazing angles from
    // 2-3 cameras of this set's 60-degree steps. Without the half-pixel shift at fusion the median was 0.44
    // mm (at 320x240).
    EXPECT_GT(points->size(), 100000u);
    EXPECT_GT(meanCoverage, 0.3);
    EXPECT_LT(percentile(acc, 0.5), 0.1);
    EXPECT_LT(percentile(acc, 0.9), 0.3);
    EXPECT_GT(mesh2.object, 0.68);
    EXPECT_GT(mesh05.object, 0.65);
    EXPECT_GT(mesh2.turntable, 0.9);
    EXPECT_GT(points2.object, 0.7);
    EXPECT_GT(points05.object, 0.42);
    EXPECT_GT(points05.turntable, 0.5);
}

TEST(ReconstructDense, refusesAWorkspaceWithoutAModel) {
    const fs::path dir = scratchDir("rc_dense_bad");
    fs::create_directories(dir / "ws" / "images");
    auto r = rc::estimateDense(dir / "ws", {});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("sparse"), std::string::npos) << r.message();
}

} // namespace
} // namespace vitrine::test
