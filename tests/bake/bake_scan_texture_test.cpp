// Textured scans keep their texture (issue 15, part 3; docs/bake.md, "Diffuse from a textured scan"): an
// OBJ + MTL and a glTF scan whose texture (random-colour cells of about 1 mm) is much finer than the
// master's vertex spacing (2.5 mm) go through master -> derive -> bake as library calls, and the baked
// diffuse map is compared with the source texture resampled at each covered texel (the derived surface
// -> the scan's closest point -> its uv -> the texture; scan_texture_fixtures.h), by PSNR, for the
// scan-texture source and for the vertex-colour paths it replaces.
#include "scan_texture_fixtures.h"
#include "testsupport.h"

#include "vitrine/gltf_writer.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/master/master.h"
#include "vitrine/pipeline/package/scan_colour.h"
#include "vitrine/pipeline/uv/atlas.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace vitrine;
using namespace vitrine::pipeline;
using namespace vitrine::test::scantex;
namespace fs = std::filesystem;

namespace {

constexpr double kR = 40;          // mm
constexpr int kNu = 160, kNv = 80; // the scan: 1.57 mm edges at the equator
constexpr int kTexW = 2048, kTexH = 1024, kCell = 8; // cells of 0.98 mm at the equator
constexpr int kBakeSize = 512;     // texels of about 0.35 mm on the derived sphere
constexpr double kMaxLatitudeDeg = 55; // compared band: nearer the poles the lat-long texture's cells
                                       // shrink below a baked texel (cos 55 deg x 0.98 mm = 0.56 mm)

struct Measured {
    double psnrTexture = 0, psnrVertexFromTexture = 0, psnrVertexOld = 0;
    size_t texels = 0;
    double bakeSeconds = 0, bakeVertexSeconds = 0;
};

// PSNR (8-bit sRGB, RGB) of a baked diffuse map against the oracle, over the covered texels whose every
// supersample lies inside a derived UV triangle, in the band |latitude| <= kMaxLatitudeDeg. The oracle
// averages its colour over the same supersample centres, in linear light, as the baker does.
double diffusePsnr(const bake::BakedMaps& maps, const asset::Primitive& derived, int ss, const Oracle& oracle, size_t* texels) {
    const int size = maps.diffuse.front().width, res = size * ss;
    std::vector<glm::dvec3> at(size_t(res) * size_t(res));
    std::vector<char> inside(at.size(), 0);
    for (size_t t = 0; t + 2 < derived.indices.size(); t += 3) {
        const std::uint32_t ix[3] = {derived.indices[t], derived.indices[t + 1], derived.indices[t + 2]};
        glm::dvec2 P[3];
        for (int k = 0; k < 3; ++k) P[k] = glm::dvec2(derived.uv0[ix[k]]) * double(res);
        const double area = (P[1].x - P[0].x) * (P[2].y - P[0].y) - (P[2].x - P[0].x) * (P[1].y - P[0].y);
        if (area == 0) continue;
        const int x0 = std::max(0, int(std::floor(std::min({P[0].x, P[1].x, P[2].x})))), x1 = std::min(res - 1, int(std::ceil(std::max({P[0].x, P[1].x, P[2].x}))));
        const int y0 = std::max(0, int(std::floor(std::min({P[0].y, P[1].y, P[2].y})))), y1 = std::min(res - 1, int(std::ceil(std::max({P[0].y, P[1].y, P[2].y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 c(x + 0.5, y + 0.5);
                auto edge = [&](int a, int b) { return ((P[b].x - P[a].x) * (c.y - P[a].y) - (c.x - P[a].x) * (P[b].y - P[a].y)) / area; };
                const double w0 = edge(1, 2), w1 = edge(2, 0), w2 = edge(0, 1);
                if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                const size_t i = size_t(y) * size_t(res) + size_t(x);
                at[i] = w0 * glm::dvec3(derived.positions[ix[0]]) + w1 * glm::dvec3(derived.positions[ix[1]]) + w2 * glm::dvec3(derived.positions[ix[2]]);
                inside[i] = 1;
            }
    }
    double se = 0;
    size_t n = 0;
    const double maxY = std::sin(kMaxLatitudeDeg * kPi / 180);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            if (maps.states[size_t(y) * size_t(size) + size_t(x)] != bake::TexelState::Covered) continue;
            glm::dvec3 sum(0.0);
            bool all = true, band = true;
            for (int j = 0; j < ss && all; ++j)
                for (int i = 0; i < ss; ++i) {
                    const size_t s = size_t(y * ss + j) * size_t(res) + size_t(x * ss + i);
                    if (!inside[s]) { all = false; break; }
                    band &= std::abs(at[s].y) <= maxY * glm::length(at[s]);
                    sum += oracle.colourNear(at[s]);
                }
            if (!all || !band) continue;
            const glm::dvec3 want = sum / double(ss * ss);
            for (int k = 0; k < 3; ++k) {
                const double e = std::round(255.0 * colour::srgbEncode(std::clamp(want[k], 0.0, 1.0))) - double(std::lround(255.0 * maps.diffuse.front().get(x, y, k)));
                se += e * e;
            }
            ++n;
        }
    *texels = n;
    return 10.0 * std::log10(255.0 * 255.0 / std::max(se / double(3 * n), 1e-12));
}

// master (2.5 mm edges) -> the textured scan's colour source -> derive (3,000 triangles) -> atlas (512 px)
// -> three bakes of the same derived model: from the scan's texture, from the master's vertex colours
// sampled from the texture, and from the vertex colours the master stage made before (the old path).
void runChain(const fs::path& scan, const Oracle& oracle, const std::string& name, Measured& out) {
    master::MasterSettings ms;
    ms.remesh.targetEdge = 2.5;
    auto m = master::buildMaster(scan, ms);
    ASSERT_TRUE(m) << m.message();
    ASSERT_TRUE(m->master.hasColors()) << "the master stage samples a textured scan's colours at its vertices";
    const master::TriMesh oldMaster = m->master;
    bake::BakeSettings bs;
    bs.occlusionRays = 0; // only the diffuse map is judged here
    auto texture = package::useScanTexture(scan, ms, *m, &bs);
    ASSERT_TRUE(texture) << texture.message();
    ASSERT_TRUE(*texture) << scan << " has a base colour texture";
    EXPECT_TRUE(test::contains(m->colourSource, "texture")) << m->colourSource;
    std::printf("%s: %s; master %zu faces (scan %zu)\n", name.c_str(), (*texture)->describe().c_str(), m->master.faces.size(), m->readFaces);

    derive::DecimateSettings ds;
    ds.targetTriangles = 3000;
    auto lod = derive::decimate(m->master, ds);
    ASSERT_TRUE(lod) << lod.message();
    uv::AtlasSettings as;
    as.size = kBakeSize;
    as.masterTriangles = m->master.faces.size();
    as.partition = uv::choosePartition(m->master, as.featureAngleDeg);
    auto atlas = uv::buildAtlas(*lod, as);
    ASSERT_TRUE(atlas) << atlas.message();
    const asset::Primitive& derived = atlas->primitive;
    bs.size = kBakeSize;

    const fs::path dir = test::scratchDir("bake_scan_texture_" + name);
    Result<bake::BakedMaps> fromTexture = makeError("not baked");
    out.bakeSeconds = test::secondsOf([&] { fromTexture = bake::bakeMaps(m->master, derived, bs); });
    ASSERT_TRUE(fromTexture) << fromTexture.message();
    EXPECT_EQ(fromTexture->report.misses, 0u);
    bs.colour = nullptr;
    Result<bake::BakedMaps> fromVertices = makeError("not baked");
    out.bakeVertexSeconds = test::secondsOf([&] { fromVertices = bake::bakeMaps(m->master, derived, bs); });
    ASSERT_TRUE(fromVertices) << fromVertices.message();
    auto fromOld = bake::bakeMaps(oldMaster, derived, bs);
    ASSERT_TRUE(fromOld) << fromOld.message();
    ASSERT_TRUE(bake::writeMaps(dir / "texture", name, *fromTexture));
    ASSERT_TRUE(bake::writeMaps(dir / "old", name, *fromOld));

    out.psnrTexture = diffusePsnr(*fromTexture, derived, bs.supersample, oracle, &out.texels);
    size_t n = 0;
    out.psnrVertexFromTexture = diffusePsnr(*fromVertices, derived, bs.supersample, oracle, &n);
    out.psnrVertexOld = diffusePsnr(*fromOld, derived, bs.supersample, oracle, &n);
    std::printf("%s: diffuse PSNR vs the source texture over %zu texels (|lat| <= %.0f deg): scan texture %.2f dB, "
                "master vertex colours from the texture %.2f dB, old vertex-colour path %.2f dB; bakeMaps %.2f s (%.2f s from vertex colours); maps in %s\n",
                name.c_str(), out.texels, kMaxLatitudeDeg, out.psnrTexture, out.psnrVertexFromTexture, out.psnrVertexOld, out.bakeSeconds, out.bakeVertexSeconds,
                dir.string().c_str());
}

// Thresholds: the scan-texture bake must reproduce the resampled texture (>= 40 dB on 8-bit sRGB, measured 49.9 (OBJ) and 50.0 dB (glTF); the
// residual is the sub-texel offset between the baker's path, along the derived normal to the master then to
// the scan's closest point, and the oracle's, straight to the scan's closest point) and beat the old path by
// >= 20 dB (measured 13.4 and 13.6 dB: vertex colours 2.5 mm apart cannot hold 1 mm cells; sampled from the
// texture over each vertex's dual cell they reach 14.2 and 14.4 dB).
constexpr double kMinPsnrDb = 40, kMinGainDb = 20;

TEST(BakeScanTexture, objWithMtlKeepsItsTexture) {
    const fs::path dir = test::scratchDir("scan_texture_obj");
    const asset::Primitive scan = sphereBand(kR, kNu, kNv, 0, kNv, 0.0f);
    const ImageData texture = cellTexture(kTexW, kTexH, kCell, 1);
    ASSERT_TRUE(writeImage(dir / "albedo.png", texture));
    writeObjScan(dir, scan, "albedo.png");
    Oracle oracle;
    oracle.add(scan, 0);
    oracle.materials.push_back({&texture, asset::Wrap::Repeat, asset::Wrap::Repeat, glm::dvec3(1.0)}); // MTL: -clamp off by default
    oracle.finish();
    Measured r;
    ASSERT_NO_FATAL_FAILURE(runChain(dir / "scan.obj", oracle, "obj", r));
    EXPECT_GT(r.texels, 20000u);
    EXPECT_GE(r.psnrTexture, kMinPsnrDb);
    EXPECT_GE(r.psnrTexture, r.psnrVertexOld + kMinGainDb);
}

// Two materials and textures (north and south hemispheres), a base colour factor, and the south's u in
// [1, 2] under a MIRRORED_REPEAT wrapS (glTF 2.0 §3.8.4.3): it reads the image mirrored left to right.
TEST(BakeScanTexture, gltfWithTwoMaterialsAndWrapModesKeepsItsTexture) {
    const fs::path dir = test::scratchDir("scan_texture_gltf");
    asset::Primitive north = sphereBand(kR, kNu, kNv, 0, kNv / 2, 0.0f), south = sphereBand(kR, kNu, kNv, kNv / 2, kNv, 1.0f);
    north.material = 0, south.material = 1;
    asset::Scene s = asset::sceneFromPrimitive(north, "scan", "");
    s.meshes[0].primitives.push_back(south);
    s.images = {cellTexture(kTexW, kTexH, kCell, 2), cellTexture(kTexW, kTexH, kCell, 3)};
    asset::Sampler repeat, mirrored;
    mirrored.wrapS = asset::Wrap::MirroredRepeat;
    s.samplers = {repeat, mirrored};
    s.textures = {{0, 0}, {1, 1}};
    asset::Material a, b;
    a.name = "north", b.name = "south";
    a.metallicFactor = b.metallicFactor = 0;
    a.baseColorTexture.texture = 0, b.baseColorTexture.texture = 1;
    b.baseColorFactor = glm::vec4(0.8f, 0.9f, 1.0f, 1.0f);
    s.materials = {a, b};
    ASSERT_TRUE(writeGlb(dir / "scan.glb", s));
    Oracle oracle;
    oracle.add(north, 0);
    oracle.add(south, 1);
    oracle.materials.push_back({&s.images[0], asset::Wrap::Repeat, asset::Wrap::Repeat, glm::dvec3(1.0)});
    oracle.materials.push_back({&s.images[1], asset::Wrap::MirroredRepeat, asset::Wrap::Repeat, glm::dvec3(0.8, 0.9, 1.0)});
    oracle.finish();
    Measured r;
    ASSERT_NO_FATAL_FAILURE(runChain(dir / "scan.glb", oracle, "gltf", r));
    EXPECT_GT(r.texels, 20000u);
    EXPECT_GE(r.psnrTexture, kMinPsnrDb);
    EXPECT_GE(r.psnrTexture, r.psnrVertexOld + kMinGainDb);
}

} // namespace
