// The dense stage through COLMAP's fusion, on the true cameras: our PatchMatch stereo (estimateDense)
// writes its maps into a truth workspace (photo_set.h: the rendered photos, the true poses and sparse
// points), `colmap stereo_fusion` fuses them and `colmap poisson_mesher` meshes the points. Measured in the
// sense of the DTU benchmark (Aanæs et al. 2016): accuracy, the distance of each fused point to the true
// surface; completeness, the fraction of the true object's visible surface within 0.5 mm of the mesh.
#include "photo_set.h"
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
    ASSERT_EQ(dense->views.size(), set->cameras.size());
    double meanCoverage = 0;
    for (const auto& v : dense->views) {
        EXPECT_GE(v.sources, 2) << v.image;
        meanCoverage += v.coverage / double(dense->views.size());
    }

    rc::FuseSettings fs_;
    fs_.colmap.threads = 2;
    fs_.poissonDepth = 9;
    auto fused = rc::fuseAndMesh(dir / "ws", fs_);
    ASSERT_TRUE(fused.ok()) << fused.message();
    auto points = rc::readFusedPly(fused->fusedPly);
    ASSERT_TRUE(points.ok()) << points.message();

    // Accuracy: fused points to the true surface (object and turntable).
    const pipeline::master::AabbTree truth(set->surface);
    std::vector<double> acc;
    for (const auto& p : *points) acc.push_back(std::sqrt(truth.closest(glm::dvec3(p.position)).distance2));
    double meanAcc = 0;
    for (double d : acc) meanAcc += d / double(acc.size());

    // Completeness: the object's vertices that at least two cameras see, to the Poisson mesh.
    auto meshScene = readScene(fused->meshPly);
    ASSERT_TRUE(meshScene.ok()) << meshScene.message();
    auto mesh = pipeline::master::meshFromScene(*meshScene);
    ASSERT_TRUE(mesh.ok()) << mesh.message();
    const pipeline::master::AabbTree recon(*mesh);
    // The fused points as degenerate triangles: the same closest-point tree answers point-cloud distances.
    pipeline::master::TriMesh cloud;
    for (const auto& p : *points) {
        cloud.faces.push_back({std::uint32_t(cloud.positions.size()), std::uint32_t(cloud.positions.size()), std::uint32_t(cloud.positions.size())});
        cloud.positions.push_back(glm::dvec3(p.position));
    }
    const pipeline::master::AabbTree cloudTree(cloud);
    std::vector<double> toMesh, toCloud;
    // The DTU-style threshold scaled to this set's footprint: 2 mm is about 3 px here (0.5 mm at the
    // issue's 0.15 mm/px).
    constexpr double kCompleteMm = 2.0;
    size_t visible = 0, within = 0;
    for (const glm::dvec3& v : set->object.positions) {
        if (camerasSeeing(*set, v) < 2) continue;
        ++visible;
        const double toSurface = std::sqrt(recon.closest(v).distance2);
        within += toSurface <= kCompleteMm;
        toMesh.push_back(toSurface);
        toCloud.push_back(std::sqrt(cloudTree.closest(v).distance2));
    }
    const double completeness = visible ? double(within) / double(visible) : 0.0;
    std::printf("dense: %zu views, mean coverage %.3f, %.1f s (%.2f CPU-s per MP per source); fused %zu points, accuracy mean %.3f mm, "
                "median %.3f, p90 %.3f mm; Poisson %zu faces; completeness (within 2 mm, about 3 px) %.3f of %zu visible vertices\n",
                dense->views.size(), meanCoverage, mvsSeconds, dense->cpuSecondsPerMegapixelPerSource, points->size(), meanAcc,
                percentile(acc, 0.5), percentile(acc, 0.9), mesh->faces.size(), completeness, visible);
    std::printf("truth -> mesh: median %.3f p90 %.3f mm; truth -> fused points: median %.3f p90 %.3f mm\n", percentile(toMesh, 0.5),
                percentile(toMesh, 0.9), percentile(toCloud, 0.5), percentile(toCloud, 0.9));
    // Measured (shared 2-core machine): 63,058 points, accuracy median 0.032 mm, p90 0.112 mm, mean 0.101 mm;
    // completeness 0.80 within 2 mm. The thresholds leave about 3x on accuracy; completeness is bounded by
    // this set's 60-degree steps between photos of a ring (the grazing sides get few consistent views).
    // Without the half-pixel shift at fusion the median was 0.44 mm (at 320x240).
    EXPECT_GT(points->size(), 20000u);
    EXPECT_GT(meanCoverage, 0.3);
    EXPECT_LT(percentile(acc, 0.5), 0.1);
    EXPECT_LT(percentile(acc, 0.9), 0.3);
    EXPECT_GT(completeness, 0.75);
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
