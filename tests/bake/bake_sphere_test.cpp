// The baker on a closed surface with a UV seam: a bumpy sphere (master, radial displacement
// f(d) = A sin(6 d.x) sin(6 d.y) cos(6 d.z) on radius R) onto a coarse latitude-longitude sphere whose
// uv0 runs u = longitude, v = colatitude inside [pad, 1 - pad], with the seam column duplicated.
#include "testsupport.h"
#include "vitrine/pipeline/bake/bake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

using namespace vitrine;
using namespace vitrine::pipeline;

namespace {

constexpr double kR = 100, kA = 1, kPad = 0.03;
constexpr double kPi = std::numbers::pi;

glm::dvec3 dir(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}
double bump(const glm::dvec3& d) {
    return kA * std::sin(6 * d.x) * std::sin(6 * d.y) * std::cos(6 * d.z);
}

// nlat rings of quads between the poles, nlon columns: 2 * nlon * (nlat - 1) triangles.
master::TriMesh bumpySphere(int nlat, int nlon) {
    master::TriMesh m;
    m.positions.push_back({0, 0, kR + bump({0, 0, 1})});
    for (int i = 1; i < nlat; ++i)
        for (int j = 0; j < nlon; ++j) {
            const glm::dvec3 d = dir(kPi * i / nlat, 2 * kPi * j / nlon);
            m.positions.push_back(d * (kR + bump(d)));
        }
    m.positions.push_back({0, 0, -(kR + bump({0, 0, -1}))});
    const auto south = std::uint32_t(m.positions.size() - 1);
    auto id = [nlon](int i, int j) { return std::uint32_t(1 + (i - 1) * nlon + (j % nlon)); };
    for (int j = 0; j < nlon; ++j) {
        m.faces.push_back({0, id(1, j), id(1, j + 1)});
        m.faces.push_back({south, id(nlat - 1, j + 1), id(nlat - 1, j)});
        for (int i = 1; i + 1 < nlat; ++i) {
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
    return m;
}

glm::vec2 uvOf(double theta, double phi) {
    return {float(kPad + (1 - 2 * kPad) * phi / (2 * kPi)), float(kPad + (1 - 2 * kPad) * theta / kPi)};
}

asset::Primitive latLongSphere(int nlat, int nlon) {
    asset::Primitive p;
    auto add = [&](double theta, double phi) {
        const glm::dvec3 d = dir(theta, phi);
        p.positions.push_back(glm::vec3(d * kR));
        p.normals.push_back(glm::vec3(d));
        p.uv0.push_back(uvOf(theta, phi));
        return std::uint32_t(p.positions.size() - 1);
    };
    std::vector<std::vector<std::uint32_t>> grid(size_t(nlat + 1),
                                                 std::vector<std::uint32_t>(size_t(nlon + 1)));
    for (int i = 0; i <= nlat; ++i)
        for (int j = 0; j <= nlon; ++j) // poles: one vertex per column, its u in the middle of the column
            grid[size_t(i)][size_t(j)] =
                add(kPi * i / nlat, 2 * kPi * (j + ((i == 0 || i == nlat) ? 0.5 : 0.0)) / nlon);
    for (int i = 0; i < nlat; ++i)
        for (int j = 0; j < nlon; ++j) {
            const auto a = grid[size_t(i)][size_t(j)], b = grid[size_t(i + 1)][size_t(j)],
                       c = grid[size_t(i + 1)][size_t(j + 1)], d = grid[size_t(i)][size_t(j + 1)];
            if (i != 0) p.indices.insert(p.indices.end(), {a, b, d});
            if (i != nlat - 1) p.indices.insert(p.indices.end(), {d, b, c});
        }
    return p;
}

constexpr int kDerivedLat = 42, kDerivedLon = 84;

// The derived surface point at (theta, phi): latLongSphere's triangles are linear in (theta, phi) (its uv),
// so the barycentrics of the grid cell give it exactly.
glm::dvec3 derivedPoint(double theta, double phi) {
    const double ft = theta / (kPi / kDerivedLat), fp = phi / (2 * kPi / kDerivedLon);
    const int i = std::clamp(int(ft), 0, kDerivedLat - 1), j = std::clamp(int(fp), 0, kDerivedLon - 1);
    const double s = ft - i, t = fp - j;
    auto at = [](int i, int j) { return dir(kPi * i / kDerivedLat, 2 * kPi * j / kDerivedLon) * kR; };
    if (s + t <= 1) return at(i, j) + s * (at(i + 1, j) - at(i, j)) + t * (at(i, j + 1) - at(i, j));
    return at(i + 1, j + 1) + (1 - s) * (at(i, j + 1) - at(i + 1, j + 1)) +
           (1 - t) * (at(i + 1, j) - at(i + 1, j + 1));
}

void checkSphere(const bake::BakedMaps& maps, int size) {
    EXPECT_EQ(maps.report.misses, 0u);
    EXPECT_EQ(maps.report.backFacing, 0u);
    EXPECT_LT(maps.report.ambiguous, maps.report.samples / 10000 + 1);
    // Height against the master's radius minus the derived point's, at the texel's (theta, phi) (the rays run
    // along the interpolated normal, within a few hundredths of a degree of radial): within 0.05 mm, which
    // covers the master's own chords (0.03 mm at 90 x 180).
    int n = 0, within = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            if (maps.states[size_t(y) * size + x] != bake::TexelState::Covered) continue;
            const double u = (x + 0.5) / size, v = (y + 0.5) / size;
            const double phi = (u - kPad) / (1 - 2 * kPad) * 2 * kPi,
                         theta = (v - kPad) / (1 - 2 * kPad) * kPi;
            if (theta < 0.1 || theta > kPi - 0.1)
                continue; // pole fans: the pole vertex sits mid-column, outside derivedPoint's grid
            const double mm = maps.heightOffsetMm + maps.heightScaleMm * maps.height[0].get(x, y, 0);
            const glm::dvec3 p = derivedPoint(theta, phi);
            const double want = kR + bump(glm::normalize(p)) - glm::length(p);
            ++n;
            within += std::abs(mm - want) < 0.05;
        }
    EXPECT_GT(n, size * size / 2);
    EXPECT_GE(double(within) / n, 0.99);
    std::printf(
        "sphere %d^2: %zu samples, %zu misses, %zu ambiguous, height within 0.05 mm on %.2f %%, %.2f s\n",
        size, maps.report.samples, maps.report.misses, maps.report.ambiguous, 100.0 * within / n,
        maps.report.seconds);
}

} // namespace

TEST(BakeSphere, seamedSphereBakesWithoutMissesAndMatchesDisplacement) {
    const auto master = bumpySphere(90, 180);                     // 32k triangles
    const auto derived = latLongSphere(kDerivedLat, kDerivedLon); // 7k triangles
    bake::BakeSettings s;
    s.size = 256;
    s.occlusionRays = 4;
    auto maps = bake::bakeMaps(master, derived, s);
    ASSERT_TRUE(maps.ok()) << maps.message();
    checkSphere(*maps, s.size);
}

// A 140k-triangle master onto a 7k-triangle derived model at 1024^2 with the default settings: the same
// checks at full size. It prints the time docs/bake.md quotes (printed, never asserted).
TEST(BakeSphere, largeMasterAt1024MeetsTheSphereChecks) {
    const auto master = bumpySphere(187, 374);
    const auto derived = latLongSphere(kDerivedLat, kDerivedLon);
    std::printf("master %zu triangles, derived %zu triangles\n", master.faces.size(),
                derived.triangleCount());
    bake::BakeSettings s;
    auto maps = bake::bakeMaps(master, derived, s);
    ASSERT_TRUE(maps.ok()) << maps.message();
    checkSphere(*maps, s.size);
    const auto dir = vitrine::test::scratchDir("bake_sphere");
    ASSERT_TRUE(bake::writeMaps(dir, "low", *maps).ok());
    std::printf("maps in %s\n", (dir / "textures").c_str());
}
