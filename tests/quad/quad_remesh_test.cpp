// Quad-dominant remeshing (pipeline/quad/quad_remesh.h) on generated shapes and the bunny: quad
// fraction, edge-length regularity, manifoldness, watertightness, orientation, deviation and budget.
#include "quad_fixtures.h"
#include "vitrine/pipeline/master/repair.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace vitrine::test {
namespace {

using pipeline::quad::quadRemesh;
using pipeline::quad::QuadRemeshReport;
using pipeline::quad::QuadRemeshSettings;
using pipeline::quad::triangulate;

struct Figures {
    QuadMesh quads;
    TriMesh tris;
    QuadRemeshReport report;
    Topology topo;
    double cv = 0, meanEdge = 0, hausdorffPercent = 0;
    size_t flipped = 0;
};

// Deviation with 200,000 random samples per surface plus every vertex (as `vitrine derive`).
// curvatureWeight < 0: the default setting.
Figures remesh(const TriMesh& input, size_t faces, const char* name, double curvatureWeight = -1) {
    Figures f;
    QuadRemeshSettings s;
    s.targetFaces = faces;
    if (curvatureWeight >= 0) s.curvatureWeight = curvatureWeight;
    auto r = quadRemesh(input, s, &f.report);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.message());
    if (!r) return f;
    f.quads = std::move(*r);
    f.tris = triangulate(f.quads);
    f.topo = topology(f.tris);
    f.cv = edgeLengthCv(f.quads, &f.meanEdge);
    pipeline::derive::DeviationSettings ds;
    ds.samplesPerSurface = 200000;
    auto dev = pipeline::derive::measureDeviation(input, f.tris, ds);
    EXPECT_TRUE(dev.ok());
    if (dev) f.hausdorffPercent = dev->percentOfDiagonal(dev->hausdorff);
    f.flipped = flippedFaces(input, f.tris);
    std::printf("%s: %zu faces (target %zu), %.1f %% quads, h %.3f mm, mean edge %.3f mm, CV %.3f, hausdorff %.3f %% of diagonal, "
                "boundary edges %zu, non-manifold edges %zu vertices %zu, flipped %zu, euler %ld, holes split %zu open %zu, %.2f s\n",
                name, f.quads.faces.size(), faces, 100 * f.quads.quadFraction(), f.report.edgeLength, f.meanEdge, f.cv, f.hausdorffPercent,
                f.topo.boundaryEdges, f.topo.nonManifoldEdges, f.topo.nonManifoldVertices, f.flipped, euler(f.quads), f.report.polygonsSplit,
                f.report.holesLeftOpen, f.report.seconds);
    return f;
}

void expectClosedManifold(const Figures& f) {
    EXPECT_EQ(f.topo.boundaryEdges, 0u);
    EXPECT_EQ(f.topo.nonManifoldEdges, 0u);
    EXPECT_EQ(f.topo.nonManifoldVertices, 0u);
    EXPECT_EQ(f.topo.duplicateFaces, 0u);
    EXPECT_EQ(f.topo.degenerateFaces, 0u);
}

TEST(QuadRemesh, sphereIsQuadDominantWatertightAndClose) {
    const TriMesh sphere = icosphereMesh(50.0, 5); // 20480 triangles
    const Figures f = remesh(sphere, 2000, "sphere");
    EXPECT_GE(f.quads.quadFraction(), 0.90);
    EXPECT_NEAR(double(f.quads.faces.size()), 2000.0, 400.0);
    EXPECT_LT(f.cv, 0.25);
    expectClosedManifold(f);
    EXPECT_EQ(euler(f.quads), 2);
    EXPECT_EQ(f.flipped, 0u);
    EXPECT_LT(f.hausdorffPercent, 0.48);
}

// Fraction of polygon edges parallel to a coordinate axis (the cube's edge directions) within 5 degrees.
double axisAlignedFraction(const QuadMesh& q) {
    size_t aligned = 0;
    const auto edges = polygonEdges(q);
    for (auto [a, b] : edges) {
        const glm::dvec3 d = glm::normalize(q.positions[b] - q.positions[a]);
        aligned += std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}) > std::cos(5.0 * M_PI / 180);
    }
    return double(aligned) / double(edges.size());
}

// 600 faces: h = 10 mm divides the 100 mm side. 500 faces: h = 10.95 mm does not (9.1 cells per side);
// the lattice, held on the sharp edges and corners, settles on whole cells (measured: 9 x 9 per side).
TEST(QuadRemesh, cubeQuadsFollowTheEdges) {
    const TriMesh cube = subdividedCube(100.0, 20); // 4800 triangles
    for (size_t target : {600, 500}) {
        const Figures f = remesh(cube, target, target == 600 ? "cube 600" : "cube 500");
        EXPECT_GE(f.quads.quadFraction(), 0.95);
        EXPECT_NEAR(double(f.quads.faces.size()), double(target), 0.2 * double(target));
        expectClosedManifold(f);
        EXPECT_EQ(euler(f.quads), 2);
        EXPECT_EQ(f.flipped, 0u);
        const double aligned = axisAlignedFraction(f.quads);
        std::printf("cube %zu: %.1f %% of edges within 5 deg of an axis\n", target, 100 * aligned);
        EXPECT_GE(aligned, 0.95);
        EXPECT_LT(f.hausdorffPercent, 0.48);
    }
}

