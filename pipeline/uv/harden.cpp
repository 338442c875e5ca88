// Hardening (atlas.h, step 5): one output vertex per (input vertex, chart), so vertices are split
// exactly along chart borders; each gets the angle-weighted mean (Thürmer & Wüthrich 1998, "Computing
// vertex normals from polygonal meshes") of the normals of its faces in that chart only. Inside a chart
// a vertex is shared, so its normal is the same on both sides of every interior edge; across a border
// the two copies differ, which lets the baker's tangent-space normal map correct the shading there.
#include "uv_detail.h"

#include <cmath>

namespace vitrine::pipeline::uv::detail {

void buildPrimitive(const TriMesh& mesh, const std::vector<Chart>& charts, Atlas& atlas) {
    auto& prim = atlas.primitive;
    const bool colors = mesh.hasColors();
    std::vector<std::uint32_t> base(charts.size() + 1, 0);
    for (size_t c = 0; c < charts.size(); ++c) base[c + 1] = base[c] + std::uint32_t(charts[c].vertices.size());
    const size_t nv = base.back();
    prim = {};
    prim.positions.resize(nv), prim.normals.resize(nv), prim.uv0.resize(nv);
    if (colors) prim.colors.resize(nv);
    atlas.sourceVertex.resize(nv);
    atlas.chartOfFace.assign(mesh.faces.size(), 0);
    prim.indices.assign(mesh.faces.size() * 3, 0);
    std::vector<glm::dvec3> nsum(nv, glm::dvec3(0));
    for (size_t c = 0; c < charts.size(); ++c) {
        const Chart& ch = charts[c];
        for (size_t i = 0; i < ch.vertices.size(); ++i) {
            const std::uint32_t o = base[c] + std::uint32_t(i), v = ch.vertices[i];
            atlas.sourceVertex[o] = v;
            prim.positions[o] = glm::vec3(mesh.positions[v]);
            prim.uv0[o] = glm::vec2(ch.uv[i]);
            if (colors) prim.colors[o] = mesh.colors[v];
        }
        for (size_t t = 0; t < ch.faces.size(); ++t) {
            const std::uint32_t f = ch.faces[t];
            atlas.chartOfFace[f] = std::uint32_t(c);
            const auto& L = ch.local[t];
            const glm::dvec3 p[3] = {mesh.positions[ch.vertices[L[0]]], mesh.positions[ch.vertices[L[1]]], mesh.positions[ch.vertices[L[2]]]};
            const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
            const double len = glm::length(n);
            for (int k = 0; k < 3; ++k) {
                prim.indices[f * 3 + k] = base[c] + L[k];
                if (!(len > 0)) continue;
                const glm::dvec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
                const double angle = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
                nsum[base[c] + L[k]] += n / len * angle;
            }
        }
    }
    for (size_t o = 0; o < nv; ++o) {
        const double len = glm::length(nsum[o]);
        prim.normals[o] = len > 0 ? glm::vec3(nsum[o] / len) : glm::vec3(0, 0, 1);
    }
}

} // namespace vitrine::pipeline::uv::detail
