#pragma once
// Generated test meshes (mm) for the UV atlas tests, and the decimated bundled bunny.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <cmath>
#include <map>
#include <utility>

#include "testsupport.h"

namespace vitrine::test {

using pipeline::master::TriMesh;

// Icosphere, 20 * 4^levels outward triangles; `bump` displaces radially by
// radius * bump * sin(3x/r) sin(2y/r) cos(4z/r) (a lumpy organic blob when bump > 0).
inline TriMesh uvSphere(double radius, int levels, double bump = 0) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    TriMesh m;
    m.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const std::uint32_t f[] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                               3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int i = 0; i < 60; i += 3) m.faces.push_back({f[i], f[i + 1], f[i + 2]});
    for (auto& p : m.positions) p = glm::normalize(p);
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto mp = [&](std::uint32_t a, std::uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
            return mid[key] = std::uint32_t(m.positions.size() - 1);
        };
        std::vector<std::array<std::uint32_t, 3>> g;
        for (auto [a, b, c] : m.faces) {
            const auto ab = mp(a, b), bc = mp(b, c), ca = mp(c, a);
            g.push_back({a, ab, ca}), g.push_back({b, bc, ab}), g.push_back({c, ca, bc}), g.push_back({ab, bc, ca});
        }
        m.faces = std::move(g);
    }
    for (auto& p : m.positions) p *= radius * (1 + bump * std::sin(3 * p.x) * std::sin(2 * p.y) * std::cos(4 * p.z));
    return m;
}

// Axis-aligned cube of side `side` centred at the origin, n x n quads (2 triangles each) per face,
// welded along its 12 sharp edges; outward faces.
inline TriMesh subdividedCube(double side, int n) {
    TriMesh m;
    std::map<std::array<long, 3>, std::uint32_t> index;
    auto vertex = [&](glm::dvec3 p) {
        const std::array<long, 3> k{std::lround(p.x * 1e6), std::lround(p.y * 1e6), std::lround(p.z * 1e6)};
        auto [it, fresh] = index.emplace(k, std::uint32_t(m.positions.size()));
        if (fresh) m.positions.push_back(p);
        return it->second;
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            glm::dvec3 nrm(0), u(0), v(0);
            nrm[axis] = sgn, u[(axis + 1) % 3] = 1, v[(axis + 2) % 3] = 1;
            if (sgn < 0) std::swap(u, v); // keep u x v = outward normal
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    auto P = [&](int a, int b) { return vertex(side / 2 * (nrm + u * (2.0 * a / n - 1) + v * (2.0 * b / n - 1))); };
                    const auto a = P(i, j), b = P(i + 1, j), c = P(i + 1, j + 1), d = P(i, j + 1);
                    m.faces.push_back({a, b, c}), m.faces.push_back({a, c, d});
                }
        }
    return m;
}

// Torus around +Z: major radius R, minor r, nu x nv quads; genus 1, closed.
inline TriMesh torus(double R, double r, int nu, int nv) {
    TriMesh m;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nv;
            m.positions.push_back({(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)});
        }
    auto id = [&](int i, int j) { return std::uint32_t(((j + nv) % nv) * nu + (i + nu) % nu); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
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
