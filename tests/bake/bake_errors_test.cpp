// Bad inputs to the baker: each is an error that says what is wrong, and nothing is baked or written.
#include "bake_fixtures.h"
#include "testsupport.h"
#include "vitrine/image.h"
#include "vitrine/ktx2.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/bake/orm.h"

#include <gtest/gtest.h>

#include <limits>

using namespace vitrine;
using namespace vitrine::pipeline;

namespace {
struct Inputs {
    master::TriMesh master = test::bake::bumpyPlane(test::bake::Bumps{}, 20, false);
    asset::Primitive derived = test::bake::flatPlane(test::bake::PlaneUv{}, 4);
    bake::BakeSettings settings = [] {
        bake::BakeSettings s;
        s.size = 16;
        s.occlusionRays = 0;
        return s;
    }();
};

std::string bakeError(const Inputs& in) {
    auto r = bake::bakeMaps(in.master, in.derived, in.settings);
    return r.ok() ? std::string("(no error)") : r.message();
}
} // namespace

TEST(BakeErrors, validInputsBake) {
    EXPECT_EQ(bakeError(Inputs{}), "(no error)");
}

TEST(BakeErrors, derivedWithoutUvsIsRejected) {
    Inputs in;
    in.derived.uv0.clear();
    EXPECT_NE(bakeError(in).find("UVs"), std::string::npos) << bakeError(in);
}

TEST(BakeErrors, nanPositionsAreRejected) {
    Inputs in;
    in.derived.positions[3].y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(bakeError(in).find("derived vertex 3 position is not finite"), std::string::npos)
        << bakeError(in);
    Inputs m;
    m.master.positions[5].x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(bakeError(m).find("master vertex 5"), std::string::npos) << bakeError(m);
    Inputs u;
    u.derived.uv0[2].x = std::numeric_limits<float>::infinity();
    EXPECT_NE(bakeError(u).find("UV is not finite"), std::string::npos) << bakeError(u);
}

TEST(BakeErrors, sizeZeroOrAbove16384IsRejected) {
    for (int size : {0, -4, 16385}) {
        Inputs in;
        in.settings.size = size;
        EXPECT_NE(bakeError(in).find("outside 1..16384"), std::string::npos) << bakeError(in);
    }
}

TEST(BakeErrors, otherSettingsAndIndicesAreChecked) {
    Inputs a;
    a.settings.normalBits = 12;
    EXPECT_NE(bakeError(a).find("normalBits"), std::string::npos);
    Inputs b;
    b.settings.maxDistanceRel = 0;
    EXPECT_NE(bakeError(b).find("maxDistanceRel"), std::string::npos);
    Inputs c;
    c.derived.indices[7] = 100000;
    EXPECT_NE(bakeError(c).find("derived index 7"), std::string::npos) << bakeError(c);
    Inputs d;
    d.master.faces.clear();
    EXPECT_NE(bakeError(d).find("no triangles"), std::string::npos);
    Inputs e;
    e.derived.indices.pop_back();
    EXPECT_NE(bakeError(e).find("no triangles"), std::string::npos);
}

TEST(BakeErrors, writeMapsWritesPngsAndKtx2ChainsOrNothing) {
    const Inputs in;
    auto maps = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(maps.ok()) << maps.message();
    const auto dir = test::scratchDir("bake_write");
    ASSERT_TRUE(bake::writeMaps(dir, "low", *maps).ok());
    for (const char* name : {"diffuse", "normal", "height", "orm"}) {
        const auto path = dir / "textures" / (std::string("low_") + name + ".png");
        auto img = readImage(path);
        ASSERT_TRUE(img.ok()) << path << ": " << img.message();
        EXPECT_EQ(img->width, 16);
    }
    // Gloss and occlusion are stored once, in the ORM map (bake/orm.h), never alone.
    for (const char* name : {"gloss", "occlusion"})
        for (const char* ext : {".png", ".ktx2"}) EXPECT_FALSE(std::filesystem::exists(dir / "textures" / (std::string("low_") + name + ext)));
    const std::vector<ImageData> orm = bake::ormChain(maps->gloss, maps->occlusion);
    const std::pair<const char*, const std::vector<ImageData>*> chains[] = {
        {"diffuse", &maps->diffuse}, {"normal", &maps->normal}, {"height", &maps->height}, {"orm", &orm}};
    for (const auto& [name, chain] : chains) {
        const auto path = dir / "textures" / (std::string("low_") + name + ".ktx2");
        auto ktx = readKtx2(path);
        ASSERT_TRUE(ktx.ok()) << path << ": " << ktx.message();
        EXPECT_EQ(ktx->encoding, std::string(name) == "diffuse" ? Ktx2Encoding::Srgb : Ktx2Encoding::Linear)
            << name;
        EXPECT_EQ(ktx->supercompression, Ktx2Supercompression::Zstd) << name;
        ASSERT_EQ(ktx->levels.size(), 5u) << name; // 16, 8, 4, 2, 1
        for (size_t l = 0; l < chain->size(); ++l)
            EXPECT_EQ(ktx->levels[l].bytes, (*chain)[l].bytes) << name << " level " << l;
    }
    // The packing loses nothing: every level's R is the occlusion, its G 255 minus the 8-bit gloss.
    for (size_t l = 0; l < orm.size(); ++l)
        for (size_t t = 0; t < maps->gloss[l].bytes.size(); ++t) {
            EXPECT_EQ(orm[l].bytes[4 * t + 0], maps->occlusion[l].bytes[t]) << "level " << l << " texel " << t;
            EXPECT_EQ(orm[l].bytes[4 * t + 1], 255 - maps->gloss[l].bytes[t]) << "level " << l << " texel " << t;
        }
    auto& diffuse0 = maps->diffuse[0];
    auto back = readImage(dir / "textures" / "low_diffuse.png");
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->bytes, diffuse0.bytes);

    const auto empty = test::scratchDir("bake_write_bad");
    EXPECT_FALSE(bake::writeMaps(empty, "a/b", *maps).ok());
    bake::BakedMaps broken = *maps;
    broken.gloss.clear();
    auto r = bake::writeMaps(empty, "low", broken);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("gloss"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(empty / "textures" / "low_diffuse.png"));
}

