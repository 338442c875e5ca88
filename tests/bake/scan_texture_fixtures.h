#pragma once
// Textured test scans for the diffuse-from-the-scan's-texture bake (bake/scan_texture.h), and the oracle
// the baked maps are judged by:
//   scan     = a latitude-longitude sphere of radius R (mm, +Y up), its seam column duplicated, uv0 in glTF
//              convention u = longitude / 2 pi, v = colatitude / pi ((0,0) the top left: the north pole);
//   texture  = square cells of `cell` texels, each a random sRGB colour, much finer than the master's
//              vertex spacing;
//   oracle   = the source texture resampled at a point: its closest point on the scan, that face's
//              barycentric uv, then bilinear sampling in linear light (exact sRGB decoding, the sampler's
//              wrap modes), written here from the specifications, independently of pipeline/master.
#include "vitrine/asset.h"
#include "vitrine/colour.h"
#include "vitrine/image.h"
#include "vitrine/pipeline/master/aabb_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

namespace vitrine::test::scantex {

constexpr double kPi = std::numbers::pi;

// Rows j0..j1 (of nv between the poles) of the sphere, columns 0..nu (the last duplicates the first);
// uv0 = (uOffset + i / nu, j / nv).
inline asset::Primitive sphereBand(double R, int nu, int nv, int j0, int j1, float uOffset) {
    asset::Primitive p;
    for (int j = j0; j <= j1; ++j)
        for (int i = 0; i <= nu; ++i) {
            // The seam column and the poles at bit-identical positions, so that the repair welds them.
            const double theta = kPi * j / nv, phi = 2 * kPi * (i % nu) / nu;
            const glm::dvec3 d = j == 0 || j == nv ? glm::dvec3(0, j == 0 ? 1 : -1, 0)
                                                   : glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            p.positions.push_back(glm::vec3(R * d));
            p.normals.push_back(glm::vec3(d));
            p.uv0.push_back({uOffset + float(i) / float(nu), float(j) / float(nv)});
        }
    auto id = [&](int i, int j) { return std::uint32_t((j - j0) * (nu + 1) + i); };
    for (int j = j0; j < j1; ++j)
        for (int i = 0; i < nu; ++i) // outward: counter-clockwise seen from outside
            for (auto v : {id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i + 1, j)}) p.indices.push_back(v);
    return p;
}

inline std::uint32_t hash(std::uint32_t x) {
    x ^= x >> 16, x *= 0x7feb352du, x ^= x >> 15, x *= 0x846ca68bu, x ^= x >> 16;
    return x;
}

// RGB8, cells of cell x cell texels, each an sRGB colour with channels in [24, 231].
inline ImageData cellTexture(int w, int h, int cell, std::uint32_t seed) {
    ImageData im(w, h, 3, PixelType::U8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t c = hash(seed ^ hash(std::uint32_t(x / cell) * 7919u + std::uint32_t(y / cell) * 104729u));
            for (int k = 0; k < 3; ++k) im.bytes[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(k)] = std::uint8_t(24 + ((c >> (8 * k)) & 0xff) * 208 / 256);
        }
    return im;
}

// OBJ: v up (Wavefront OBJ, "vt u v": v = 0 at the bottom of the image); the importer flips it to glTF's v.
// Writes dir/<stem>.obj and dir/<stem>.mtl, whose map_Kd names `texture`.
inline void writeObjScan(const std::filesystem::path& dir, const asset::Primitive& p, const std::string& texture, const std::string& stem = "scan") {
    std::ofstream obj(dir / (stem + ".obj"));
    obj << "# latitude-longitude sphere, mm\nmtllib " << stem << ".mtl\nusemtl albedo\n";
    char b[160];
    for (const auto& q : p.positions) std::snprintf(b, sizeof b, "v %.9g %.9g %.9g\n", q.x, q.y, q.z), obj << b;
    for (const auto& t : p.uv0) std::snprintf(b, sizeof b, "vt %.9g %.9g\n", t.x, 1.0 - double(t.y)), obj << b;
    for (size_t t = 0; t + 2 < p.indices.size(); t += 3)
        obj << "f " << p.indices[t] + 1 << "/" << p.indices[t] + 1 << " " << p.indices[t + 1] + 1 << "/" << p.indices[t + 1] + 1 << " "
            << p.indices[t + 2] + 1 << "/" << p.indices[t + 2] + 1 << "\n";
    std::ofstream(dir / (stem + ".mtl")) << "newmtl albedo\nKd 1 1 1\nmap_Kd " << texture << "\n";
}

