#pragma once
// Independent checks of an Atlas (uv_tests): orientation, coverage, overlap, padding, density, topology.
#include "vitrine/pipeline/uv/atlas.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <vector>

namespace vitrine::test {

using pipeline::uv::Atlas;

struct AtlasCheck {
    size_t outside = 0;       // uv components outside [0,1]
    size_t flipped = 0;       // faces with 3D area whose uv orientation is not the atlas's (glTF v down: negative signed area)
    size_t overlaps = 0;      // texels touched by two or more charts (conservative rasterisation at textureSize)
    int minGap = 1 << 30;     // fewest empty texels between two charts' touched texels (Chebyshev), capped at padding + 2
    double densitySpread = 0; // max over charts |texels-per-mm / mean - 1|
    size_t nonDiskCharts = 0; // charts of the split primitive with V - E + F != 1 or != 1 boundary loop
    size_t coveredTexels = 0;
};

inline double uvSignedArea(const glm::vec2& a, const glm::vec2& b, const glm::vec2& c) {
    return 0.5 * (double(b.x - a.x) * (c.y - a.y) - double(c.x - a.x) * (b.y - a.y));
}

// Does the closed triangle overlap the open unit square [x, x+1) x [y, y+1) by more than a sliver
// (separating axis test on the square's axes and the triangle's edge normals, tolerance 1e-4 texel)?
inline bool touches(const glm::dvec2 t[3], int x, int y) {
    const glm::dvec2 sq[4] = {{double(x), double(y)}, {x + 1.0, double(y)}, {x + 1.0, y + 1.0}, {double(x), y + 1.0}};
    auto separated = [&](glm::dvec2 axis) {
        double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
        for (int i = 0; i < 3; ++i) a0 = std::min(a0, glm::dot(axis, t[i])), a1 = std::max(a1, glm::dot(axis, t[i]));
        for (auto& p : sq) b0 = std::min(b0, glm::dot(axis, p)), b1 = std::max(b1, glm::dot(axis, p));
        const double tol = 1e-4 * glm::length(axis);
        return a1 <= b0 + tol || b1 <= a0 + tol;
    };
    if (separated({1, 0}) || separated({0, 1})) return false;
    for (int i = 0; i < 3; ++i) {
        const glm::dvec2 e = t[(i + 1) % 3] - t[i];
        if (glm::length(e) > 0 && separated({-e.y, e.x})) return false;
    }
    return true;
}

inline AtlasCheck checkAtlas(const pipeline::master::TriMesh& mesh, const Atlas& atlas) {
    AtlasCheck r;
    const auto& prim = atlas.primitive;
    const int size = atlas.report.textureSize, pad = atlas.report.paddingPx;
    for (const auto& q : prim.uv0) r.outside += (q.x < 0 || q.x > 1) + (q.y < 0 || q.y > 1);
    const size_t nt = prim.indices.size() / 3;
    const size_t charts = atlas.report.charts;
    std::vector<double> uvArea(charts, 0), area3d(charts, 0);
    std::vector<int> label(size_t(size) * size, -1);
    for (size_t t = 0; t < nt; ++t) {
        const std::uint32_t i0 = prim.indices[3 * t], i1 = prim.indices[3 * t + 1], i2 = prim.indices[3 * t + 2];
        const auto& f = mesh.faces[t];
        const double a3 = 0.5 * glm::length(glm::cross(mesh.positions[f[1]] - mesh.positions[f[0]], mesh.positions[f[2]] - mesh.positions[f[0]]));
        const double au = uvSignedArea(prim.uv0[i0], prim.uv0[i1], prim.uv0[i2]);
        if (a3 > 0 && !(au < 0)) ++r.flipped;
        const std::uint32_t c = atlas.chartOfFace[t];
        uvArea[c] += std::abs(au), area3d[c] += a3;
        const glm::dvec2 tri[3] = {glm::dvec2(prim.uv0[i0]) * double(size), glm::dvec2(prim.uv0[i1]) * double(size), glm::dvec2(prim.uv0[i2]) * double(size)};
        const int x0 = std::max(0, int(std::floor(std::min({tri[0].x, tri[1].x, tri[2].x})))), x1 = std::min(size - 1, int(std::floor(std::max({tri[0].x, tri[1].x, tri[2].x}))));
        const int y0 = std::max(0, int(std::floor(std::min({tri[0].y, tri[1].y, tri[2].y})))), y1 = std::min(size - 1, int(std::floor(std::max({tri[0].y, tri[1].y, tri[2].y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                if (!touches(tri, x, y)) continue;
                int& l = label[size_t(y) * size + x];
                if (l == -1) l = int(c);
                else if (l != int(c) && l != -2) ++r.overlaps, l = -2;
            }
    }
    const int reach = pad + 1;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const int l = label[size_t(y) * size + x];
            if (l == -1) continue;
            ++r.coveredTexels;
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= size || yy >= size) continue;
                    const int m = label[size_t(yy) * size + xx];
                    if (m >= 0 && m != l) r.minGap = std::min(r.minGap, std::max(std::abs(dx), std::abs(dy)) - 1);
                }
        }
    r.minGap = std::min(r.minGap, pad + 2);
    double mean = 0;
    std::vector<double> density(charts, 0);
    for (size_t c = 0; c < charts; ++c) density[c] = area3d[c] > 0 ? std::sqrt(uvArea[c] / area3d[c]) * size : 0, mean += density[c] * area3d[c];
    double total = 0;
    for (double a : area3d) total += a;
    mean /= total;
    for (size_t c = 0; c < charts; ++c)
        if (area3d[c] > 0) r.densitySpread = std::max(r.densitySpread, std::abs(density[c] / mean - 1));
    // Topology of each chart in the split primitive (its own connected piece), on the input's vertices: a
    // vertex split inside a chart at a crease (harden.cpp) keeps its uv and does not cut the chart.
    std::vector<std::set<std::uint32_t>> verts(charts);
    std::vector<std::map<std::pair<std::uint32_t, std::uint32_t>, int>> edges(charts);
    std::vector<size_t> faces(charts, 0);
    for (size_t t = 0; t < nt; ++t) {
        const std::uint32_t c = atlas.chartOfFace[t];
        ++faces[c];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = atlas.sourceVertex[prim.indices[3 * t + k]], b = atlas.sourceVertex[prim.indices[3 * t + (k + 1) % 3]];
            verts[c].insert(a), ++edges[c][std::minmax(a, b)];
        }
    }
    for (size_t c = 0; c < charts; ++c) {
        const long long chi = (long long)verts[c].size() - (long long)edges[c].size() + (long long)faces[c];
        std::map<std::uint32_t, std::uint32_t> parent;
        std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
        for (auto& [e, n] : edges[c])
            if (n == 1) {
                if (!parent.count(e.first)) parent[e.first] = e.first;
                if (!parent.count(e.second)) parent[e.second] = e.second;
                parent[find(e.first)] = find(e.second);
            }
        std::set<std::uint32_t> loops;
        for (auto& [v, p] : parent) loops.insert(find(v));
        if (chi != 1 || loops.size() != 1) ++r.nonDiskCharts;
    }
    return r;
}

} // namespace vitrine::test
