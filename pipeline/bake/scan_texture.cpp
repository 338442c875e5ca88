// The diffuse colour of a textured scan (bake/scan_texture.h).
#include "vitrine/pipeline/bake/scan_texture.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <set>

namespace vitrine::pipeline::bake {
namespace {

// How far from a master point the scan is searched, as a fraction of the scan's bounding-box diagonal: the
// baker's default ray distance (BakeSettings::maxDistanceRel 2 %) and more, so that a master within its
// remesh bound always finds the scan, and the rim of a filled hole (up to a tenth of the diagonal around,
// RepairSettings::maxHoleFraction) mostly does.
constexpr double kSearchRel = 0.05;

} // namespace

ScanTexture::ScanTexture(asset::Scene scene, const master::Similarity& toMaster) : m_scene(std::move(scene)) {
    for (const asset::Material& m : m_scene.materials) {
        m_maps.push_back(master::BaseColourMap::of(m_scene, m));
        m_factors.push_back(master::baseColourFactor(m));
    }
    bool anyTint = false;
    for (const asset::Instance& inst : asset::flatten(m_scene)) {
        const int mi = m_scene.nodes[size_t(inst.node)].mesh;
        if (mi < 0) continue;
        for (const asset::Primitive& p : m_scene.meshes[size_t(mi)].primitives) anyTint |= !p.indices.empty() && p.colors.size() == p.positions.size();
    }
    // The same merge as master::meshFromScene: every instance's primitives in world coordinates, a mirrored
    // instance's faces reversed; then the master stage's similarity.
    for (const asset::Instance& inst : asset::flatten(m_scene)) {
        const int mi = m_scene.nodes[size_t(inst.node)].mesh;
        if (mi < 0) continue;
        const glm::dmat4 world(inst.world);
        const bool mirrored = glm::determinant(glm::dmat3(world)) < 0;
        for (const asset::Primitive& p : m_scene.meshes[size_t(mi)].primitives) {
            if (p.indices.empty()) continue;
            const bool hasMaterial = p.material >= 0 && size_t(p.material) < m_scene.materials.size();
            const master::BaseColourMap* map = hasMaterial && m_maps[size_t(p.material)] ? &*m_maps[size_t(p.material)] : nullptr;
            const std::vector<glm::vec2>& uvs = map && map->texCoord() == 1 ? p.uv1 : p.uv0;
            const bool textured = map && uvs.size() == p.positions.size();
            const bool tinted = p.colors.size() == p.positions.size();
            const auto base = std::uint32_t(m_mesh.positions.size());
            for (const glm::vec3& q : p.positions) m_mesh.positions.push_back(toMaster.apply(glm::dvec3(world * glm::dvec4(glm::dvec3(q), 1.0))));
            for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
                std::array<std::uint32_t, 3> corner{p.indices[t], p.indices[t + 1], p.indices[t + 2]};
                if (mirrored) std::swap(corner[1], corner[2]);
                const glm::dvec3 a = m_mesh.positions[base + corner[0]], b = m_mesh.positions[base + corner[1]], c = m_mesh.positions[base + corner[2]];
                // A face without area holds no surface point the closest-point search could return.
                if (!(glm::length(glm::cross(b - a, c - a)) > 0)) continue;
                m_mesh.faces.push_back({base + corner[0], base + corner[1], base + corner[2]});
                std::array<glm::vec2, 3> uv{};
                std::array<glm::vec4, 3> tint{glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f)};
                for (int k = 0; k < 3; ++k) {
                    if (textured) uv[size_t(k)] = uvs[corner[size_t(k)]];
                    if (tinted) tint[size_t(k)] = p.colors[corner[size_t(k)]];
                }
                m_uv.push_back(uv);
                if (anyTint) m_tint.push_back(tint);
                // A primitive whose material has no texture it can sample is coloured by its factor alone.
                m_material.push_back(textured ? p.material : hasMaterial ? -2 - p.material : -1);
                m_texturedFaces += textured;
            }
        }
    }
    m_searchMm = kSearchRel * master::bounds(m_mesh).diagonal();
    if (m_texturedFaces > 0) m_tree = std::make_unique<master::AabbTree>(m_mesh);
}

std::shared_ptr<const ScanTexture> ScanTexture::fromScene(asset::Scene scene, const master::Similarity& toMaster) {
    std::shared_ptr<ScanTexture> t(new ScanTexture(std::move(scene), toMaster));
    if (t->m_texturedFaces == 0) return nullptr;
    return t;
}

Result<std::shared_ptr<const ScanTexture>> ScanTexture::read(const std::filesystem::path& scan, const MeshReadOptions& read,
                                                             const master::Similarity& toMaster) {
    auto scene = readScene(scan, read);
    if (!scene) return scene.error();
    return fromScene(std::move(*scene), toMaster);
}

