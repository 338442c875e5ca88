// Remeshing: counts, edge lengths and MEASURED distances in mm on generated meshes and the bunny.
#include "mesh_fixtures.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/remesh.h"
#include "vitrine/pipeline/master/repair.h"
#include "vitrine/pipeline/master/surface_sample.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace vitrine;
using namespace vitrine::pipeline::master;

namespace {
using test::fromPrimitive;
// Largest |distance to centre - radius| over vertices and face centroids (exact for a sphere).
double sphereDeviation(const TriMesh& m, double radius) {
    double dev = 0;
    for (auto& p : m.positions) dev = std::max(dev, std::abs(glm::length(p) - radius));
    for (auto& f : m.faces) dev = std::max(dev, std::abs(glm::length((m.positions[f[0]] + m.positions[f[1]] + m.positions[f[2]]) / 3.0) - radius));
    return dev;
}
bool isClosedManifold(const TriMesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (auto& f : m.faces)
        for (int k = 0; k < 3; ++k) if (++directed[{f[k], f[(k + 1) % 3]}] > 1) return false;
    for (auto& [e, n] : directed) if (!directed.count({e.second, e.first})) return false;
    return true;
}
} // namespace

TEST(Remesh, sphereReachesTargetLengthWithinTheDistanceBound) {
    const TriMesh in = fromPrimitive(test::icosphere(20.0f, 5)); // 20480 faces, edges ~0.7 mm
    RemeshSettings s;
    s.targetEdge = 2.0;
    s.maxDistance = 0.05;
    RemeshReport r;
    auto out = remesh(in, s, &r);
    ASSERT_TRUE(out) << out.message();
    EXPECT_TRUE(isClosedManifold(*out));
    EXPECT_TRUE(r.boundMet) << r.inputToOutputMax << " " << r.outputToInputMax;
    std::printf("sphere: %zu -> %zu faces, edge mean %.3f sd %.3f, in->out max %.4f mean %.4f, out->in max %.4f, splits %zu collapses %zu flips %zu refused %zu/%zu refine %zu (%zu rounds) %.2f s\n",
                in.faces.size(), r.outputFaces, r.edges.mean, r.edges.stddev, r.inputToOutputMax, r.inputToOutputMean, r.outputToInputMax,
                r.splits, r.collapses, r.flips, r.collapsesRefused, r.flipsRefused, r.refinementSplits, r.refinementRounds, r.seconds);
    EXPECT_LE(r.inputToOutputMax, 0.05);
    EXPECT_LE(r.outputToInputMax, 0.05);
    // Curvature radius 20 mm, sagitta 0.025 mm: chords of 2 sqrt(2 * 20 * 0.025) = 2 mm: the target.
    EXPECT_NEAR(r.edges.mean, 2.0, 0.35);
    EXPECT_LT(r.edges.relStddev, 0.25);
    EXPECT_LT(r.outputFaces, in.faces.size() / 3);
    // Independent check of the reported distance against the analytic sphere.
    EXPECT_LT(sphereDeviation(*out, 20.0), 0.05 + 0.02 /* input's own chord error */);
}

TEST(Remesh, uniformUnboundedRemeshingExceedsTheBoundThatTheBoundedOneKeeps) {
    const TriMesh in = fromPrimitive(test::icosphere(10.0f, 4));
    RemeshSettings s;
    s.targetEdge = 3.0;
    s.adaptive = false;
    s.maxDistance = 0; // as CGAL: uniform and unbounded
    RemeshReport loose;
    auto a = remesh(in, s, &loose);
    ASSERT_TRUE(a) << a.message();
    EXPECT_GT(loose.inputToOutputMax, 0.05); // 3 mm chords on a 10 mm radius: ~0.1 mm sagitta
    s.maxDistance = 0.05;
    RemeshReport tight;
    auto b = remesh(in, s, &tight);
    ASSERT_TRUE(b) << b.message();
    EXPECT_TRUE(tight.boundMet);
    EXPECT_LE(tight.inputToOutputMax, 0.05);
    EXPECT_GT(tight.refinementSplits + tight.collapsesRefused, 0u);
}

TEST(Remesh, cubeKeepsSharpEdgesAndCorners) {
    const TriMesh in = fromPrimitive(test::gridCube(10.0f, 8));
    RemeshSettings s;
    s.targetEdge = 1.5;
    s.maxDistance = 0.01;
    RemeshReport r;
    auto out = remesh(in, s, &r);
    ASSERT_TRUE(out) << out.message();
    EXPECT_EQ(r.featureEdges, 12u * 8u);
    EXPECT_TRUE(r.boundMet);
    EXPECT_LE(r.inputToOutputMax, 0.01);
    // All 8 corners survive exactly.
    int corners = 0;
    for (auto& p : out->positions) corners += std::abs(std::abs(p.x) - 10) < 1e-9 && std::abs(std::abs(p.y) - 10) < 1e-9 && std::abs(std::abs(p.z) - 10) < 1e-9;
    EXPECT_EQ(corners, 8);
    EXPECT_TRUE(isClosedManifold(*out));
}

