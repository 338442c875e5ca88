// MikkTSpace tangents against the reference implementation (npm `mikktspace`, a WASM build of
// mikktspace.c, run by tests/importer/mikktspace_reference.js) on generated meshes: a UV sphere with its
// seam and poles, the same sphere with mirrored UVs, a capped cylinder, a plane with degenerate
// triangles of every kind, and a randomly perturbed grid with folded UVs.
#include "vitrine/tangents.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

struct Mesh {
    std::vector<glm::vec3> p, n;
    std::vector<glm::vec2> uv;
    std::vector<std::uint32_t> idx;
    void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) { idx.insert(idx.end(), {a, b, c, a, c, d}); }
};

// Latitude rings x longitude segments; the seam column and the pole rows are duplicated vertices, so the
// pole rows hold triangles with two equal positions. `mirrored`: u runs 1 -> 0 -> 1 around the sphere,
// sharing the vertices on the mirror line (u = 0) between both halves.
Mesh uvSphere(int rings, int segs, float radiusMm, bool mirrored) {
    Mesh m;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segs; ++j) {
            const float th = float(M_PI) * i / rings, ph = 2.0f * float(M_PI) * j / segs;
            const glm::vec3 d(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            m.p.push_back(radiusMm * d);
            m.n.push_back(d);
            const float u = float(j) / segs;
            m.uv.emplace_back(mirrored ? std::abs(2.0f * u - 1.0f) : u, float(i) / rings);
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segs; ++j) {
            const std::uint32_t a = i * (segs + 1) + j, b = a + 1, c = a + segs + 2, d = a + segs + 1;
            m.quad(a, b, c, d);
        }
    return m;
}

// Open tube along +Y with a seam, plus two caps (hard edges: own vertices, axial normals, planar UVs).
Mesh cappedCylinder(int segs, float radiusMm, float heightMm) {
    Mesh m;
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= segs; ++j) {
            const float ph = 2.0f * float(M_PI) * j / segs;
            m.p.emplace_back(radiusMm * std::cos(ph), k * heightMm, radiusMm * std::sin(ph));
            m.n.emplace_back(std::cos(ph), 0.0f, std::sin(ph));
            m.uv.emplace_back(float(j) / segs, 1.0f - k);
        }
    for (int j = 0; j < segs; ++j) m.quad(j, j + segs + 1, j + segs + 2, j + 1);
    for (int k = 0; k <= 1; ++k) {
        const std::uint32_t centre = std::uint32_t(m.p.size());
        const float y = k * heightMm, ny = k ? 1.0f : -1.0f;
        m.p.emplace_back(0.0f, y, 0.0f), m.n.emplace_back(0.0f, ny, 0.0f), m.uv.emplace_back(0.5f, 0.5f);
        for (int j = 0; j < segs; ++j) {
            const float ph = 2.0f * float(M_PI) * j / segs;
            m.p.emplace_back(radiusMm * std::cos(ph), y, radiusMm * std::sin(ph));
            m.n.emplace_back(0.0f, ny, 0.0f);
            m.uv.emplace_back(0.5f + 0.5f * std::cos(ph), 0.5f + 0.5f * std::sin(ph));
        }
        for (int j = 0; j < segs; ++j) {
            const std::uint32_t a = centre + 1 + j, b = centre + 1 + (j + 1) % segs;
            if (k) m.idx.insert(m.idx.end(), {centre, b, a});
            else m.idx.insert(m.idx.end(), {centre, a, b});
        }
    }
    return m;
}

