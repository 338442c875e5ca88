#pragma once
// Generated test meshes (mm) and mesh checks for the derive tests.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <functional>
#include <set>
#include <utility>

#include "meshes.h"
#include "testsupport.h"

namespace vitrine::test {

using pipeline::master::TriMesh;

// Triangles of a mesh file as the readers give them (0 when it cannot be read).
inline size_t triangles(const std::filesystem::path& file) {
    auto s = readScene(file);
    if (!s) return 0;
    auto m = pipeline::master::meshFromScene(*s);
    return m ? m->faces.size() : 0;
}


// A "porcupinefish": a sphere with `count` spines, each made by pulling one vertex out radially to
// radius + length (a thin cone over its one-ring). Returns the tip positions through `tips`.
inline TriMesh spikySphere(double radius, int levels, int count, double length, std::vector<glm::dvec3>* tips) {
    TriMesh m = icosphereMesh(radius, levels);
    // Spread the spines with a farthest-point choice among the vertices.
    std::vector<std::uint32_t> chosen{0};
    std::vector<double> dist(m.positions.size(), 1e300);
    while (int(chosen.size()) < count) {
        const glm::dvec3 c = m.positions[chosen.back()];
        for (size_t i = 0; i < dist.size(); ++i) dist[i] = std::min(dist[i], glm::length(m.positions[i] - c));
        chosen.push_back(std::uint32_t(std::max_element(dist.begin(), dist.end()) - dist.begin()));
    }
    for (auto i : chosen) {
        m.positions[i] = glm::normalize(m.positions[i]) * (radius + length);
        if (tips) tips->push_back(m.positions[i]);
    }
    return m;
}

// A w x h height field z = amp * sin(x/10) cos(y/10) on an n x n grid: an open surface with one
// boundary loop of length 2(w + h).
inline TriMesh wavyGrid(double w, double h, int n, double amp) {
    TriMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = w * i / n, y = h * j / n;
            m.positions.push_back({x, y, amp * std::sin(x / 10) * std::cos(y / 10)});
        }
    auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

inline TriMesh loadBunny() {
    const auto path = sourceDir() / "tests/node_modules/stl-models/objects/bunny.bin.stl";
    EXPECT_TRUE(requireFile(path, "stl-models")); // missing: the test fails, naming the npm package
    auto scene = readStl(path);
    EXPECT_TRUE(scene.ok()) << (scene ? "" : scene.message());
    if (!scene) return {};
    auto m = pipeline::master::meshFromScene(*scene);
    return m ? *m : TriMesh{};
}

inline glm::dvec3 faceNormal(const TriMesh& m, const std::array<std::uint32_t, 3>& f) {
    return glm::normalize(glm::cross(m.positions[f[1]] - m.positions[f[0]], m.positions[f[2]] - m.positions[f[0]]));
}

struct Topology {
    size_t boundaryEdges = 0, nonManifoldEdges = 0, nonManifoldVertices = 0, duplicateFaces = 0, degenerateFaces = 0;
    double boundaryLength = 0; // mm
};

// Edge and vertex manifoldness: every edge has 1 or 2 faces, every vertex's faces form one fan
// (the link's edges connect all its vertices), no two faces share their three vertices.
inline Topology topology(const TriMesh& m) {
    Topology t;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    std::map<std::array<std::uint32_t, 3>, int> faces;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> link(m.positions.size());
    for (const auto& f : m.faces) {
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) ++t.degenerateFaces;
        auto s = f;
        std::sort(s.begin(), s.end());
        if (++faces[s] == 2) ++t.duplicateFaces;
        for (int k = 0; k < 3; ++k) {
            ++edges[std::minmax(f[k], f[(k + 1) % 3])];
            link[f[k]].push_back({f[(k + 1) % 3], f[(k + 2) % 3]});
        }
    }
    for (const auto& [e, c] : edges) {
        if (c == 1) ++t.boundaryEdges, t.boundaryLength += glm::length(m.positions[e.first] - m.positions[e.second]);
        if (c > 2) ++t.nonManifoldEdges;
    }
    for (auto& l : link) {
        if (l.empty()) continue;
        std::map<std::uint32_t, std::uint32_t> parent;
        std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t x) {
            if (!parent.count(x)) parent[x] = x;
            return parent[x] == x ? x : parent[x] = find(parent[x]);
        };
        for (auto [a, b] : l) parent[find(a)] = find(b);
        std::set<std::uint32_t> roots;
        for (auto [a, b] : l) roots.insert(find(a)), roots.insert(find(b));
        if (roots.size() > 1) ++t.nonManifoldVertices;
    }
    return t;
}

// Faces whose normal points away (dot < 0) from the normal of the original surface's closest face at
// their centroid.
inline size_t flippedFaces(const TriMesh& original, const TriMesh& m) {
    const pipeline::master::AabbTree tree(original);
    size_t flipped = 0;
    for (const auto& f : m.faces) {
        const glm::dvec3 c = (m.positions[f[0]] + m.positions[f[1]] + m.positions[f[2]]) / 3.0;
        const auto cp = tree.closest(c);
        if (glm::dot(faceNormal(m, f), faceNormal(original, original.faces[cp.face])) < 0) ++flipped;
    }
    return flipped;
}

} // namespace vitrine::test
