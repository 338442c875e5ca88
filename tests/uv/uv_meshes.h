#pragma once
// Generated test meshes (mm) for the UV atlas tests, and the decimated bundled bunny.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <cmath>
#include <map>
#include <utility>

#include "meshes.h"
#include "testsupport.h"

namespace vitrine::test {

using pipeline::master::TriMesh;

// Icosphere, 20 * 4^levels outward triangles; `bump` displaces radially by
// radius * bump * sin(3x/r) sin(2y/r) cos(4z/r) (a lumpy organic blob when bump > 0).
inline TriMesh uvSphere(double radius, int levels, double bump = 0) {
    TriMesh m = icosphereMesh(1.0, levels);
    for (auto& p : m.positions) p *= radius * (1 + bump * std::sin(3 * p.x) * std::sin(2 * p.y) * std::cos(4 * p.z));
    return m;
}


// A w x w plane (z = 0) on an n x n grid with the faces whose centroid lies within `hole` of the
// centre removed: an annulus-like open surface with two boundary loops.
inline TriMesh planeWithHole(double w, int n, double hole) {
    TriMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.positions.push_back({w * i / n - w / 2, w * j / n - w / 2, 0});
    auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            for (auto f : {std::array<std::uint32_t, 3>{id(i, j), id(i + 1, j), id(i + 1, j + 1)},
                           std::array<std::uint32_t, 3>{id(i, j), id(i + 1, j + 1), id(i, j + 1)}}) {
                const glm::dvec3 c = (m.positions[f[0]] + m.positions[f[1]] + m.positions[f[2]]) / 3.0;
                if (glm::length(c) > hole) m.faces.push_back(f);
            }
    pipeline::master::compactVertices(m);
    return m;
}

// The bundled scan (assets/bunny/bunny.stl, metres -> mm, 69,451 triangles) decimated to `triangles`.
inline TriMesh decimatedBunny(size_t triangles, size_t* masterTriangles = nullptr) {
    MeshReadOptions opt;
    opt.unitToMm = 1000.0;
    auto scene = readStl(sourceDir() / "assets/bunny/bunny.stl", opt);
    if (!scene) return {};
    auto m = pipeline::master::meshFromScene(*scene);
    if (!m) return {};
    if (masterTriangles) *masterTriangles = m->faces.size();
    pipeline::derive::DecimateSettings s;
    s.targetTriangles = triangles;
    auto d = pipeline::derive::decimate(*m, s);
    return d ? *d : TriMesh{};
}

} // namespace vitrine::test
