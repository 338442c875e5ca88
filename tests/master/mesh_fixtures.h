#pragma once
// Generated test meshes (mm): spheres, subdivided cubes, and ways to damage them.
#include "vitrine/asset.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include "meshes.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <map>
#include <utility>

namespace vitrine::test {

// Icosphere of the given radius, subdivided `levels` times (20 * 4^levels triangles), outward faces.
inline asset::Primitive icosphere(float radius, int levels, glm::vec3 centre = glm::vec3(0)) {
    const pipeline::master::TriMesh m = icosphereMesh(radius, levels);
    asset::Primitive p;
    for (const auto& q : m.positions) p.positions.push_back(centre + glm::vec3(q));
    for (const auto& f : m.faces) p.indices.insert(p.indices.end(), f.begin(), f.end());
    return p;
}

// Axis-aligned cube [-h, h]^3 with each face split into n x n quads (2 n^2 triangles), outward faces.
inline asset::Primitive gridCube(float h, int n) {
    asset::Primitive p;
    std::map<std::tuple<int, int, int>, std::uint32_t> ids;
    auto vid = [&](int i, int j, int k) {
        auto key = std::make_tuple(i, j, k);
        auto it = ids.find(key);
        if (it != ids.end()) return it->second;
        p.positions.push_back(glm::vec3(-h + 2 * h * i / n, -h + 2 * h * j / n, -h + 2 * h * k / n));
        return ids[key] = std::uint32_t(p.positions.size() - 1);
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            for (int a = 0; a < n; ++a)
                for (int b = 0; b < n; ++b) {
                    auto corner = [&](int da, int db) {
                        int c[3];
                        c[axis] = side * n;
                        c[(axis + 1) % 3] = a + da;
                        c[(axis + 2) % 3] = b + db;
                        return vid(c[0], c[1], c[2]);
                    };
                    std::uint32_t q[4] = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
                    if (side == 0) std::swap(q[1], q[3]);
                    p.indices.insert(p.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
                }
    return p;
}

// A primitive as the master stage's working mesh, optionally moved by `offset` (mm).
inline pipeline::master::TriMesh fromPrimitive(const asset::Primitive& p, glm::dvec3 offset = glm::dvec3(0)) {
    pipeline::master::TriMesh m;
    for (auto& q : p.positions) m.positions.push_back(glm::dvec3(q) + offset);
    for (size_t i = 0; i < p.indices.size(); i += 3) m.faces.push_back({p.indices[i], p.indices[i + 1], p.indices[i + 2]});
    return m;
}

} // namespace vitrine::test
