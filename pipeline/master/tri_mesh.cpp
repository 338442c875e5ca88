#include "vitrine/pipeline/master/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace vitrine::pipeline::master {

Result<TriMesh> meshFromScene(const asset::Scene& scene) {
    TriMesh m;
    bool allColours = true;
    size_t prims = 0;
    for (const asset::Instance& inst : asset::flatten(scene)) {
        const int mi = scene.nodes[inst.node].mesh;
        if (mi < 0) continue;
        for (const asset::Primitive& p : scene.meshes[mi].primitives) {
            if (p.indices.empty()) continue;
            ++prims;
            allColours &= p.colors.size() == p.positions.size();
        }
    }
    for (const asset::Instance& inst : asset::flatten(scene)) {
        const int mi = scene.nodes[inst.node].mesh;
        if (mi < 0) continue;
        const glm::dmat4 world(inst.world);
        for (const asset::Primitive& p : scene.meshes[mi].primitives) {
            if (p.indices.empty()) continue;
            const auto base = std::uint32_t(m.positions.size());
            for (const auto& q : p.positions) m.positions.push_back(glm::dvec3(world * glm::dvec4(glm::dvec3(q), 1.0)));
            if (allColours) m.colors.insert(m.colors.end(), p.colors.begin(), p.colors.end());
            for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
                std::array<std::uint32_t, 3> f{p.indices[t] + base, p.indices[t + 1] + base, p.indices[t + 2] + base};
                if (glm::determinant(glm::dmat3(world)) < 0) std::swap(f[1], f[2]); // mirrored instance
                m.faces.push_back(f);
            }
        }
    }
    if (m.faces.empty()) return makeError(scene.sourcePath + ": no triangle mesh in the scene");
    for (const auto& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError(scene.sourcePath + ": NaN or infinite vertex position");
    if (!allColours) m.colors.clear();
    (void)prims;
    return m;
}

asset::Material scanMaterial(const std::string& name, bool hasColours) {
    asset::Material m;
    m.name = name;
    m.metallicFactor = 0.0f;
    m.roughnessFactor = kScanRoughness;
    if (!hasColours) m.baseColorFactor = glm::vec4(glm::vec3(kScanAlbedo), 1.0f);
    return m;
}

asset::Primitive toPrimitive(const TriMesh& mesh) {
    asset::Primitive p;
    p.positions.reserve(mesh.positions.size());
    for (const auto& q : mesh.positions) p.positions.push_back(glm::vec3(q));
    for (const auto& f : mesh.faces) p.indices.insert(p.indices.end(), f.begin(), f.end());
    p.normals = asset::computeVertexNormals(p.positions, p.indices);
    if (mesh.hasColors()) p.colors = mesh.colors;
    return p;
}

Box bounds(const TriMesh& mesh) {
    Box b;
    for (const auto& p : mesh.positions) b.extend(p);
    return b;
}

double meanEdgeLength(const TriMesh& mesh) {
    double sum = 0;
    size_t n = 0;
    // Each interior edge appears twice (once per face); counting every half-edge gives the same
    // mean up to boundary edges, without a hash set over millions of edges.
    for (const auto& f : mesh.faces)
        for (int k = 0; k < 3; ++k) {
            sum += glm::length(mesh.positions[f[k]] - mesh.positions[f[(k + 1) % 3]]);
            ++n;
        }
    return n ? sum / double(n) : 0.0;
}

double surfaceArea(const TriMesh& mesh) {
    double a = 0;
    for (const auto& f : mesh.faces)
        a += 0.5 * glm::length(glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]));
    return a;
}

double signedVolume(const TriMesh& mesh) {
    double v = 0;
    for (const auto& f : mesh.faces)
        v += glm::dot(mesh.positions[f[0]], glm::cross(mesh.positions[f[1]], mesh.positions[f[2]])) / 6.0;
    return v;
}

void compactVertices(TriMesh& mesh) {
    std::vector<std::uint32_t> remap(mesh.positions.size(), ~0u);
    std::uint32_t n = 0;
    for (auto& f : mesh.faces)
        for (auto& i : f) {
            if (remap[i] == ~0u) remap[i] = n++;
        }
    std::vector<glm::dvec3> pos(n);
    std::vector<glm::vec4> col(mesh.hasColors() ? n : 0);
    for (size_t i = 0; i < remap.size(); ++i)
        if (remap[i] != ~0u) {
            pos[remap[i]] = mesh.positions[i];
            if (!col.empty()) col[remap[i]] = mesh.colors[i];
        }
    for (auto& f : mesh.faces)
        for (auto& i : f) i = remap[i];
    mesh.positions = std::move(pos);
    mesh.colors = std::move(col);
}

} // namespace vitrine::pipeline::master
