// The baker on a bumpy height field over a flat derived plane (bake_fixtures.h), against analytic answers.
#include "bake_fixtures.h"
#include "testsupport.h"
#include "vitrine/colour.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/tangents.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace vitrine;
using namespace vitrine::pipeline;
using vitrine::test::bake::Bumps;
using vitrine::test::bake::PlaneUv;

namespace {

constexpr int kSize = 256;

struct Baked {
    Bumps bumps;
    PlaneUv plane;
    bake::BakedMaps maps;
};

Baked bakePlane(const Bumps& b, bool colours, bake::BakeSettings s, int masterN = 200,
                const std::vector<glm::vec4>& tangents = {}) {
    Baked out{b, PlaneUv{b.L, 0.05}, {}};
    const auto master = test::bake::bumpyPlane(b, masterN, colours);
    auto derived = test::bake::flatPlane(out.plane, 8);
    derived.tangents = tangents;
    auto r = bake::bakeMaps(master, derived, s);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.message());
    if (r.ok()) out.maps = std::move(*r);
    return out;
}

bake::BakeSettings settings(int size = kSize) {
    bake::BakeSettings s;
    s.size = size;
    s.occlusionRays = 8;
    return s;
}

// Texels whose whole footprint lies inside the plane, a texel away from its border (partly covered border
// texels average a shifted footprint).
bool interior(const PlaneUv& p, int x, int y, int size) {
    const glm::dvec2 q = p.texelXy(x, y, size);
    const double texel = p.L / ((1 - 2 * p.pad) * size);
    return q.x > 1.5 * texel && q.y > 1.5 * texel && q.x < p.L - 1.5 * texel && q.y < p.L - 1.5 * texel;
}

} // namespace

TEST(BakePlane, heightMatchesAnalyticDisplacementWithin10Microns) {
    const Baked b = bakePlane(Bumps{}, false, settings());
    ASSERT_EQ(b.maps.height.size(), 9u);
    const ImageData& h = b.maps.height[0];
    ASSERT_EQ(h.type, PixelType::U16);
    double worst = 0;
    int n = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            if (!interior(b.plane, x, y, kSize)) continue;
            const glm::dvec2 q = b.plane.texelXy(x, y, kSize);
            const double mm = b.maps.heightOffsetMm + b.maps.heightScaleMm * h.get(x, y, 0);
            worst = std::max(worst, std::abs(mm - b.bumps.h(q.x, q.y)));
            ++n;
        }
    EXPECT_GT(n, 50000);
    std::printf("height: worst |error| %.5f mm over %d texels\n", worst, n);
    EXPECT_LT(worst, 0.01) << "largest height error, mm";
    EXPECT_NEAR(b.maps.heightOffsetMm, -1.0, 0.02);
    EXPECT_NEAR(b.maps.heightOffsetMm + b.maps.heightScaleMm, 1.0, 0.02);
    EXPECT_EQ(b.maps.report.misses, 0u);
    EXPECT_EQ(b.maps.report.ambiguous, 0u);
    EXPECT_EQ(b.maps.report.backFacing, 0u);
}

