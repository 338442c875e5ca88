#pragma once
// Generated meshes (mm) and quad-mesh measurements for the quad remeshing tests. The sphere, the
// topology checks and the bunny loader come from tests/derive/derive_fixtures.h.
#include "derive_fixtures.h"
#include "vitrine/pipeline/derive/deviation.h"
#include "vitrine/pipeline/quad/quad_remesh.h"

#include <cmath>
#include <map>
#include <set>

namespace vitrine::test {

using pipeline::quad::kNoVertex;
using pipeline::quad::QuadMesh;

// An axis-aligned cube of side `side` centred at the origin, each face an n x n grid of split squares,
// outward, welded along the edges: a closed 2-manifold with 12 sharp edges.
inline TriMesh gridCube(double side, int n) {
    TriMesh m;
    std::map<std::array<long, 3>, std::uint32_t> index;
    auto vid = [&](glm::dvec3 p) {
        const std::array<long, 3> key{std::lround(p.x * 1e6), std::lround(p.y * 1e6), std::lround(p.z * 1e6)};
        auto [it, fresh] = index.try_emplace(key, std::uint32_t(m.positions.size()));
        if (fresh) m.positions.push_back(p);
        return it->second;
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            glm::dvec3 nrm(0.0), u(0.0), v(0.0);
            nrm[axis] = sign;
            u[(axis + 1) % 3] = 1, v[(axis + 2) % 3] = 1;
            if (sign < 0) std::swap(u, v); // keep u x v = outward normal
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    auto at = [&](int a, int b) { return vid(0.5 * side * (nrm + u * (2.0 * a / n - 1) + v * (2.0 * b / n - 1))); };
                    const auto a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
                    m.faces.push_back({a, b, c}), m.faces.push_back({a, c, d});
                }
        }
    return m;
}

// A torus (major radius R, minor r) about +Z, nu x nv grid, outward.
inline TriMesh torus(double R, double r, int nu, int nv) {
    TriMesh m;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
            m.positions.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
        }
    auto id = [&](int i, int j) { return std::uint32_t((j % nv) * nu + (i % nu)); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

// An open cylinder (tube) of radius r and length len along +Z, nu x nv grid, outward; the grid is
// turned by `twist` radians per unit length so that its edges are NOT along the principal directions.
inline TriMesh twistedTube(double r, double len, int nu, int nv, double twist) {
    TriMesh m;
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double z = len * j / nv, a = 2 * M_PI * i / nu + twist * z;
            m.positions.push_back({r * std::cos(a), r * std::sin(a), z});
        }
    auto id = [&](int i, int j) { return std::uint32_t(j * nu + (i % nu)); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

inline int sides(const std::array<std::uint32_t, 4>& f) { return f[3] == kNoVertex ? 3 : 4; }

// Unique polygon edges (not the triangulation's diagonals).
inline std::set<std::pair<std::uint32_t, std::uint32_t>> polygonEdges(const QuadMesh& q) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> e;
    for (const auto& f : q.faces)
        for (int k = 0; k < sides(f); ++k) e.insert(std::minmax(f[k], f[(k + 1) % sides(f)]));
    return e;
}

// Coefficient of variation (sigma / mean) of the polygon edge lengths.
inline double edgeLengthCv(const QuadMesh& q, double* mean = nullptr) {
    double s = 0, s2 = 0;
    const auto edges = polygonEdges(q);
    for (auto [a, b] : edges) {
        const double l = glm::length(q.positions[a] - q.positions[b]);
        s += l, s2 += l * l;
    }
    const double n = double(edges.size()), mu = s / n;
    if (mean) *mean = mu;
    return std::sqrt(std::max(0.0, s2 / n - mu * mu)) / mu;
}

// Euler characteristic V - E + F of the polygon mesh (2 for a sphere, 0 for a torus).
inline long euler(const QuadMesh& q) { return long(q.positions.size()) - long(polygonEdges(q).size()) + long(q.faces.size()); }

} // namespace vitrine::test