// A 6x6 grid plus triangles that are degenerate in every way the reference distinguishes: two equal
// positions (sharing welded vertices with good triangles, and on a vertex used by nothing else), zero
// UV area with a good position area, and all three UVs equal.
Mesh degeneratePlane() {
    Mesh m;
    const int g = 6;
    for (int i = 0; i <= g; ++i)
        for (int j = 0; j <= g; ++j) {
            m.p.emplace_back(10.0f * j, 10.0f * i, 0.0f);
            m.n.emplace_back(0.0f, 0.0f, 1.0f);
            m.uv.emplace_back(float(j) / g, 1.0f - float(i) / g);
        }
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const std::uint32_t a = i * (g + 1) + j;
            if (i == 2 && j == 3) continue; // a hole, filled below with UV-degenerate triangles
            m.quad(a, a + 1, a + g + 2, a + g + 1);
        }
    m.idx.insert(m.idx.end(), {8, 9, 8});   // repeated index
    m.idx.insert(m.idx.end(), {10, 17, 10}); // repeated index, other vertices
    // Two positions equal but different indices (same position, normal and UV -> welded).
    const std::uint32_t dup = std::uint32_t(m.p.size());
    m.p.push_back(m.p[20]), m.n.push_back(m.n[20]), m.uv.push_back(m.uv[20]);
    m.idx.insert(m.idx.end(), {20, 21, dup});
    // A vertex that only degenerate triangles use: it keeps the reference's default frame.
    const std::uint32_t lone = std::uint32_t(m.p.size());
    m.p.emplace_back(100.0f, 100.0f, 0.0f), m.n.emplace_back(0.0f, 0.0f, 1.0f), m.uv.emplace_back(0.9f, 0.1f);
    m.idx.insert(m.idx.end(), {lone, lone, 3});
    // The hole's quad: its own vertices with zero UV area (collinear UVs), then all UVs equal.
    const std::uint32_t a = 2 * (g + 1) + 3, q = std::uint32_t(m.p.size());
    for (std::uint32_t v : {a, a + 1, a + g + 2, a + g + 1}) m.p.push_back(m.p[v]), m.n.push_back(m.n[v]);
    m.uv.insert(m.uv.end(), {{0.2f, 0.2f}, {0.3f, 0.3f}, {0.4f, 0.4f}, {0.7f, 0.7f}});
    m.idx.insert(m.idx.end(), {q, q + 1, q + 2});
    const std::uint32_t r = std::uint32_t(m.p.size());
    for (std::uint32_t v : {q, q + 2, q + 3}) m.p.push_back(m.p[v]), m.n.push_back(m.n[v]), m.uv.emplace_back(0.5f, 0.5f);
    m.idx.insert(m.idx.end(), {r, r + 1, r + 2});
    return m;
}

// A bumpy 12x12 grid with tilted normals and jittered UVs, some triangles' UV windings flipped.
Mesh noisyGrid(unsigned seed) {
    Mesh m;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const int g = 12;
    for (int i = 0; i <= g; ++i)
        for (int j = 0; j <= g; ++j) {
            m.p.emplace_back(5.0f * j + u(rng), 5.0f * i + u(rng), 2.0f * u(rng));
            m.n.push_back(glm::normalize(glm::vec3(0.3f * u(rng), 0.3f * u(rng), 1.0f)));
            m.uv.emplace_back(float(j) / g + 0.07f * u(rng), float(i) / g + 0.07f * u(rng));
        }
    for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
            const std::uint32_t a = i * (g + 1) + j;
            m.quad(a, a + 1, a + g + 2, a + g + 1);
        }
    return m;
}

// The reference's tangents, per corner, for the mesh given unindexed.
std::vector<glm::vec4> reference(const Mesh& m, const std::string& name) {
    const fs::path dir = test::scratchDir("mikk_" + name);
    const std::uint32_t n = std::uint32_t(m.idx.size());
    std::vector<float> f;
    for (auto i : m.idx) f.insert(f.end(), {m.p[i].x, m.p[i].y, m.p[i].z});
    for (auto i : m.idx) f.insert(f.end(), {m.n[i].x, m.n[i].y, m.n[i].z});
    for (auto i : m.idx) f.insert(f.end(), {m.uv[i].x, m.uv[i].y});
    std::vector<unsigned char> bytes(4 + f.size() * 4);
    std::memcpy(bytes.data(), &n, 4);
    std::memcpy(bytes.data() + 4, f.data(), f.size() * 4);
    test::writeBytes(dir / "in.bin", bytes);
    std::string log;
    const int rc = test::runCommand("node '" + (test::sourceDir() / "tests/importer/mikktspace_reference.js").string() +
                                        "' '" + (dir / "in.bin").string() + "' '" + (dir / "out.bin").string() + "'",
                                    &log);
    EXPECT_EQ(rc, 0) << log;
    std::vector<glm::vec4> out(n);
    std::ifstream in(dir / "out.bin", std::ios::binary);
    in.read(reinterpret_cast<char*>(out.data()), std::streamsize(out.size() * sizeof(glm::vec4)));
    EXPECT_EQ(size_t(in.gcount()), out.size() * sizeof(glm::vec4)) << "reference output short";
    return out;
}