TEST(BakePlane, normalMapInDerivedTangentFrameMatchesAnalyticNormalWithinOneDegree) {
    const auto plane = test::bake::flatPlane(PlaneUv{}, 8);
    const auto mikk = computeTangents(plane.positions, plane.normals, plane.uv0, plane.indices);
    // glTF: T along +U (+x here), B = cross(N, T) * w up the image (+y here, as v runs down the image).
    EXPECT_NEAR(glm::distance(glm::vec3(mikk[0]), glm::vec3(1, 0, 0)), 0.0f, 1e-5f);
    EXPECT_EQ(mikk[0].w, 1.0f);
    // The same maps must decode with whatever frame the primitive carries: here a supplied, rotated and
    // mirrored one instead of MikkTSpace's.
    const std::vector<glm::vec4> supplied(plane.positions.size(), glm::vec4(0.6f, 0.8f, 0.0f, -1.0f));
    struct Case {
        int bits;
        std::vector<glm::vec4> tangents;
    };
    for (const Case& c : {Case{8, {}}, Case{16, {}}, Case{8, supplied}}) {
        auto s = settings();
        s.normalBits = c.bits;
        const Baked b = bakePlane(Bumps{}, false, s, 200, c.tangents);
        const glm::vec4 frame = c.tangents.empty() ? mikk[0] : c.tangents[0];
        // The plane's frame is constant; rebuild it the way the shader does (T Gram-Schmidt, B = N x T * w).
        const glm::dvec3 N(0, 0, 1);
        const glm::dvec3 T = glm::normalize(glm::dvec3(frame) - N * glm::dot(N, glm::dvec3(frame)));
        const glm::dvec3 B = glm::cross(N, T) * double(frame.w);
        const ImageData& nm = b.maps.normal[0];
        ASSERT_EQ(nm.type, c.bits == 16 ? PixelType::U16 : PixelType::U8);
        int n = 0, within = 0;
        double worst = 0;
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                if (!interior(b.plane, x, y, kSize)) continue;
                const glm::dvec3 t(nm.get(x, y, 0) * 2.0 - 1, nm.get(x, y, 1) * 2.0 - 1,
                                   nm.get(x, y, 2) * 2.0 - 1);
                const glm::dvec3 obj = glm::normalize(T * t.x + B * t.y + N * t.z);
                const glm::dvec2 q = b.plane.texelXy(x, y, kSize);
                const double deg =
                    glm::degrees(std::acos(std::clamp(glm::dot(obj, b.bumps.normal(q.x, q.y)), -1.0, 1.0)));
                worst = std::max(worst, deg);
                ++n;
                within += deg < 1.0;
            }
        std::printf("normals (%d-bit, %s frame): %.3f %% within 1 deg, worst %.3f deg\n", c.bits,
                    c.tangents.empty() ? "MikkTSpace" : "supplied", 100.0 * within / n, worst);
        EXPECT_GE(double(within) / n, 0.99) << c.bits << "-bit normals; worst " << worst << " deg";
    }
}

TEST(BakePlane, diffuseFromVertexColourGradientWithinOneDeltaE00) {
    const Baked b = bakePlane(Bumps{}, true, settings());
    const ImageData& d = b.maps.diffuse[0];
    double worst = 0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            if (!interior(b.plane, x, y, kSize)) continue;
            const glm::dvec2 q = b.plane.texelXy(x, y, kSize);
            const glm::dvec3 want = Bumps::colour(q.x, q.y, b.bumps.L);
            const colour::Vec3 got =
                colour::srgbDecode(colour::Vec3{d.get(x, y, 0), d.get(x, y, 1), d.get(x, y, 2)});
            const double de = colour::deltaE2000(colour::linearSrgbToLabD50(got),
                                                 colour::linearSrgbToLabD50({want.x, want.y, want.z}));
            worst = std::max(worst, de);
        }
    std::printf("diffuse: worst dE00 %.3f\n", worst);
    EXPECT_LT(worst, 1.0);
    // Level 1 of the baked chain is the linear-light average of level 0 (within one code value of rounding).
    const ImageData& d1 = b.maps.diffuse[1];
    ASSERT_EQ(d1.width, kSize / 2);
    int off = 0;
    for (int y = 0; y < d1.height; ++y)
        for (int x = 0; x < d1.width; ++x)
            for (int c = 0; c < 3; ++c) {
                double lin = 0;
                for (int k = 0; k < 4; ++k)
                    lin += 0.25 * colour::srgbDecode(d.get(2 * x + k % 2, 2 * y + k / 2, c));
                off += std::abs(d1.get(x, y, c) * 255.0 - colour::srgbEncode(lin) * 255.0) > 1.0;
            }
    EXPECT_EQ(off, 0);
}

TEST(BakePlane, masterWithoutColoursGivesUniformMaterialColour) {
    const Baked b = bakePlane(Bumps{}, false, settings(64));
    const ImageData& d = b.maps.diffuse[0];
    const int want = int(std::lround(colour::srgbEncode(0.6) * 255));
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(d.bytes[(size_t(y) * 64 + x) * 4 + c], want) << x << "," << y;
}

TEST(BakePlane, missesCountedOnlyWhenMaxDistanceTooSmall) {
    auto s = settings(64);
    s.maxDistanceRel = 0.02; // 2.8 mm > the 1 mm bumps
    EXPECT_EQ(bakePlane(Bumps{}, false, s).maps.report.misses, 0u);
    s.maxDistanceRel = 0.002; // 0.28 mm: the crests and troughs are out of reach
    const Baked b = bakePlane(Bumps{}, false, s);
    std::printf("misses at Δmax 0.28 mm: %zu of %zu\n", b.maps.report.misses, b.maps.report.samples);
    EXPECT_GT(b.maps.report.misses, b.maps.report.samples / 10);
    EXPECT_LT(b.maps.report.maxAbsHeightMm, 0.2829);
}

