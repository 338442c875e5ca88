// CPU ray picking (see pick.h).
#include "vitrine/renderer/pick.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrine::render {

ScenePicker::ScenePicker(const asset::Scene& scene) {
    for (const asset::Instance& inst : asset::flatten(scene)) {
        const int m = scene.nodes[size_t(inst.node)].mesh;
        if (m < 0) continue;
        for (const asset::Primitive& p : scene.meshes[size_t(m)].primitives) {
            for (uint32_t idx : p.indices) {
                const glm::vec3 w = glm::vec3(inst.world * glm::vec4(p.positions[idx], 1.0f));
                m_vertices.push_back(w);
                m_bounds.extend(w);
            }
        }
    }
}

std::optional<glm::vec3> ScenePicker::pick(const glm::vec3& origin, const glm::vec3& dirIn) const {
    const float len = glm::length(dirIn);
    if (!(len > 0.0f) || !std::isfinite(len) || m_bounds.empty()) return std::nullopt;
    const glm::vec3 dir = dirIn / len;
    // Slab test against the bounds first (Kay & Kajiya 1986).
    float t0 = 0.0f, t1 = std::numeric_limits<float>::max();
    for (int a = 0; a < 3; ++a) {
        const float inv = 1.0f / dir[a];
        float ta = (m_bounds.min[a] - origin[a]) * inv, tb = (m_bounds.max[a] - origin[a]) * inv;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (!(t0 <= t1)) return std::nullopt;
    }
    float best = std::numeric_limits<float>::max();
    for (size_t i = 0; i + 2 < m_vertices.size(); i += 3) {
        const glm::vec3 e1 = m_vertices[i + 1] - m_vertices[i], e2 = m_vertices[i + 2] - m_vertices[i];
        const glm::vec3 p = glm::cross(dir, e2);
        const float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;
        const float inv = 1.0f / det;
        const glm::vec3 s = origin - m_vertices[i];
        const float u = glm::dot(s, p) * inv;
        if (u < 0.0f || u > 1.0f) continue;
        const glm::vec3 q = glm::cross(s, e1);
        const float v = glm::dot(dir, q) * inv;
        if (v < 0.0f || u + v > 1.0f) continue;
        const float t = glm::dot(e2, q) * inv;
        if (t > 0.0f && t < best) best = t;
    }
    if (best == std::numeric_limits<float>::max()) return std::nullopt;
    return origin + best * dir;
}

} // namespace vitrine::render
