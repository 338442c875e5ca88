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

// Cubes, tori and icospheres come from tests/support/meshes.h (through derive_fixtures.h).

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