TEST(BakePlane, flatMasterKeepsClassGlossBumpyMasterLowersIt) {
    auto s = settings(32);
    s.material.glossiness = 0.4f;
    Bumps flat;
    flat.A = 0;
    const Baked f = bakePlane(flat, false, s);
    const int g0 = int(std::lround(0.4 * 255));
    for (auto v : f.maps.gloss[0].bytes)
        ASSERT_NEAR(int(v), g0, 1);
    for (auto v : f.maps.occlusion[0].bytes)
        ASSERT_GE(int(v), 254) << "nothing occludes a flat plane";

    Bumps fine{20, 0.2, 2}; // bumps of 2 mm period under 0.55 mm texels
    const Baked b = bakePlane(fine, false, s, 200);
    double mean = 0;
    int n = 0, above = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            if (!interior(b.plane, x, y, 32)) continue;
            const int v = b.maps.gloss[0].bytes[size_t(y) * 32 + x];
            mean += v / 255.0, ++n;
            above += v > g0;
        }
    mean /= n;
    std::printf("gloss: flat %d/255, bumpy mean %.3f (g0 0.4)\n", g0, mean);
    EXPECT_EQ(above, 0);
    EXPECT_LT(mean, 0.4 - 0.01) << "mean gloss of the bumpy plane";
}

TEST(BakePlane, troughsAreMoreOccludedThanCrests) {
    auto s = settings(64);
    s.occlusionRays = 32;
    s.occlusionDistanceRel = 0.1;
    Bumps deep{100, 5, 25};
    const Baked b = bakePlane(deep, false, s);
    double crest = 0, trough = 0;
    int nc = 0, nt = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            if (!interior(b.plane, x, y, 64)) continue;
            const glm::dvec2 q = b.plane.texelXy(x, y, 64);
            const double h = deep.h(q.x, q.y), ao = b.maps.occlusion[0].get(x, y, 0);
            if (h > 4) crest += ao, ++nc;
            if (h < -4) trough += ao, ++nt;
        }
    ASSERT_GT(nc, 0);
    ASSERT_GT(nt, 0);
    // Kept for looking at (build/.../test-output/scratch/bake_plane_deep/textures).
    EXPECT_TRUE(bake::writeMaps(vitrine::test::scratchDir("bake_plane_deep"), "plane", b.maps).ok());
    std::printf("occlusion: crests %.3f, troughs %.3f\n", crest / nc, trough / nt);
    EXPECT_GT(crest / nc, 0.85);
    EXPECT_LT(trough / nt, crest / nc - 0.1);
}

TEST(BakePlane, paddingFillsLevelTwoFootprintsAroundIslands) {
    constexpr int kN = 256;
    auto s = settings(kN);
    s.dilatePx = 8;
    const Baked b = bakePlane(Bumps{}, false, s);
    const auto& st = b.maps.states;
    ASSERT_EQ(st.size(), size_t(kN * kN));
    size_t covered = 0, pushPull = 0;
    for (auto v : st)
        covered += v == bake::TexelState::Covered, pushPull += v == bake::TexelState::PushPull;
    EXPECT_GT(covered, size_t(0.8 * kN * kN));
    EXPECT_GT(pushPull, 0u) << "the 5 % border is wider than 8 texels at 256";
    // Every level-2 texel (a 4x4 footprint) that touches the island is made of island and padding only.
    int touched = 0;
    for (int Y = 0; Y < kN / 4; ++Y)
        for (int X = 0; X < kN / 4; ++X) {
            bool any = false, bad = false;
            for (int y = 4 * Y; y < 4 * Y + 4; ++y)
                for (int x = 4 * X; x < 4 * X + 4; ++x) {
                    any |= st[size_t(y) * kN + x] == bake::TexelState::Covered;
                    bad |= st[size_t(y) * kN + x] == bake::TexelState::PushPull ||
                           st[size_t(y) * kN + x] == bake::TexelState::Empty;
                }
            if (!any) continue;
            ++touched;
            EXPECT_FALSE(bad) << "level-2 texel " << X << "," << Y;
        }
    EXPECT_GT(touched, 3000);
    // Ring texels within dilatePx of the island, push-pull only beyond.
    for (int y = 0; y < kN; ++y)
        for (int x = 0; x < kN; ++x) {
            if (st[size_t(y) * kN + x] != bake::TexelState::PushPull) continue;
            for (int dy = -8; dy <= 8; ++dy)
                for (int dx = -8; dx <= 8; ++dx) {
                    const int X = x + dx, Y = y + dy;
                    if (X >= 0 && Y >= 0 && X < kN && Y < kN) {
                        ASSERT_NE(st[size_t(Y) * kN + X], bake::TexelState::Covered);
                    }
                }
        }
}
