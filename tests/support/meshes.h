#pragma once
// Generated test meshes (mm), shared by the geometry test binaries (header-only; the including binary
// links vitrine_pipeline for TriMesh). Outward-facing triangles everywhere.
#include "vitrine/pipeline/master/tri_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace vitrine::test {

// Icosphere of `radius`: the icosahedron subdivided `levels` times at edge midpoints pushed onto the
// sphere, 20 * 4^levels triangles.
inline pipeline::master::TriMesh icosphereMesh(double radius, int levels) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    pipeline::master::TriMesh m;
    m.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const std::uint32_t f[] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                               3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int i = 0; i < 60; i += 3) m.faces.push_back({f[i], f[i + 1], f[i + 2]});
    for (auto& p : m.positions) p = glm::normalize(p);
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto middle = [&](std::uint32_t a, std::uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
            return mid[key] = std::uint32_t(m.positions.size() - 1);
        };
        std::vector<std::array<std::uint32_t, 3>> g;
        for (auto [a, b, c] : m.faces) {
            const auto ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            g.push_back({a, ab, ca}), g.push_back({b, bc, ab}), g.push_back({c, ca, bc}), g.push_back({ab, bc, ca});
        }
        m.faces = std::move(g);
    }
    for (auto& p : m.positions) p *= radius;
    return m;
}

// Axis-aligned cube of side `side` centred at the origin, n x n quads (2 triangles each) per face, welded
// along its 12 sharp edges.
inline pipeline::master::TriMesh subdividedCube(double side, int n) {
    pipeline::master::TriMesh m;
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
inline pipeline::master::TriMesh torus(double R, double r, int nu, int nv) {
    pipeline::master::TriMesh m;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double a = 2 * std::numbers::pi * i / nu, b = 2 * std::numbers::pi * j / nv;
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

} // namespace vitrine::test
