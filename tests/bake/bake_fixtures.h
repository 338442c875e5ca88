#pragma once
// Test scenes for the baker with analytic answers:
//   master  = a height field z = h(x, y) = A sin(2 pi x / lambda) sin(2 pi y / lambda) over [0, L]^2 (mm),
//             finely tessellated, optionally with a linear vertex-colour gradient;
//   derived = the same square as a coarse flat grid z = 0 (a coarse sampling of h at multiples of lambda/2
//             is exactly flat), normals +Z, uv0 mapping the square into [pad, 1 - pad]^2 with +y up the
//             image.
// So the baked height at (x, y) must be h(x, y) and the baked normal the analytic normal of h.
#include "vitrine/asset.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <cmath>
#include <numbers>

namespace vitrine::test::bake {

struct Bumps {
    double L = 100, A = 1, lambda = 25;
    double h(double x, double y) const {
        const double k = 2 * std::numbers::pi / lambda;
        return A * std::sin(k * x) * std::sin(k * y);
    }
    glm::dvec3 normal(double x, double y) const {
        const double k = 2 * std::numbers::pi / lambda;
        const double hx = A * k * std::cos(k * x) * std::sin(k * y),
                     hy = A * k * std::sin(k * x) * std::cos(k * y);
        return glm::normalize(glm::dvec3(-hx, -hy, 1));
    }
    // Linear colour gradient of the master (when asked for).
    static glm::dvec3 colour(double x, double y, double L) {
        return {0.1 + 0.8 * x / L, 0.5, 0.1 + 0.8 * y / L};
    }
};

inline pipeline::master::TriMesh bumpyPlane(const Bumps& b, int n, bool colours) {
    pipeline::master::TriMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = b.L * i / n, y = b.L * j / n;
            m.positions.push_back({x, y, b.h(x, y)});
            if (colours) m.colors.push_back(glm::vec4(glm::vec3(Bumps::colour(x, y, b.L)), 1.0f));
        }
    auto id = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

struct PlaneUv {
    double L = 100, pad = 0.05;
    glm::vec2 uv(double x, double y) const {
        return {float(pad + (1 - 2 * pad) * x / L), float(pad + (1 - 2 * pad) * (1 - y / L))};
    }
    glm::dvec2 xy(double u, double v) const {
        return {(u - pad) / (1 - 2 * pad) * L, (1 - (v - pad) / (1 - 2 * pad)) * L};
    }
    // Position of texel (X, Y)'s centre on a size x size map.
    glm::dvec2 texelXy(int X, int Y, int size) const { return xy((X + 0.5) / size, (Y + 0.5) / size); }
};

inline asset::Primitive flatPlane(const PlaneUv& p, int n) {
    asset::Primitive d;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = p.L * i / n, y = p.L * j / n;
            d.positions.push_back({float(x), float(y), 0.0f});
            d.normals.push_back({0, 0, 1});
            d.uv0.push_back(p.uv(x, y));
        }
    auto id = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            for (auto v :
                 {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1)})
                d.indices.push_back(v);
        }
    return d;
}

} // namespace vitrine::test::bake
