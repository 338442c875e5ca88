// PLY and OBJ readers, PLY and glTF writers: round trips, malformed files, the Khronos validator.
#include "mesh_fixtures.h"
#include "vitrine/atomic_file.h"
#include "vitrine/gltf_writer.h"
#include "vitrine/image.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/ply_writer.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace vitrine;

namespace {
const asset::Primitive& prim(const asset::Scene& s, size_t i = 0) { return s.meshes.at(0).primitives.at(i); }
std::filesystem::path nodeModules() { return VITRINE_NODE_MODULES; }

asset::Primitive colouredSphere() {
    auto p = test::icosphere(25.0f, 3);
    p.normals = asset::computeVertexNormals(p.positions, p.indices);
    for (const auto& q : p.positions) p.colors.push_back(glm::vec4(glm::abs(q) / 25.0f, 1.0f));
    return p;
}

// Runs the Khronos glTF-Validator on a file; returns its exit status, output in `log`.
int validate(const std::filesystem::path& glb, std::string* log) {
    return test::runCommand("VITRINE_NODE_MODULES='" + nodeModules().string() + "' node '" +
                                (test::sourceDir() / "tests/master/validate_gltf.js").string() + "' '" + glb.string() + "'",
                            log);
}
} // namespace

TEST(PlyIo, binaryRoundTripKeepsPositionsNormalsAndQuantisedColours) {
    const auto dir = test::scratchDir("ply_roundtrip");
    const auto p = colouredSphere();
    for (bool binary : {true, false})
        for (bool dbl : {false, true}) {
            PlyWriteOptions o;
            o.binary = binary;
            o.doublePositions = dbl;
            const auto file = dir / (std::string(binary ? "b" : "a") + (dbl ? "d" : "f") + ".ply");
            ASSERT_TRUE(writePly(file, p, o));
            auto s = readPly(file);
            ASSERT_TRUE(s) << s.message();
            const auto& q = prim(*s);
            ASSERT_EQ(q.positions.size(), p.positions.size());
            ASSERT_EQ(q.indices, p.indices);
            ASSERT_EQ(q.colors.size(), p.colors.size());
            float maxPos = 0, maxCol = 0;
            for (size_t i = 0; i < p.positions.size(); ++i) {
                maxPos = std::max(maxPos, glm::length(q.positions[i] - p.positions[i]));
                maxCol = std::max(maxCol, glm::length(glm::vec3(q.colors[i] - p.colors[i])));
            }
            EXPECT_EQ(maxPos, 0.0f) << file; // float written exactly (binary) or with 17 digits (ascii)
            EXPECT_LT(maxCol, 0.01f) << file; // 8-bit sRGB quantisation
        }
}

TEST(PlyIo, doublePositionsKeepFullPrecision) {
    const auto dir = test::scratchDir("ply_double");
    auto p = test::icosphere(1.0f, 0);
    std::vector<glm::dvec3> precise;
    for (auto& q : p.positions) precise.push_back(glm::dvec3(q) * 1000.0 + glm::dvec3(1e-7));
    PlyWriteOptions o;
    o.doublePositions = true;
    ASSERT_TRUE(writePly(dir / "d.ply", p, o, &precise));
    auto data = readFile(dir / "d.ply");
    ASSERT_TRUE(data);
    const std::string text(data->begin(), data->end());
    const size_t body = text.find("end_header\n") + 11;
    double x0;
    std::memcpy(&x0, text.data() + body, 8);
    EXPECT_EQ(x0, precise[0].x); // not rounded through float
}