TEST(QuadRemesh, torusKeepsItsGenus) {
    const TriMesh t = torus(40.0, 15.0, 160, 64); // 20480 triangles
    const Figures f = remesh(t, 1500, "torus");
    EXPECT_GE(f.quads.quadFraction(), 0.90);
    EXPECT_NEAR(double(f.quads.faces.size()), 1500.0, 300.0);
    EXPECT_LT(f.cv, 0.25);
    expectClosedManifold(f);
    EXPECT_EQ(euler(f.quads), 0);
    EXPECT_LT(double(f.flipped), 0.001 * double(f.tris.faces.size())); // measured: 0-1 of 3,000, at a singularity
}

// Fraction of the torus's polygon edges within 10 degrees of a principal direction (the circles
// around +Z and the circles around the tube's core).
double torusPrincipalFraction(const QuadMesh& q) {
    size_t aligned = 0;
    const auto edges = polygonEdges(q);
    for (auto [a, b] : edges) {
        const glm::dvec3 m = 0.5 * (q.positions[a] + q.positions[b]);
        const glm::dvec3 d = glm::normalize(q.positions[b] - q.positions[a]);
        const double c = std::abs(glm::dot(d, glm::normalize(glm::cross(glm::dvec3(0, 0, 1), glm::dvec3(m.x, m.y, 0)))));
        aligned += c > std::cos(10.0 * M_PI / 180) || c < std::sin(10.0 * M_PI / 180);
    }
    return double(aligned) / double(edges.size());
}

// No boundary, no sharp edge: the extrinsic smoothness (IM15 §3.1) aligns the field with the
// principal directions by itself (measured 91.8 % of the edges within 10 degrees; a field free to turn
// scores about chance, 21 %, which the former hierarchy's poorly smoothed coarse levels gave), and the
// optional curvature term (weight 2, its cap) keeps it aligned.
TEST(QuadRemesh, torusFollowsPrincipalCurvature) {
    const TriMesh t = torus(40.0, 15.0, 160, 64);
    const Figures byDefault = remesh(t, 1500, "torus, default");
    const Figures pulled = remesh(t, 1500, "torus, curvature weight 2", 2.0);
    const double fDefault = torusPrincipalFraction(byDefault.quads), fPulled = torusPrincipalFraction(pulled.quads);
    std::printf("torus: %.1f %% (default) / %.1f %% (curvature weight 2) of edges within 10 deg of a principal direction\n", 100 * fDefault,
                100 * fPulled);
    for (const Figures* f : {&byDefault, &pulled}) {
        EXPECT_GE(f->quads.quadFraction(), 0.90);
        expectClosedManifold(*f);
        EXPECT_EQ(euler(f->quads), 0);
        EXPECT_LT(f->hausdorffPercent, 0.48);
    }
    EXPECT_GE(fDefault, 0.85);
    EXPECT_GE(fPulled, 0.85);
}

// A scan's noise leaves isolated edges above the feature angle. They must not pin lattice corners:
// only crease chains at least 2 h long are features (quad_remesh.cpp, buildLevel0). A sphere with
// radial noise and a low feature angle (30 degrees) has hundreds of such edges (measured: 504
// constrained vertices and 86.0 % quads with every sharp edge a feature, 90 and 92.4 % with chains
// of at least 2 h).
TEST(QuadRemesh, noiseCreasesDoNotPinTheLattice) {
    TriMesh noisy = icosphereMesh(50.0, 5); // 20,480 triangles, edges ~1.9 mm
    std::uint32_t state = 12345;
    size_t moved = 0;
    for (auto& p : noisy.positions) {
        state = state * 1664525u + 1013904223u;
        if ((state >> 24) % 8) continue; // 1 vertex in 8
        p *= 1.0 + (double((state >> 8) & 0xffff) / 65535.0 - 0.5) * 0.03; // up to +-0.75 mm
        ++moved;
    }
    QuadRemeshSettings s;
    s.targetFaces = 1500;
    s.featureAngleDeg = 30;
    QuadRemeshReport every, chains;
    s.minFeatureChain = 0; // every sharp edge a feature
    auto all = quadRemesh(noisy, s, &every);
    s.minFeatureChain = QuadRemeshSettings{}.minFeatureChain;
    auto q = quadRemesh(noisy, s, &chains);
    ASSERT_TRUE(all.ok() && q.ok());
    std::printf("noisy sphere (%zu vertices moved): every sharp edge: %zu feature + %zu corner vertices, %.1f %% quads; chains >= 2 h: "
                "%zu + %zu, %.1f %% quads\n",
                moved, every.featureVertices, every.cornerVertices, 100 * all->quadFraction(), chains.featureVertices, chains.cornerVertices,
                100 * q->quadFraction());
    EXPECT_LT(5 * (chains.cornerVertices + chains.featureVertices), every.cornerVertices + every.featureVertices);
    EXPECT_GE(q->quadFraction(), 0.9);
    EXPECT_GT(q->quadFraction(), all->quadFraction());
}