namespace {
// Two parallel sheets at z = +-gap/2 (upper one facing up, lower one facing down) over the derived z = 0
// plane: every ray pair hits both at equal distances.
master::TriMesh slab(double gap, bool flipUpper) {
    master::TriMesh m;
    for (double z : {gap / 2, -gap / 2}) {
        const auto base = std::uint32_t(m.positions.size());
        for (auto xy :
             {glm::dvec2(-10, -10), glm::dvec2(110, -10), glm::dvec2(110, 110), glm::dvec2(-10, 110)})
            m.positions.push_back({xy.x, xy.y, z});
        const bool up = (z > 0) != flipUpper;
        if (up)
            m.faces.push_back({base, base + 1, base + 2}), m.faces.push_back({base, base + 2, base + 3});
        else
            m.faces.push_back({base, base + 2, base + 1}), m.faces.push_back({base, base + 3, base + 2});
    }
    return m;
}
} // namespace

TEST(BakeReport, equidistantFrontAndBackHitsAreAmbiguousAndFlippedMasterIsBackFacing) {
    Inputs in;
    in.master = slab(1.0, false);
    auto r = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->report.misses, 0u);
    EXPECT_EQ(r->report.ambiguous, r->report.samples);
    EXPECT_EQ(r->report.backFacing, 0u);

    // Only the upper sheet, wound downwards (its normals face away from the derived normal).
    in.master = slab(1.0, true);
    in.master.faces.resize(2);
    auto f = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(f.ok()) << f.message();
    EXPECT_EQ(f->report.ambiguous, 0u);
    EXPECT_EQ(f->report.backFacing, f->report.samples);
    EXPECT_NEAR(f->heightOffsetMm, 0.5, 1e-4);
}

TEST(BakeReport, thinShellAboveTheSurfaceIsAmbiguous) {
    // A 0.05 mm plate at z = 0.5 .. 0.55 (bottom facing down, top facing up): the upward ray enters it and
    // leaves it within ambiguityRel * Δmax (0.05 * 3.4 mm).
    Inputs in;
    in.master = slab(0.05, false);
    for (auto& p : in.master.positions)
        p.z += 0.525;
    auto r = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->report.misses, 0u);
    EXPECT_EQ(r->report.ambiguous, r->report.samples);
    EXPECT_NEAR(r->heightOffsetMm, 0.5, 1e-4);
    // The same plate 1 mm thick is not thin: nothing ambiguous.
    in.master = slab(1.0, false);
    for (auto& p : in.master.positions)
        p.z += 1.0;
    auto t = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(t.ok()) << t.message();
    EXPECT_EQ(t->report.ambiguous, 0u);
}

TEST(BakeReport, overlappingUvTrianglesAreCounted) {
    Inputs in;
    auto r = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->report.uvOverlaps, 0u) << "shared edges are not overlaps";
    // Every triangle twice: every centre strictly inside a triangle is claimed again.
    const auto n = in.derived.indices.size();
    for (size_t i = 0; i < n; ++i)
        in.derived.indices.push_back(in.derived.indices[i]);
    auto d = bake::bakeMaps(in.master, in.derived, in.settings);
    ASSERT_TRUE(d.ok()) << d.message();
    EXPECT_GT(d->report.uvOverlaps, d->report.samples * 9 / 10);
    EXPECT_LE(d->report.uvOverlaps, d->report.samples);
}