TEST(Remesh, carriesVertexColoursFromTheInput) {
    TriMesh in = fromPrimitive(test::icosphere(10.0f, 4));
    for (auto& p : in.positions) in.colors.push_back(p.z > 0 ? glm::vec4(1, 0, 0, 1) : glm::vec4(0, 0, 1, 1));
    RemeshSettings s;
    s.targetEdge = 1.0;
    auto out = remesh(in, s);
    ASSERT_TRUE(out) << out.message();
    ASSERT_TRUE(out->hasColors());
    int wrong = 0;
    for (size_t i = 0; i < out->positions.size(); ++i) {
        const double z = out->positions[i].z;
        if (std::abs(z) < 1.0) continue; // the blend zone
        wrong += z > 0 ? out->colors[i].r < 0.99f : out->colors[i].b < 0.99f;
    }
    EXPECT_EQ(wrong, 0);
}

TEST(Remesh, openMeshKeepsItsBoundary) {
    TriMesh in = fromPrimitive(test::icosphere(10.0f, 4));
    std::vector<std::array<std::uint32_t, 3>> keep;
    for (auto& f : in.faces) if (in.positions[f[0]].z < 5 && in.positions[f[1]].z < 5 && in.positions[f[2]].z < 5) keep.push_back(f);
    in.faces = keep;
    compactVertices(in);
    const size_t loopsBefore = boundaryLoops(in).size();
    RemeshSettings s;
    s.targetEdge = 1.2;
    RemeshReport r;
    auto out = remesh(in, s, &r);
    ASSERT_TRUE(out) << out.message();
    EXPECT_EQ(boundaryLoops(*out).size(), loopsBefore);
    EXPECT_GT(r.boundaryEdges, 0u);
    EXPECT_TRUE(r.boundMet) << r.inputToOutputMax << " " << r.outputToInputMax;
}

// Issue 16: the bound holds between the sample points, not only at them. A 20 mm square rippled with a
// 4 mm wavelength and 0.3 mm amplitude (a finely folded scan, 0.33 mm grid) remeshed with a 3 mm target:
// the faces the iterations leave bridge the ripples (minEdge 0.75 mm is longer than the 0.52 mm chord the
// curvature asks for), so the enforcement must bring the face interiors, not just vertices and centroids,
// within 0.05 mm. The dense figures (200k random points per surface, their own seed) decide boundMet.
TEST(Remesh, rippledScanMeetsTheBoundAtDenseRandomPointsNotOnlyAtVertices) {
    TriMesh in;
    const int n = 60;
    const double h = 10, lambda = 4, amp = 0.3;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = -h + 2 * h * i / n, y = -h + 2 * h * j / n;
            in.positions.push_back({x, y, amp * std::sin(2 * M_PI * x / lambda) * std::sin(2 * M_PI * y / lambda)});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const auto a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + n + 2, d = a + n + 1;
            in.faces.push_back({a, b, c});
            in.faces.push_back({a, c, d});
        }
    RemeshSettings s;
    s.targetEdge = 3.0;
    s.maxDistance = 0.05;
    s.iterations = 3;
    RemeshReport r;
    auto out = remesh(in, s, &r);
    ASSERT_TRUE(out) << out.message();
    std::printf("ripples: %zu -> %zu faces, refine %zu (%zu rounds); vertex/centroid max %.4f / %.4f; dense max %.4f / %.4f, beyond %.5f / %.5f; %.2f s\n",
                in.faces.size(), r.outputFaces, r.refinementSplits, r.refinementRounds, r.inputToOutputMax, r.outputToInputMax,
                r.inputToOutputDense.max, r.outputToInputDense.max, r.inputToOutputDense.fractionBeyond, r.outputToInputDense.fractionBeyond, r.seconds);
    EXPECT_GT(r.refinementSplits, 0u); // the iterations alone did not meet it
    EXPECT_EQ(r.inputToOutputDense.samples, 200000u);
    EXPECT_EQ(r.outputToInputDense.samples, 200000u);
    EXPECT_LE(r.inputToOutputDense.max, 0.05);
    EXPECT_LE(r.outputToInputDense.max, 0.05);
    EXPECT_EQ(r.inputToOutputDense.fractionBeyond, 0.0);
    EXPECT_EQ(r.outputToInputDense.fractionBeyond, 0.0);
    EXPECT_TRUE(r.boundMet);
    // The dense max never reads below the vertex/centroid one (it includes those points).
    EXPECT_GE(r.inputToOutputDense.max, r.inputToOutputMax);
    EXPECT_GE(r.outputToInputDense.max, r.outputToInputMax);
    // A second, independent draw (another seed, twice the points) agrees within 10 % of the bound.
    const AabbTree inTree(in), outTree(*out);
    DenseDistanceSettings other;
    other.samples = 400000;
    other.seed = 2026;
    EXPECT_LE(denseDistanceToSurface(in, outTree, 0.05, other).max, 0.055);
    EXPECT_LE(denseDistanceToSurface(*out, inTree, 0.05, other).max, 0.055);

    // Without the enforcement the same remesh leaves the bound, and boundMet says so from the dense
    // figures: the report cannot pass by construction.
    s.refineRounds = 0;
    RemeshReport raw;
    ASSERT_TRUE(remesh(in, s, &raw));
    std::printf("ripples without enforcement: vertex/centroid max %.4f / %.4f; dense max %.4f / %.4f, beyond %.5f / %.5f\n",
                raw.inputToOutputMax, raw.outputToInputMax, raw.inputToOutputDense.max, raw.outputToInputDense.max,
                raw.inputToOutputDense.fractionBeyond, raw.outputToInputDense.fractionBeyond);
    EXPECT_GT(raw.outputToInputDense.max, 0.05);
    EXPECT_GT(raw.outputToInputDense.fractionBeyond, 0.0);
    EXPECT_FALSE(raw.boundMet);
}