TEST(QuadRemesh, bunnyIsQuadDominantAndClose) {
    TriMesh bunny = loadBunny();
    ASSERT_FALSE(bunny.faces.empty());
    for (auto& p : bunny.positions) p *= 1000.0; // the file is in metres
    const size_t inputHoles = pipeline::master::boundaryLoops(bunny).size();
    const Figures f = remesh(bunny, 21000, "bunny");
    EXPECT_GE(f.quads.quadFraction(), 0.94); // measured 96.4 %
    EXPECT_NEAR(double(f.quads.faces.size()), 21000.0, 2100.0); // measured 21,311
    EXPECT_LT(f.cv, 0.12);                                      // measured 0.074
    EXPECT_EQ(f.topo.nonManifoldEdges, 0u);
    EXPECT_EQ(f.topo.nonManifoldVertices, 0u);
    EXPECT_EQ(f.topo.duplicateFaces, 0u);
    EXPECT_EQ(pipeline::master::boundaryLoops(f.tris).size(), inputHoles);
    EXPECT_LT(double(f.flipped), 0.001 * double(f.tris.faces.size()));
    EXPECT_LT(f.hausdorffPercent, 0.48);
}

// A cylinder's principal directions are its axis and its circles. The input grid is twisted (its
// axial edges lean 45 degrees), so its edges do not show the way; the field (and the boundary circles)
// must put the quads' edges along the principal directions. Default settings (curvature term on; here
// it acts only in the tube's middle band, more than 8 h from both boundary circles).
TEST(QuadRemesh, cylinderQuadsFollowPrincipalCurvature) {
    const TriMesh tube = twistedTube(20.0, 100.0, 120, 100, 0.05); // 24000 triangles
    const Figures f = remesh(tube, 1200, "twisted tube");
    EXPECT_GE(f.quads.quadFraction(), 0.90);
    EXPECT_NEAR(double(f.quads.faces.size()), 1200.0, 240.0);
    size_t aligned = 0;
    const auto edges = polygonEdges(f.quads);
    for (auto [a, b] : edges) {
        const glm::dvec3 pa = f.quads.positions[a], pb = f.quads.positions[b];
        const glm::dvec3 d = glm::normalize(pb - pa);
        const glm::dvec3 radial = glm::normalize(glm::dvec3(pa.x + pb.x, pa.y + pb.y, 0));
        const glm::dvec3 around = glm::cross(glm::dvec3(0, 0, 1), radial);
        aligned += std::max(std::abs(d.z), std::abs(glm::dot(d, around))) > std::cos(10.0 * M_PI / 180);
    }
    const double fraction = double(aligned) / double(edges.size());
    std::printf("twisted tube: %.1f %% of edges within 10 deg of the axis or a circle\n", 100 * fraction);
    EXPECT_GE(fraction, 0.9);
    EXPECT_LT(f.hausdorffPercent, 0.48);
}

// An open height field: the boundary is kept (aligned with the field and lattice lines on it), not
// closed, and its length stays within 2 % of the input's.
TEST(QuadRemesh, openSurfaceKeepsItsBoundary) {
    const TriMesh grid = wavyGrid(100.0, 60.0, 100, 4.0); // 20000 triangles
    const Topology in = topology(grid);
    const Figures f = remesh(grid, 600, "open grid");
    EXPECT_GE(f.quads.quadFraction(), 0.90);
    EXPECT_NEAR(double(f.quads.faces.size()), 600.0, 120.0);
    EXPECT_EQ(f.topo.nonManifoldEdges, 0u);
    EXPECT_EQ(f.topo.nonManifoldVertices, 0u);
    EXPECT_GT(f.topo.boundaryEdges, 0u);
    EXPECT_NEAR(f.topo.boundaryLength, in.boundaryLength, 0.02 * in.boundaryLength);
    EXPECT_EQ(euler(f.quads), 1); // a disc
    EXPECT_EQ(f.flipped, 0u);
    EXPECT_LT(f.hausdorffPercent, 0.48);
}

TEST(QuadRemesh, rejectsBadInput) {
    QuadRemeshSettings s;
    s.targetFaces = 100;
    EXPECT_FALSE(quadRemesh(TriMesh{}, s).ok());
    TriMesh m = icosphereMesh(10.0, 1);
    m.faces[3][1] = 999;
    auto r = quadRemesh(m, s);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("out of range"), std::string::npos);
    m = icosphereMesh(10.0, 1);
    m.positions[2].y = std::nan("");
    EXPECT_FALSE(quadRemesh(m, s).ok());
    s.targetFaces = 2;
    EXPECT_FALSE(quadRemesh(icosphereMesh(10.0, 1), s).ok());
}

} // namespace
} // namespace vitrine::test
