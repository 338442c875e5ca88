// Hardening (atlas.h, step 5): one output vertex per (input vertex, chart, smoothing group), so vertices
// are split exactly along chart borders and, inside a chart, along creases. Each corner's normal is the
// angle-weighted mean (Thürmer & Wüthrich 1998, "Computing vertex normals from polygonal meshes") of the
// normals of the faces around its vertex in the same chart whose normal lies within creaseAngleDeg of its
// own face ("smoothing by angle", as the plain levels are shaded: master::toPrimitive); corners of a vertex
// that end up with different normals become separate vertices with the same uv.
// Why split inside a chart: small charts merge into a neighbour (minChartAreaFraction), so a chart can hold
// a sharp crease, such as a gear tooth's edge. Smoothing across it would shade the textured level rounder
// than the same level without maps, and the normal map (a few texels across the crease) could not take it
// back: the gear wheel of tests/process lost 1.3 dB against its own plain level that way.
#include "uv_detail.h"

#include <array>
#include <cmath>

namespace vitrine::pipeline::uv::detail {

void buildPrimitive(const TriMesh& mesh, const std::vector<Chart>& charts, double creaseAngleDeg, Atlas& atlas) {
    auto& prim = atlas.primitive;
    const bool colors = mesh.hasColors();
    const double cosCrease = std::cos(creaseAngleDeg * M_PI / 180.0);
    prim = {};
    atlas.sourceVertex.clear();
    atlas.chartOfFace.assign(mesh.faces.size(), 0);
    prim.indices.assign(mesh.faces.size() * 3, 0);
    for (size_t c = 0; c < charts.size(); ++c) {
        const Chart& ch = charts[c];
        const size_t nt = ch.faces.size();
        // Unit face normals, each corner's interior angle (the Thürmer-Wüthrich weight), and per local
        // vertex the chart's corners at it (triangle, corner).
        std::vector<glm::dvec3> faceN(nt, glm::dvec3(0));
        std::vector<std::array<double, 3>> angle(nt);
        std::vector<std::vector<std::pair<std::uint32_t, int>>> around(ch.vertices.size());
        for (size_t t = 0; t < nt; ++t) {
            const auto& L = ch.local[t];
            const glm::dvec3 p[3] = {mesh.positions[ch.vertices[L[0]]], mesh.positions[ch.vertices[L[1]]], mesh.positions[ch.vertices[L[2]]]};
            const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
            const double len = glm::length(n);
            if (len > 0) faceN[t] = n / len;
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
                angle[t][size_t(k)] = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
                around[L[k]].push_back({std::uint32_t(t), k});
            }
        }
        // Per local vertex, its output copies: (normal, output index).
        std::vector<std::vector<std::pair<glm::vec3, std::uint32_t>>> copies(ch.vertices.size());
        for (size_t t = 0; t < nt; ++t) {
            const std::uint32_t f = ch.faces[t];
            atlas.chartOfFace[f] = std::uint32_t(c);
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = ch.local[t][k];
                glm::dvec3 sum(0.0);
                for (const auto& [g, kg] : around[v])
                    if (glm::dot(faceN[g], faceN[t]) >= cosCrease) sum += faceN[g] * angle[g][size_t(kg)];
                const double len = glm::length(sum);
                const glm::vec3 n = len > 0 ? glm::vec3(sum / len) : glm::vec3(0, 0, 1);
                std::uint32_t index = 0;
                bool found = false;
                for (const auto& [cn, ci] : copies[v])
                    if (glm::dot(cn, n) > 0.99999f) { index = ci, found = true; break; }
                if (!found) {
                    index = std::uint32_t(prim.positions.size());
                    copies[v].push_back({n, index});
                    const std::uint32_t src = ch.vertices[v];
                    atlas.sourceVertex.push_back(src);
                    prim.positions.push_back(glm::vec3(mesh.positions[src]));
                    prim.normals.push_back(n);
                    prim.uv0.push_back(glm::vec2(ch.uv[v]));
                    if (colors) prim.colors.push_back(mesh.colors[src]);
                }
                prim.indices[size_t(f) * 3 + k] = index;
            }
        }
    }
}

} // namespace vitrine::pipeline::uv::detail