struct Agreement {
    double maxAngleDeg = 0;
    size_t handednessMismatches = 0, corners = 0;
};

// Ours vs the reference per corner; the reference's sign is for the UVs it was given (tangents.h).
Agreement compare(const std::vector<glm::vec4>& ours, const std::vector<glm::vec4>& ref) {
    Agreement a;
    a.corners = ref.size();
    for (size_t c = 0; c < ref.size() && c < ours.size(); ++c) {
        const glm::dvec3 x = glm::normalize(glm::dvec3(ours[c])), y = glm::normalize(glm::dvec3(ref[c]));
        a.maxAngleDeg = std::max(a.maxAngleDeg, std::acos(std::clamp(glm::dot(x, y), -1.0, 1.0)) * 180.0 / M_PI);
        if (ours[c].w != -ref[c].w) ++a.handednessMismatches;
    }
    return a;
}

void expectMatchesReference(const Mesh& m, const std::string& name) {
    const auto ref = reference(m, name);
    const auto ours = computeTangentsPerCorner(m.p, m.n, m.uv, m.idx);
    ASSERT_EQ(ours.size(), m.idx.size());
    const Agreement a = compare(ours, ref);
    std::printf("[mikk] %-16s %6zu corners: max angle %.3g deg, handedness mismatches %zu\n", name.c_str(), a.corners,
                a.maxAngleDeg, a.handednessMismatches);
    EXPECT_LT(a.maxAngleDeg, 0.01) << name;
    EXPECT_EQ(a.handednessMismatches, 0u) << name;
}

} // namespace

