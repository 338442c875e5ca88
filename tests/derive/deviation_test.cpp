#include "vitrine/pipeline/derive/deviation.h"

#include "derive_fixtures.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace vitrine::test {
namespace {

using pipeline::derive::DeviationSettings;
using pipeline::derive::measureDeviation;

TriMesh offsetAlongNormals(TriMesh m, double d) {
    for (auto& p : m.positions) p += glm::normalize(p) * d; // icosphere vertex normals are radial
    return m;
}

DeviationSettings fast() {
    DeviationSettings s;
    s.samplesPerSurface = 20000;
    return s;
}

TEST(DeriveDeviation, identicalMeshesGiveZero) {
    const TriMesh a = icosphereMesh(10.0, 3);
    auto r = measureDeviation(a, a, fast());
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_LT(std::abs(r->mean), 1e-9);
    EXPECT_LT(r->rms, 1e-9);
    EXPECT_LT(r->hausdorff, 1e-9);
    EXPECT_EQ(r->samples, 2 * (a.positions.size() + 20000));
}

TEST(DeriveDeviation, outwardOffsetSphereHasPositiveMeanWithinOnePercent) {
    const TriMesh ref = icosphereMesh(10.0, 4);
    auto out = measureDeviation(ref, offsetAlongNormals(ref, 0.1), fast());
    ASSERT_TRUE(out.ok()) << out.message();
    EXPECT_NEAR(out->mean, 0.1, 0.001);
    EXPECT_NEAR(out->rms, 0.1, 0.001);
    EXPECT_NEAR(out->hausdorff, 0.1, 0.001);
    EXPECT_LT(out->stddev, 0.001);
    EXPECT_NEAR(out->percentOfDiagonal(out->mean), 100.0 * out->mean / out->diagonal, 1e-12);
    // Every vertex of the offset sphere lies 0.1 mm outside.
    for (float d : out->vertexDeviation) ASSERT_NEAR(d, 0.1, 0.001);
    auto in = measureDeviation(ref, offsetAlongNormals(ref, -0.1), fast());
    ASSERT_TRUE(in.ok());
    EXPECT_NEAR(in->mean, -0.1, 0.001);
}

TEST(DeriveDeviation, hausdorffOfKnownMeshes) {
    // Reference: the square [0,10]^2 at z = 0. Test: its left half [0,5]x[0,10] raised to z = 0.5.
    TriMesh ref;
    ref.positions = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
    ref.faces = {{0, 1, 2}, {0, 2, 3}};
    TriMesh half;
    half.positions = {{0, 0, 0.5}, {5, 0, 0.5}, {5, 10, 0.5}, {0, 10, 0.5}};
    half.faces = {{0, 1, 2}, {0, 2, 3}};
    auto r = measureDeviation(ref, half, fast());
    ASSERT_TRUE(r.ok()) << r.message();
    // The reference's far edge (x = 10) is sqrt(5^2 + 0.5^2) from the half square.
    EXPECT_NEAR(r->hausdorff, std::sqrt(25.25), 1e-6);
    EXPECT_NEAR(r->testToReference.maxAbs, 0.5, 1e-9);
    EXPECT_NEAR(r->testToReference.mean, 0.5, 1e-9); // above the reference, on its normal's side: positive
    EXPECT_GT(r->withinOneSigmaPercent, 0.0);
    EXPECT_LE(r->withinOneSigmaPercent, 100.0);
}

TEST(DeriveDeviation, colourMapIsDivergingAndClamped) {
    using pipeline::derive::deviationColour;
    EXPECT_EQ(deviationColour(0.0, 1.0), glm::vec4(1, 1, 1, 1));
    EXPECT_EQ(deviationColour(1.0, 1.0), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(deviationColour(-5.0, 1.0), glm::vec4(0, 0, 1, 1));
    EXPECT_NEAR(deviationColour(0.5, 1.0).g, 0.5f, 1e-6f);
    const TriMesh ref = icosphereMesh(10.0, 2);
    auto c = pipeline::derive::deviationColourMap(ref, offsetAlongNormals(ref, 0.1), 0.2);
    ASSERT_TRUE(c.ok()) << c.message();
    ASSERT_EQ(c->colors.size(), c->positions.size());
    EXPECT_EQ(c->faces.size(), 4 * ref.faces.size()); // subdivided once (16x would pass the reference's count)
    for (const auto& col : c->colors) ASSERT_NEAR(col.g, 0.5f, 0.02f); // +0.1 of a 0.2 range: half red
}

// A coarse sphere whose vertices lie on the fine one (a remesher's output, projected): its own
// vertices are at distance 0, so a map of them alone would be all white; the map's midpoints show
// the chords inside the sphere (blue), as deep as the chord's sagitta.
TEST(DeriveDeviation, colourMapShowsWhatLiesBetweenTheVertices) {
    const TriMesh fine = icosphereMesh(50.0, 5), coarse = icosphereMesh(50.0, 2); // 20,480 and 320 triangles
    auto r = measureDeviation(fine, coarse, fast());
    ASSERT_TRUE(r.ok());
    for (size_t i = 0; i < coarse.positions.size(); ++i) ASSERT_NEAR(r->vertexDeviation[i], 0.0, 1e-9);
    const double range = pipeline::derive::deviationColourRange(*r);
    auto c = pipeline::derive::deviationColourMap(fine, coarse, range);
    ASSERT_TRUE(c.ok()) << c.message();
    EXPECT_EQ(c->faces.size(), 64 * coarse.faces.size()); // 20,480, the reference's count: a fourth would pass it
    size_t blue = 0;
    for (size_t i = coarse.positions.size(); i < c->positions.size(); ++i) blue += c->colors[i].r < 0.9f && c->colors[i].b == 1.0f;
    const double fraction = double(blue) / double(c->positions.size() - coarse.positions.size());
    std::printf("coarse sphere map: %zu triangles, %.1f %% of the new vertices clearly blue (range %.3f mm)\n", c->faces.size(),
                100 * fraction, range);
    EXPECT_GT(fraction, 0.9);
    for (size_t i = 0; i < coarse.positions.size(); ++i) EXPECT_NEAR(c->colors[i].g, 1.0f, 1e-3f); // on the sphere: white
}

// The map on the reference (the master against its scan): the scan's vertices show where the coarse
// test lies inside it (blue); the shared vertices are white.
TEST(DeriveDeviation, colourMapOnTheReferenceShowsTheTestsDeviationThere) {
    const TriMesh fine = icosphereMesh(50.0, 5), coarse = icosphereMesh(50.0, 2);
    auto c = pipeline::derive::deviationColourMapOnReference(fine, coarse, 0.5);
    ASSERT_TRUE(c.ok()) << c.message();
    ASSERT_EQ(c->positions.size(), fine.positions.size());
    ASSERT_EQ(c->colors.size(), fine.positions.size());
    size_t blue = 0;
    for (size_t i = coarse.positions.size(); i < c->positions.size(); ++i) blue += c->colors[i].r < 1.0f && c->colors[i].b == 1.0f;
    EXPECT_GT(double(blue), 0.95 * double(c->positions.size() - coarse.positions.size()));
    for (size_t i = 0; i < coarse.positions.size(); ++i) EXPECT_NEAR(c->colors[i].g, 1.0f, 1e-3f);
    EXPECT_FALSE(pipeline::derive::deviationColourMapOnReference(fine, TriMesh{}, 0.5).ok());
}

TEST(DeriveDeviation, rejectsEmptyAndNonFiniteMeshes) {
    const TriMesh a = icosphereMesh(10.0, 1);
    auto r = measureDeviation(a, TriMesh{}, fast());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("test mesh"), std::string::npos);
    TriMesh bad = a;
    bad.positions[3].y = std::nan("");
    auto r2 = measureDeviation(bad, a, fast());
    ASSERT_FALSE(r2.ok());
    EXPECT_NE(r2.message().find("non-finite"), std::string::npos);
}

} // namespace
} // namespace vitrine::test
