#include "vitrine/tangents.h"

#include <cmath>

namespace vitrine {

std::vector<glm::vec4> computeTangents(const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n,
                                       const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& idx) {
    std::vector<glm::vec3> tan(p.size(), glm::vec3(0.0f)), bit(p.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const uint32_t a = idx[t], b = idx[t + 1], c = idx[t + 2];
        const glm::vec3 e1 = p[b] - p[a], e2 = p[c] - p[a];
        const glm::vec2 d1 = uv[b] - uv[a], d2 = uv[c] - uv[a];
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-20f) continue;
        const float r = 1.0f / det;
        const glm::vec3 sdir = (e1 * d2.y - e2 * d1.y) * r, tdir = (e2 * d1.x - e1 * d2.x) * r;
        for (uint32_t v : {a, b, c}) tan[v] += sdir, bit[v] += tdir;
    }
    std::vector<glm::vec4> out(p.size());
    for (size_t v = 0; v < p.size(); ++v) {
        const glm::vec3 N = n[v];
        glm::vec3 T = tan[v] - N * glm::dot(N, tan[v]);
        if (glm::dot(T, T) < 1e-20f) { // no UV gradient: any perpendicular direction
            const glm::vec3 helper = std::abs(N.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
            T = glm::cross(helper, N);
        }
        T = glm::normalize(T);
        // glTF's V axis points down the image; the bitangent of the frame is cross(N, T) * w.
        const float w = glm::dot(glm::cross(N, T), bit[v]) < 0.0f ? -1.0f : 1.0f;
        out[v] = glm::vec4(T, w);
    }
    return out;
}

} // namespace vitrine
