// Our depth/normal map writer against COLMAP's reader: the true depth and normal maps of a rendered set
// (ray-cast, photo_set.h) are written into a dense workspace built from the true cameras, fused by
// `colmap stereo_fusion` and meshed by `colmap poisson_mesher` (fuseAndMesh). The fused points must lie on
// the true surface (mean and 95th-percentile distance, mm) and cover the object; a map written in the
// wrong layout (rows for columns, interleaved for planar), the ray distance for z, or normals facing
// away would make fusion reject or misplace points and fail these bounds.
#include "photo_set.h"
#include "testsupport.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

constexpr double kMaxMeanDistanceMm = 0.1;
constexpr double kMaxP95DistanceMm = 0.3;
// Coverage counts the object's vertices that at least kMinViews cameras see: stereo_fusion keeps a point only
// when min_num_pixels (5) pixels agree, and its traversal takes at most one pixel per image for a point.
constexpr int kMinViews = 5;
constexpr double kMinCoverage = 0.9;
constexpr double kCoverageRadiusMm = 2.0; // a vertex is covered when a fused point lies this close
constexpr double kMaxMeshMeanDistanceMm = 0.5;

TEST(FusionTruth, TrueMapsFuseOntoTheTrueSurface) {
    PhotoSetSpec spec;
    spec.width = 480, spec.height = 360;
    spec.photosPerRing = 8;
    const auto dir = scratchDir("rc_fusion");
    auto set = makePhotoSet(dir / "photos", spec);
    ASSERT_TRUE(set.ok()) << set.message();
    const fs::path ws = dir / "ws";
    auto w = writeTruthWorkspace(*set, ws, true);
    ASSERT_TRUE(w.ok()) << w.message();
    // Our reader reads back what our writer wrote.
    auto back = rc::readDenseMap(rc::depthMapPath(ws, set->cameras[3].name));
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_EQ(back->data, trueMaps(*set, set->cameras[3]).depth.data);

    rc::FuseSettings fs_;
    fs_.colmap.threads = 2;
    fs_.mapsAtPixelCentres = false; // trueMaps samples at the integer coordinates, as COLMAP's own stereo does
    fs_.poissonDepth = 6; // 5.4 mm cells over the 345 mm disc: enough to measure; depth 7 took 41-253 s on the shared machine
    // COLMAP's 2 px: with the 1 px default the cloud is twice as dense (82,834 points, mean 0.012 mm), and at
    // this coarse depth the trim at 7 then keeps a bubble closing the open base (mesh mean 0.95 mm); at
    // depth 9-10 it does not (docs/reconstruct.md, "Coverage"). A trim by distance to the points is open.
    fs_.maxReprojError = 2.0;
    auto r = rc::fuseAndMesh(ws, fs_);
    ASSERT_TRUE(r.ok()) << r.message();
    auto points = rc::readFusedPly(r->fusedPly);
    ASSERT_TRUE(points.ok()) << points.message();
    ASSERT_EQ(points->size(), r->fusedPoints);
    ASSERT_GT(points->size(), 1000u);

    const pipeline::master::AabbTree tree(set->surface);
    std::vector<double> d;
    for (const auto& p : *points) d.push_back(std::sqrt(tree.closest(glm::dvec3(p.position)).distance2));
    std::sort(d.begin(), d.end());
    double mean = 0;
    for (double x : d) mean += x;
    mean /= double(d.size());
    const double p95 = d[d.size() * 95 / 100];

    // Coverage: object vertices that kMinViews cameras see (ray-cast), with a fused point within the radius.
    std::unordered_map<long long, std::vector<glm::vec3>> grid;
    auto key = [](glm::dvec3 p) {
        const long long x = std::llround(std::floor(p.x / kCoverageRadiusMm)), y = std::llround(std::floor(p.y / kCoverageRadiusMm)),
                        z = std::llround(std::floor(p.z / kCoverageRadiusMm));
        return (x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL);
    };
    for (const auto& p : *points) grid[key(glm::dvec3(p.position))].push_back(p.position);
    size_t seen = 0, covered = 0;
    for (size_t v = 0; v < set->object.positions.size(); v += 7) {
        const glm::dvec3 X = set->object.positions[v];
        if (camerasSeeing(*set, X) < kMinViews) continue;
        ++seen;
        bool near = false;
        for (int dx = -1; dx <= 1 && !near; ++dx)
            for (int dy = -1; dy <= 1 && !near; ++dy)
                for (int dz = -1; dz <= 1 && !near; ++dz) {
                    auto it = grid.find(key(X + kCoverageRadiusMm * glm::dvec3(dx, dy, dz)));
                    if (it == grid.end()) continue;
                    for (const auto& p : it->second)
                        if (glm::length(glm::dvec3(p) - X) < kCoverageRadiusMm) {
                            near = true;
                            break;
                        }
                }
        if (near) ++covered;
    }
    ASSERT_GT(seen, 100u);
    const double coverage = double(covered) / double(seen);

    // The Poisson mesh: its vertices' distance to the true surface (trimmed where the samples are sparse).
    auto mesh = readPly(r->meshPly);
    ASSERT_TRUE(mesh.ok()) << mesh.message();
    ASSERT_FALSE(mesh->meshes.empty());
    const auto& mp = mesh->meshes[0].primitives.at(0);
    double meshMean = 0;
    for (const auto& p : mp.positions) meshMean += std::sqrt(tree.closest(glm::dvec3(p)).distance2);
    meshMean /= double(std::max<size_t>(1, mp.positions.size()));
    double fusion = 0, poisson = 0;
    for (const auto& st : r->stages) (st.stage == "stereo_fusion" ? fusion : poisson) = st.seconds;
    std::printf("fusion of true maps (%zu photos %dx%d): %zu points, distance to the true surface mean %.4f mm, p95 %.4f mm, max %.4f mm; "
                "coverage %.1f %% of %zu object vertices seen by 5 cameras; Poisson mesh %zu vertices, mean distance %.3f mm; stereo_fusion %.1f s, "
                "poisson_mesher %.1f s\n",
                set->photos.size(), spec.width, spec.height, points->size(), mean, p95, d.back(), 100 * coverage, seen, mp.positions.size(), meshMean, fusion,
                poisson);
    EXPECT_LT(mean, kMaxMeanDistanceMm);
    EXPECT_LT(p95, kMaxP95DistanceMm);
    EXPECT_GT(coverage, kMinCoverage);
    EXPECT_LT(meshMean, kMaxMeshMeanDistanceMm);
    EXPECT_GT(mp.positions.size(), 1000u);

    // A missing normal map is named before COLMAP runs.
    fs::remove(rc::normalMapPath(ws, set->cameras[5].name));
    auto missing = rc::fuseAndMesh(ws, fs_);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.message().find(rc::normalMapPath(ws, set->cameras[5].name).string() + ": missing"), std::string::npos) << missing.message();
}

} // namespace
} // namespace vitrine::test