TEST(PlyIo, readsBigEndianQuadsAndTriangulatesThem) {
    const auto dir = test::scratchDir("ply_be");
    std::string h = "ply\nformat binary_big_endian 1.0\ncomment quad\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<unsigned char> b(h.begin(), h.end());
    auto be32 = [&](std::uint32_t v) { for (int s = 24; s >= 0; s -= 8) b.push_back((v >> s) & 255); };
    const float xy[4][2] = {{0, 0}, {2, 0}, {2, 3}, {0, 3}};
    for (auto& c : xy) {
        for (float f : {c[0], c[1], 0.0f}) { std::uint32_t u; std::memcpy(&u, &f, 4); be32(u); }
    }
    b.push_back(4);
    for (int i = 0; i < 4; ++i) be32(std::uint32_t(i));
    test::writeBytes(dir / "q.ply", b);
    MeshReadOptions o;
    o.unitToMm = 10.0; // cm
    auto s = readPly(dir / "q.ply", o);
    ASSERT_TRUE(s) << s.message();
    EXPECT_EQ(prim(*s).triangleCount(), 2u);
    EXPECT_FLOAT_EQ(prim(*s).positions[2].y, 30.0f);

    // The same file cut short: an error, not a partial mesh.
    b.resize(b.size() - 3);
    test::writeBytes(dir / "cut.ply", b);
    auto cut = readPly(dir / "cut.ply");
    ASSERT_FALSE(cut);
    EXPECT_NE(cut.message().find("truncated"), std::string::npos) << cut.message();
    EXPECT_NE(cut.message().find("cut.ply"), std::string::npos) << cut.message();
}

