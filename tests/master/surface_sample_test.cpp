// The dense distance (pipeline/master/surface_sample.h): area-uniform samples and a measurement that
// sees what the vertex/centroid check (distanceToSurface) cannot.
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/surface_sample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace vitrine::pipeline::master;

namespace {
// An n x n grid of the square [-h, h]^2 at z = height(x, y), two triangles per cell, counter-clockwise
// seen from +z. keep(cell centre) false: the cell is left out (a hole).
TriMesh grid(double h, int n, const std::function<double(double, double)>& height,
             const std::function<bool(double, double)>& keep = [](double, double) { return true; }) {
    TriMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = -h + 2 * h * i / n, y = -h + 2 * h * j / n;
            m.positions.push_back({x, y, height(x, y)});
        }
    auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double cx = -h + 2 * h * (i + 0.5) / n, cy = -h + 2 * h * (j + 0.5) / n;
            if (!keep(cx, cy)) continue;
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}
double flat(double, double) { return 0.0; }
} // namespace

TEST(SurfaceSample, pointsAreUniformInAreaAndReproducible) {
    // Two triangles of areas 1 and 3 mm^2: a quarter of the points on the first.
    TriMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {10, 0, 0}, {13, 0, 0}, {10, 2, 0}};
    m.faces = {{0, 1, 2}, {3, 4, 5}};
    const auto a = areaUniformSamples(m, 40000, 7);
    ASSERT_EQ(a.size(), 40000u);
    size_t first = 0;
    for (const auto& p : a) {
        first += p.x < 5;
        // Every point lies inside its triangle.
        if (p.x < 5) EXPECT_LE(p.x + p.y / 2, 1 + 1e-12);
        else EXPECT_LE((p.x - 10) / 3 + p.y / 2, 1 + 1e-12);
        EXPECT_GE(p.y, 0);
    }
    EXPECT_NEAR(double(first) / 40000, 0.25, 0.01); // standard error 0.002
    // Inside the big triangle, the lower half (y < 1) holds 3/4 of its area.
    size_t low = 0, big = 0;
    for (const auto& p : a) if (p.x >= 5) { ++big; low += p.y < 1; }
    EXPECT_NEAR(double(low) / double(big), 0.75, 0.01);
    EXPECT_EQ(areaUniformSamples(m, 100, 7), areaUniformSamples(m, 100, 7));
    EXPECT_NE(areaUniformSamples(m, 100, 7), areaUniformSamples(m, 100, 8));
    TriMesh degenerate;
    degenerate.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    degenerate.faces = {{0, 1, 2}};
    EXPECT_TRUE(areaUniformSamples(degenerate, 10, 1).empty());
}

TEST(SurfaceSample, parallelPlanesAreMeasuredExactly) {
    const TriMesh a = grid(5, 4, flat), b = grid(5, 7, [](double, double) { return 0.08; });
    const AabbTree tb(b);
    DenseDistanceSettings s;
    s.samples = 5000;
    const DenseDistanceStats d = denseDistanceToSurface(a, tb, 0.05, s);
    EXPECT_NEAR(d.max, 0.08, 1e-12);
    EXPECT_NEAR(d.mean, 0.08, 1e-12);
    EXPECT_NEAR(d.rms, 0.08, 1e-12);
    EXPECT_EQ(d.fractionBeyond, 1.0);
    EXPECT_EQ(d.samples, 5000u);
    EXPECT_EQ(d.vertexSamples, a.positions.size() + a.faces.size());
    EXPECT_EQ(denseDistanceToSurface(a, tb, 0.1, s).fractionBeyond, 0.0);
    EXPECT_EQ(denseDistanceToSurface(a, tb, 0.0, s).fractionBeyond, 0.0); // no bound
}

// Issue 16: a master that lies on the scan at every vertex and centroid of both, yet leaves part of the
// scan's area uncovered. The scan is two triangles of a 20 mm square; the master is a 10 x 10 grid of it
// with a hole of radius 2 mm around the centre, away from the scan's corners and its two centroids
// (4.7 mm from the centre). The vertex/centroid check sees 0 mm both ways; the dense one sees the hole.
TEST(SurfaceSample, denseMeasurementSeesAnUncoveredFaceInteriorThatTheVertexCheckPasses) {
    const TriMesh scan = grid(10, 1, flat);
    const TriMesh master = grid(10, 10, flat, [](double x, double y) { return x * x + y * y > 4.0; });
    ASSERT_EQ(master.faces.size(), 2u * (100 - 4)); // the four cells around the centre are gone
    const AabbTree scanTree(scan), masterTree(master);
    const double bound = 0.05;
    // The old check passes: every scan vertex and centroid lies on the master and vice versa.
    EXPECT_LE(distanceToSurface(scan, masterTree).max, 1e-12);
    EXPECT_LE(distanceToSurface(master, scanTree).max, 1e-12);
    DenseDistanceSettings s;
    s.samples = 100000;
    const DenseDistanceStats d = denseDistanceToSurface(scan, masterTree, bound, s);
    // The hole is the 4 x 4 mm square of the four cells; its centre is 2 mm from the master.
    EXPECT_GT(d.max, 1.9);
    EXPECT_LE(d.max, 2.0 + 1e-9);
    // Area beyond 0.05 mm: the square shrunk by the bound, (4 - 0.1)^2 of 400 mm^2 = 3.80 %.
    EXPECT_NEAR(d.fractionBeyond, 3.9 * 3.9 / 400, 0.002); // standard error 0.0006
    // The master itself lies on the scan everywhere.
    const DenseDistanceStats back = denseDistanceToSurface(master, scanTree, bound, s);
    EXPECT_LE(back.max, 1e-12);
    EXPECT_EQ(back.fractionBeyond, 0.0);
}
