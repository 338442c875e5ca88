#include "vitrine/pipeline/master/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

namespace vitrine::pipeline::master {

Result<TriMesh> meshFromScene(const asset::Scene& scene) {
    TriMesh m;
    std::vector<std::vector<glm::vec4>> colours; // per primitive visited, in order
    bool anyColour = false;
    for (const asset::Instance& inst : asset::flatten(scene)) {
        const int mi = scene.nodes[inst.node].mesh;
        if (mi < 0) continue;
        for (const asset::Primitive& p : scene.meshes[mi].primitives) {
            if (p.indices.empty()) continue;
            colours.push_back(primitiveColours(scene, p));
            anyColour |= !colours.back().empty();
        }
    }
    size_t prim = 0;
    for (const asset::Instance& inst : asset::flatten(scene)) {
        const int mi = scene.nodes[inst.node].mesh;
        if (mi < 0) continue;
        const glm::dmat4 world(inst.world);
        for (const asset::Primitive& p : scene.meshes[mi].primitives) {
            if (p.indices.empty()) continue;
            const auto base = std::uint32_t(m.positions.size());
            for (const auto& q : p.positions) m.positions.push_back(glm::dvec3(world * glm::dvec4(glm::dvec3(q), 1.0)));
            if (anyColour) {
                const auto& c = colours[prim];
                if (!c.empty()) {
                    m.colors.insert(m.colors.end(), c.begin(), c.end());
                } else {
                    const asset::Material* mat = p.material >= 0 && size_t(p.material) < scene.materials.size() ? &scene.materials[size_t(p.material)] : nullptr;
                    const glm::vec4 f = !mat ? glm::vec4(glm::vec3(kScanAlbedo), 1.0f)
                                             : mat->workflow == asset::Workflow::SpecularGlossiness ? mat->diffuseFactor : mat->baseColorFactor;
                    m.colors.insert(m.colors.end(), p.positions.size(), f);
                }
            }
            ++prim;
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

asset::Primitive toPrimitive(const TriMesh& mesh, double creaseAngleDeg) {
    asset::Primitive p;
    p.positions.reserve(mesh.positions.size());
    for (const auto& q : mesh.positions) p.positions.push_back(glm::vec3(q));
    for (const auto& f : mesh.faces) p.indices.insert(p.indices.end(), f.begin(), f.end());
    if (mesh.hasColors()) p.colors = mesh.colors;
    if (!(creaseAngleDeg > 0)) {
        p.normals = asset::computeVertexNormals(p.positions, p.indices);
        return p;
    }
    // "Auto smooth" (as in Blender and 3ds Max smoothing by angle): each corner averages the area-weighted
    // normals of the faces around its vertex that lie within the crease angle of its own face, and corners
    // of a vertex that end up with different normals become separate vertices.
    const size_t nv = mesh.positions.size(), nf = mesh.faces.size();
    std::vector<glm::dvec3> faceN(nf); // area-weighted (|cross| = 2 area)
    std::vector<std::vector<std::uint32_t>> facesOf(nv);
    for (size_t f = 0; f < nf; ++f) {
        const auto& t = mesh.faces[f];
        faceN[f] = glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
        for (std::uint32_t v : t) facesOf[v].push_back(std::uint32_t(f));
    }
    const double cosCrease = std::cos(glm::radians(creaseAngleDeg));
    auto unit = [](const glm::dvec3& v) { const double l = glm::length(v); return l > 0 ? v / l : glm::dvec3(0, 0, 1); };
    std::vector<glm::vec3> normals(nv, glm::vec3(0.0f));
    std::vector<std::vector<std::pair<glm::vec3, std::uint32_t>>> copies(nv); // per vertex: distinct normals -> vertex index
    std::vector<glm::vec3> extraPos;
    std::vector<glm::vec4> extraCol;
    std::vector<glm::vec3> extraN;
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.faces[f][k];
            const glm::dvec3 own = unit(faceN[f]);
            glm::dvec3 sum(0.0);
            for (std::uint32_t g : facesOf[v])
                if (glm::dot(unit(faceN[g]), own) >= cosCrease) sum += faceN[g];
            const glm::vec3 n = glm::vec3(unit(sum));
            std::uint32_t index = v;
            auto& list = copies[v];
            bool found = false;
            for (const auto& [cn, ci] : list)
                if (glm::dot(cn, n) > 0.99999f) index = ci, found = true;
            if (!found) {
                if (list.empty()) {
                    normals[v] = n;
                } else {
                    index = std::uint32_t(nv + extraPos.size());
                    extraPos.push_back(p.positions[v]);
                    extraN.push_back(n);
                    if (!p.colors.empty()) extraCol.push_back(p.colors[v]);
                }
                list.push_back({n, index});
            }
            p.indices[3 * f + size_t(k)] = index;
        }
    p.positions.insert(p.positions.end(), extraPos.begin(), extraPos.end());
    normals.insert(normals.end(), extraN.begin(), extraN.end());
    if (!p.colors.empty()) p.colors.insert(p.colors.end(), extraCol.begin(), extraCol.end());
    p.normals = std::move(normals);
    return p;
}

size_t weldExactDuplicates(TriMesh& mesh) {
    struct Hash {
        size_t operator()(const glm::dvec3& p) const {
            const std::hash<double> h;
            return h(p.x) ^ (h(p.y) * 0x9e3779b97f4a7c15ull) ^ (h(p.z) * 0xc2b2ae3d27d4eb4full);
        }
    };
    std::unordered_map<glm::dvec3, std::uint32_t, Hash> first;
    std::vector<std::uint32_t> remap(mesh.positions.size());
    size_t merged = 0;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        auto [it, inserted] = first.emplace(mesh.positions[i], std::uint32_t(i));
        remap[i] = it->second;
        merged += inserted ? 0 : 1;
    }
    for (auto& f : mesh.faces)
        for (auto& v : f) v = remap[v];
    if (merged) {
        std::erase_if(mesh.faces, [](const auto& f) { return f[0] == f[1] || f[1] == f[2] || f[0] == f[2]; });
        compactVertices(mesh);
    }
    return merged;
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

TriMesh subdivideMidpoints(const TriMesh& m) {
    TriMesh out;
    out.positions = m.positions;
    out.colors = m.colors;
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    mid.reserve(m.faces.size() * 2);
    auto mp = [&](std::uint32_t a, std::uint32_t b) {
        const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        auto [it, fresh] = mid.try_emplace(key, std::uint32_t(out.positions.size()));
        if (fresh) {
            out.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
            if (m.hasColors()) out.colors.push_back(0.5f * (m.colors[a] + m.colors[b]));
        }
        return it->second;
    };
    out.faces.reserve(m.faces.size() * 4);
    for (auto [a, b, c] : m.faces) {
        const auto ab = mp(a, b), bc = mp(b, c), ca = mp(c, a);
        out.faces.push_back({a, ab, ca}), out.faces.push_back({b, bc, ab}), out.faces.push_back({c, ca, bc}), out.faces.push_back({ab, bc, ca});
    }
    return out;
}

} // namespace vitrine::pipeline::master
