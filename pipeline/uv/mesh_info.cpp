// Face geometry and edge adjacency for the UV atlas stage (uv_detail.h).
#include "uv_detail.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace vitrine::pipeline::uv::detail {

MeshInfo buildMeshInfo(const TriMesh& mesh) {
    MeshInfo info;
    info.mesh = &mesh;
    const size_t nf = mesh.faces.size();
    info.normal.resize(nf), info.area.resize(nf), info.centroid.resize(nf);
    info.neighbour.assign(nf, {-1, -1, -1});
    info.dihedral.assign(nf, {0.f, 0.f, 0.f});
    for (size_t f = 0; f < nf; ++f) {
        const auto& t = mesh.faces[f];
        const glm::dvec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
        const glm::dvec3 n = glm::cross(b - a, c - a);
        const double len = glm::length(n);
        info.area[f] = 0.5 * len;
        info.normal[f] = len > 0 ? n / len : glm::dvec3(0);
        info.centroid[f] = (a + b + c) / 3.0;
        info.totalArea += info.area[f];
    }
    // Directed half-edges keyed by (from, to). An undirected edge with exactly one half-edge in each
    // direction joins two consistently oriented faces; anything else is a border.
    std::unordered_map<std::uint64_t, std::int64_t> half; // value: f * 3 + k, or -1 when used twice
    half.reserve(nf * 3);
    auto key = [](std::uint32_t u, std::uint32_t v) { return (std::uint64_t(u) << 32) | v; };
    std::unordered_map<std::uint64_t, int> undirected;
    undirected.reserve(nf * 2);
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = mesh.faces[f][k], v = mesh.faces[f][(k + 1) % 3];
            auto [it, fresh] = half.emplace(key(u, v), std::int64_t(f * 3 + k));
            if (!fresh) it->second = -1;
            ++undirected[key(std::min(u, v), std::max(u, v))];
        }
    for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = mesh.faces[f][k], v = mesh.faces[f][(k + 1) % 3];
            if (undirected[key(std::min(u, v), std::max(u, v))] != 2) continue;
            auto it = half.find(key(v, u));
            if (it == half.end() || it->second < 0 || half[key(u, v)] < 0) continue;
            const int g = int(it->second / 3);
            info.neighbour[f][k] = g;
            const double d = std::clamp(glm::dot(info.normal[f], info.normal[g]), -1.0, 1.0);
            info.dihedral[f][k] = float(std::acos(d) * 180.0 / M_PI);
        }
    return info;
}

Chart makeChart(const MeshInfo& info, std::vector<std::uint32_t> faces) {
    Chart c;
    c.faces = std::move(faces);
    std::unordered_map<std::uint32_t, std::uint32_t> local;
    local.reserve(c.faces.size() * 2);
    for (auto f : c.faces) {
        std::array<std::uint32_t, 3> l{};
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = info.mesh->faces[f][k];
            auto [it, fresh] = local.emplace(v, std::uint32_t(c.vertices.size()));
            if (fresh) c.vertices.push_back(v);
            l[k] = it->second;
        }
        c.local.push_back(l);
        c.area3d += info.area[f];
    }
    c.uv.assign(c.vertices.size(), glm::dvec2(0));
    return c;
}

} // namespace vitrine::pipeline::uv::detail