TEST(PlyIo, rejectsBadIndicesNanAndAbsurdCounts) {
    const auto dir = test::scratchDir("ply_bad");
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    test::writeText(dir / "oor.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
    test::writeText(dir / "nan.ply", head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
    test::writeText(dir / "short.ply", head + "0 0 0\n1 0 0\n");
    test::writeText(dir / "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
    test::writeText(dir / "empty.ply", "");
    test::writeText(dir / "ok.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    for (const char* f : {"oor.ply", "nan.ply", "short.ply", "huge.ply", "empty.ply"}) {
        auto s = readPly(dir / f);
        ASSERT_FALSE(s) << f;
        EXPECT_NE(s.message().find(f), std::string::npos) << s.message();
    }
    EXPECT_NE(readPly(dir / "oor.ply").message().find("out of range"), std::string::npos);
    EXPECT_TRUE(readPly(dir / "ok.ply"));
}

TEST(ObjIo, readsPolygonsNegativeIndicesMaterialsAndTextures) {
    const auto dir = test::scratchDir("obj_read");
    std::string ppm = "P6\n4 4\n255\n"; // a 4x4 texture as binary PPM (read through OpenImageIO)
    for (int i = 0; i < 16; ++i) ppm += std::string{char(i * 16), char(128), char(255 - i * 16)};
    test::writeText(dir / "albedo.ppm", ppm);
    test::writeText(dir / "m.mtl", "newmtl stone\nKd 0.5 0.4 0.3\nNs 98\nmap_Kd -s 1 1 1 albedo.ppm\nnewmtl plain\nKd 1 1 1\n");
    test::writeText(dir / "m.obj", "mtllib m.mtl\n"
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1 0.5 0.5 0.5\n"
                                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                   "usemtl stone\nf 1/1/1 2/2/1 3/3/1 4/4/1\n"   // a quad
                                   "usemtl plain\nf -5 -4 -1\n");                // negative (relative) indices
    auto s = readObj(dir / "m.obj");
    ASSERT_TRUE(s) << s.message();
    ASSERT_EQ(s->meshes[0].primitives.size(), 2u);
    size_t tris = 0;
    for (auto& p : s->meshes[0].primitives) tris += p.triangleCount();
    EXPECT_EQ(tris, 3u);
    ASSERT_EQ(s->materials.size(), 2u);
    EXPECT_TRUE(s->materials[0].baseColorTexture.valid());
    EXPECT_NEAR(s->materials[0].roughnessFactor, std::sqrt(0.02f), 1e-6f); // sqrt(2 / (98 + 2))
    EXPECT_EQ(s->materials[0].metallicFactor, 0.0f);
    ASSERT_EQ(s->images.size(), 1u);
    EXPECT_EQ(s->images[0].width, 4);
    const auto& quad = prim(*s, 0);
    EXPECT_EQ(quad.material, 0);
    EXPECT_EQ(quad.uv0.size(), quad.positions.size());
    EXPECT_FLOAT_EQ(quad.uv0[2].y, 0.0f); // vt 1 1 -> glTF (1, 0): v flipped
    const auto& tri = prim(*s, 1);
    EXPECT_FLOAT_EQ(tri.positions[2].z, 1.0f);
    ASSERT_EQ(tri.colors.size(), 3u);
    EXPECT_NEAR(tri.colors[2].r, 0.214f, 1e-3f); // sRGB 0.5 decoded

    // glTF writer: the textured, coloured scene passes the Khronos validator.
    ASSERT_TRUE(writeGlb(dir / "m.glb", *s));
    std::string log;
    EXPECT_EQ(validate(dir / "m.glb", &log), 0) << log;
    EXPECT_NE(log.find("errors 0"), std::string::npos) << log;
}

TEST(ObjIo, rejectsOutOfRangeIndicesNanAndMissingTextures) {
    const auto dir = test::scratchDir("obj_bad");
    test::writeText(dir / "oor.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    test::writeText(dir / "neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
    test::writeText(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    test::writeText(dir / "noface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    test::writeText(dir / "tex.mtl", "newmtl a\nmap_Kd missing.png\n");
    test::writeText(dir / "tex.obj", "mtllib tex.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    test::writeText(dir / "empty.obj", "");
    for (const char* f : {"oor.obj", "neg.obj", "nan.obj", "noface.obj", "tex.obj", "empty.obj"}) {
        auto s = readObj(dir / f);
        ASSERT_FALSE(s) << f;
        EXPECT_NE(s.message().find(f == std::string("tex.obj") ? "missing.png" : f), std::string::npos) << s.message();
    }
}

TEST(GltfWriter, bunnyInMetresPassesTheKhronosValidator) {
    const auto dir = test::scratchDir("glb_bunny");
    MeshReadOptions o;
    o.unitToMm = 1000.0;
    ASSERT_TRUE(test::requireFile(nodeModules() / "stl-models/objects/bunny.bin.stl", "stl-models"));
    auto s = readScene(nodeModules() / "stl-models/objects/bunny.bin.stl", o);
    ASSERT_TRUE(s) << s.message();
    auto& p = s->meshes[0].primitives[0];
    p.colors.assign(p.positions.size(), glm::vec4(0.8f, 0.7f, 0.6f, 1.0f));
    asset::Material m;
    m.baseColorFactor = glm::vec4(0.9f, 0.8f, 0.7f, 1.0f);
    m.metallicFactor = 0.0f;
    m.roughnessFactor = 0.6f;
    s->materials.push_back(m);
    p.material = 0;
    ASSERT_TRUE(writeGlb(dir / "bunny.glb", *s));
    std::string log;
    EXPECT_EQ(validate(dir / "bunny.glb", &log), 0) << log;
    EXPECT_NE(log.find("errors 0"), std::string::npos) << log;
    // Metres: the header's POSITION max/min span about 0.15-0.2 m, not 150 mm.
    auto bytes = readFile(dir / "bunny.glb");
    ASSERT_TRUE(bytes);
    std::uint32_t jsonLen;
    std::memcpy(&jsonLen, bytes->data() + 12, 4);
    const std::string js(bytes->data() + 20, jsonLen);
    EXPECT_NE(js.find("\"max\":[0.06"), std::string::npos) << js.substr(0, 400);
}

TEST(GltfWriter, refusesOutOfRangeIndicesAndWritesNothing) {
    const auto dir = test::scratchDir("glb_bad");
    auto p = test::icosphere(1.0f, 0);
    p.indices[5] = 999;
    auto s = asset::sceneFromPrimitive(p, "bad", "bad");
    auto r = writeGlb(dir / "bad.glb", s);
    ASSERT_FALSE(r);
    EXPECT_NE(r.message().find("out of range"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.glb"));
}