struct OracleMaterial {
    const ImageData* image = nullptr;
    asset::Wrap wrapS = asset::Wrap::Repeat, wrapT = asset::Wrap::Repeat;
    glm::dvec3 factor{1.0};
};

// The scan as the oracle sees it: faces with their corner uvs and material.
class Oracle {
  public:
    void add(const asset::Primitive& p, int material) {
        const auto base = std::uint32_t(m_mesh.positions.size());
        for (const auto& q : p.positions) m_mesh.positions.push_back(glm::dvec3(q));
        for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            const std::uint32_t a = p.indices[t], b = p.indices[t + 1], c = p.indices[t + 2];
            m_mesh.faces.push_back({base + a, base + b, base + c});
            m_uv.push_back({p.uv0[a], p.uv0[b], p.uv0[c]});
            m_material.push_back(material);
        }
    }
    std::vector<OracleMaterial> materials;
    void finish() { m_tree = std::make_unique<pipeline::master::AabbTree>(m_mesh); }

    // Linear RGB of the source texture at the scan's closest point to p.
    glm::dvec3 colourNear(const glm::dvec3& p) const {
        const auto c = m_tree->closest(p);
        const auto& uv = m_uv[c.face];
        const glm::dvec2 st = c.bary.x * glm::dvec2(uv[0]) + c.bary.y * glm::dvec2(uv[1]) + c.bary.z * glm::dvec2(uv[2]);
        const OracleMaterial& m = materials[size_t(m_material[c.face])];
        return m.factor * bilinear(*m.image, m.wrapS, m.wrapT, st);
    }

    // OpenGL 4.6 §8.14.2 (what glTF 2.0's sampler wrap modes are): wrap each texel index, then interpolate
    // the four texels, each decoded by IEC 61966-2-1 first.
    static glm::dvec3 bilinear(const ImageData& im, asset::Wrap ws, asset::Wrap wt, glm::dvec2 st) {
        auto wrap = [](long i, long n, asset::Wrap w) -> long {
            if (w == asset::Wrap::ClampToEdge) return std::clamp(i, 0L, n - 1);
            if (w == asset::Wrap::MirroredRepeat) {
                const long m = ((i % (2 * n)) + 2 * n) % (2 * n);
                return m < n ? m : 2 * n - 1 - m;
            }
            return ((i % n) + n) % n;
        };
        const double x = st.x * im.width - 0.5, y = st.y * im.height - 0.5;
        const long x0 = long(std::floor(x)), y0 = long(std::floor(y));
        const double fx = x - double(x0), fy = y - double(y0);
        auto texel = [&](long i, long j) {
            const int xi = int(wrap(i, im.width, ws)), yj = int(wrap(j, im.height, wt));
            return glm::dvec3(colour::srgbDecode(im.get(xi, yj, 0)), colour::srgbDecode(im.get(xi, yj, 1)), colour::srgbDecode(im.get(xi, yj, 2)));
        };
        return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) + fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
    }

  private:
    pipeline::master::TriMesh m_mesh;
    std::vector<std::array<glm::vec2, 3>> m_uv;
    std::vector<int> m_material;
    std::unique_ptr<pipeline::master::AabbTree> m_tree;
};

} // namespace vitrine::test::scantex