TEST(MikkTSpace, flatQuadTangentAlongUAndBitangentUpTheImage) {
    // glTF UVs: v grows down the image, here towards -Y; the bitangent cross(N, T) * w must point up (+Y).
    Mesh m;
    m.p = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
    m.n.assign(4, {0, 0, 1});
    m.uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    m.quad(0, 1, 2, 3);
    for (const auto& t : computeTangents(m.p, m.n, m.uv, m.idx)) {
        EXPECT_NEAR(glm::distance(glm::vec3(t), glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
        const glm::vec3 b = glm::cross(glm::vec3(0, 0, 1), glm::vec3(t)) * t.w;
        EXPECT_NEAR(b.y, 1.0f, 1e-6f);
    }
}

TEST(MikkTSpace, uvSphereWithSeamAndPolesMatchesReference) { expectMatchesReference(uvSphere(16, 32, 25.0f, false), "sphere"); }
TEST(MikkTSpace, mirroredUvSphereMatchesReference) { expectMatchesReference(uvSphere(12, 24, 25.0f, true), "mirrored_sphere"); }
TEST(MikkTSpace, cappedCylinderMatchesReference) { expectMatchesReference(cappedCylinder(20, 15.0f, 40.0f), "cylinder"); }
TEST(MikkTSpace, degenerateTrianglesMatchReference) { expectMatchesReference(degeneratePlane(), "degenerate"); }
TEST(MikkTSpace, noisyGridWithFoldedUvsMatchesReference) {
    for (unsigned seed : {1u, 2u, 3u}) expectMatchesReference(noisyGrid(seed), "noisy_" + std::to_string(seed));
}

TEST(MikkTSpace, perVertexResultEqualsPerCornerWhereSeamsAreSplit) {
    // The plain sphere's seams are split, so every vertex's corners agree.
    const Mesh m = uvSphere(16, 32, 25.0f, false);
    const auto corner = computeTangentsPerCorner(m.p, m.n, m.uv, m.idx);
    const auto vertex = computeTangents(m.p, m.n, m.uv, m.idx);
    ASSERT_EQ(vertex.size(), m.p.size());
    size_t differ = 0;
    for (size_t c = 0; c < m.idx.size(); ++c) differ += vertex[m.idx[c]] != corner[c];
    EXPECT_EQ(differ, 0u);
}

TEST(MikkTSpace, splittingReproducesReferenceOnSharedMirrorSeam) {
    const Mesh m = uvSphere(12, 24, 25.0f, true);
    asset::Primitive p;
    p.positions = m.p, p.normals = m.n, p.uv0 = m.uv, p.indices = m.idx;
    // Without splitting, the shared mirror-line vertices cannot hold both handednesses.
    const auto ref = reference(m, "mirrored_split");
    const auto perVertex = computeTangents(m.p, m.n, m.uv, m.idx);
    std::vector<glm::vec4> unsplit;
    for (auto i : m.idx) unsplit.push_back(perVertex[i]);
    EXPECT_GT(compare(unsplit, ref).handednessMismatches, 0u);

    ASSERT_TRUE(generateTangentsSplitting(p));
    EXPECT_GT(p.positions.size(), m.p.size()); // the mirror-line vertices were duplicated
    ASSERT_EQ(p.tangents.size(), p.positions.size());
    ASSERT_EQ(p.uv0.size(), p.positions.size());
    std::vector<glm::vec4> split;
    for (size_t c = 0; c < p.indices.size(); ++c) {
        EXPECT_EQ(p.positions[p.indices[c]], m.p[m.idx[c]]);
        EXPECT_EQ(p.uv0[p.indices[c]], m.uv[m.idx[c]]);
        split.push_back(p.tangents[p.indices[c]]);
    }
    const Agreement a = compare(split, ref);
    EXPECT_LT(a.maxAngleDeg, 0.01);
    EXPECT_EQ(a.handednessMismatches, 0u);
}

TEST(MikkTSpace, splittingNeedsNormalsAndTheUvSet) {
    asset::Primitive p;
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    p.indices = {0, 1, 2};
    p.uv0 = {{0, 0}, {1, 0}, {0, 1}};
    EXPECT_FALSE(generateTangentsSplitting(p));
    p.normals.assign(3, {0, 0, 1});
    EXPECT_FALSE(generateTangentsSplitting(p, 1));
    EXPECT_TRUE(generateTangentsSplitting(p, 0));
    EXPECT_EQ(p.tangents.size(), 3u);
}

// Where a corner's uv gradient projects to nothing on its vertex's plane (the tangent along the vertex
// normal: a normal that leans far from its face, as a hardened normal can), the reference leaves a zero
// frame; the glb would then fail the Khronos validator (ACCESSOR_VECTOR3_NON_UNIT), which the package's mid
// level once did. Every written tangent is a unit vector perpendicular to its normal.
TEST(MikkTSpace, cornersWithoutAUsableGradientStillGetUnitTangents) {
    asset::Primitive p;
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    p.normals.assign(3, {1, 0, 0}); // along the u gradient
    p.uv0 = {{0, 0}, {1, 0}, {0, 1}};
    p.indices = {0, 1, 2};
    const auto reference = computeTangentsPerCorner(p.positions, p.normals, p.uv0, p.indices);
    EXPECT_EQ(glm::length(glm::vec3(reference[0])), 0.0f) << "the reference gives a frame here: the test does not test";
    ASSERT_TRUE(generateTangentsSplitting(p));
    for (size_t v = 0; v < p.tangents.size(); ++v) {
        const glm::vec3 t(p.tangents[v]);
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f) << v;
        EXPECT_NEAR(glm::dot(t, p.normals[v]), 0.0f, 1e-5f) << v;
        EXPECT_EQ(std::abs(p.tangents[v].w), 1.0f) << v;
    }
    for (const glm::vec4& t : computeTangents(p.positions, p.normals, p.uv0, p.indices)) EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-5f);
}