glm::vec3 ScanTexture::colourAt(const master::ClosestPoint& c) const {
    const std::int32_t code = m_material[c.face];
    // code >= 0: a textured material; <= -2: material (-2 - code) without a texture; -1: no material, which
    // is white here so that COLOR_0 is taken as it is (as primitiveColours does for a coloured PLY scan).
    glm::vec4 colour = code >= 0 ? m_factors[size_t(code)] : code <= -2 ? m_factors[size_t(-2 - code)] : glm::vec4(1.0f);
    const float w[3] = {float(c.bary.x), float(c.bary.y), float(c.bary.z)};
    if (!m_tint.empty()) {
        const auto& t = m_tint[c.face];
        colour *= w[0] * t[0] + w[1] * t[1] + w[2] * t[2];
    }
    if (code >= 0) {
        const auto& uv = m_uv[c.face];
        colour *= m_maps[size_t(code)]->sample(w[0] * uv[0] + w[1] * uv[1] + w[2] * uv[2]);
    }
    return glm::vec3(colour);
}

std::optional<glm::vec3> ScanTexture::colourNear(const glm::dvec3& p) const {
    const master::ClosestPoint c = m_tree->closest(p, m_searchMm * m_searchMm);
    if (!(c.distance2 <= m_searchMm * m_searchMm)) return std::nullopt;
    return colourAt(c);
}

std::optional<glm::vec3> ScanTexture::at(std::uint32_t, float, float, const glm::dvec3& p) const { return colourNear(p); }

void ScanTexture::colourVertices(master::TriMesh& mesh) const {
    // The dual cell of corner a in barycentric coordinates is the quad a, mid(ab), centroid, mid(ac); its
    // four sub-quads' centres are sampled, each standing for a quarter of the corner's third of the face.
    constexpr double kQuad[4][2] = {{0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
    struct CornerSum {
        glm::dvec3 colour{0.0};
        double weight = 0;
    };
    std::vector<std::array<CornerSum, 3>> sums(mesh.faces.size());
    tbb::parallel_for(std::size_t(0), mesh.faces.size(), [&](std::size_t f) {
        const auto& face = mesh.faces[f];
        const glm::dvec3 P[3] = {mesh.positions[face[0]], mesh.positions[face[1]], mesh.positions[face[2]]};
        const double area = 0.5 * glm::length(glm::cross(P[1] - P[0], P[2] - P[0]));
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 a = P[k], b = P[(k + 1) % 3], c = P[(k + 2) % 3];
            const glm::dvec3 ab = 0.5 * (a + b), ac = 0.5 * (a + c), g = (a + b + c) / 3.0;
            for (const auto& s : kQuad) {
                // Bilinear point of the quad a -> ab -> g -> ac.
                const glm::dvec3 q = (1 - s[0]) * (1 - s[1]) * a + s[0] * (1 - s[1]) * ab + s[0] * s[1] * g + (1 - s[0]) * s[1] * ac;
                if (const auto col = colourNear(q)) {
                    CornerSum& cs = sums[f][size_t(k)];
                    // Area-weighted, with a floor so that a vertex whose faces all lack area still averages.
                    const double w = area / 12.0 + 1e-30;
                    cs.colour += w * glm::dvec3(*col);
                    cs.weight += w;
                }
            }
        }
    });
    std::vector<glm::dvec3> colour(mesh.positions.size(), glm::dvec3(0.0));
    std::vector<double> weight(mesh.positions.size(), 0.0);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const CornerSum& cs = sums[f][size_t(k)];
            colour[mesh.faces[f][size_t(k)]] += cs.colour;
            weight[mesh.faces[f][size_t(k)]] += cs.weight;
        }
    if (!mesh.hasColors()) mesh.colors.assign(mesh.positions.size(), glm::vec4(glm::vec3(master::kScanAlbedo), 1.0f));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (weight[i] > 0) mesh.colors[i] = glm::vec4(glm::vec3(colour[i] / weight[i]), mesh.colors[i].a);
}

double ScanTexture::coverage(const master::TriMesh& mesh) const {
    const std::size_t n = mesh.positions.size(), stride = std::max<std::size_t>(1, n / 20000);
    std::size_t tried = 0, found = 0;
    for (std::size_t i = 0; i < n; i += stride, ++tried) found += m_tree->within(mesh.positions[i], m_searchMm * m_searchMm);
    return tried ? double(found) / double(tried) : 0.0;
}

std::string ScanTexture::describe() const {
    std::set<const ImageData*> images;
    std::string sizes;
    for (const auto& m : m_maps)
        if (m && images.insert(&m->image()).second)
            sizes += (sizes.empty() ? "" : ", ") + std::to_string(m->image().width) + "x" + std::to_string(m->image().height);
    char b[160];
    std::snprintf(b, sizeof b, ": %zu of %zu faces textured, %zu base colour image%s (", m_texturedFaces, m_mesh.faces.size(), images.size(),
                  images.size() == 1 ? "" : "s");
    return m_scene.sourcePath + b + sizes + ")";
}

} // namespace vitrine::pipeline::bake
