#include "vitrine/asset.h"

#include <cmath>
#include <functional>

namespace vitrine::asset {

glm::mat3 TextureTransform::matrix() const {
    // KHR_texture_transform: translation * rotation * scale, with the rotation as the extension's
    // reference implementation writes it (counter-clockwise in UV space with V down).
    const float c = std::cos(rotation), s = std::sin(rotation);
    glm::mat3 t(1.0f), r(1.0f), sc(1.0f);
    t[2] = glm::vec3(offset, 1.0f);
    r[0] = glm::vec3(c, -s, 0.0f);
    r[1] = glm::vec3(s, c, 0.0f);
    sc[0][0] = scale.x;
    sc[1][1] = scale.y;
    return t * r * sc;
}

std::vector<Instance> flatten(const Scene& scene) {
    std::vector<Instance> out;
    std::vector<char> visiting(scene.nodes.size(), 0);
    std::function<void(int, const glm::mat4&)> visit = [&](int n, const glm::mat4& parent) {
        if (n < 0 || size_t(n) >= scene.nodes.size() || visiting[n]) return; // readers reject cycles already
        visiting[n] = 1;
        const glm::mat4 world = parent * scene.nodes[n].local;
        out.push_back({n, world});
        for (int c : scene.nodes[n].children) visit(c, world);
        visiting[n] = 0;
    };
    for (int r : scene.roots) visit(r, glm::mat4(1.0f));
    return out;
}

Bounds worldBounds(const Scene& scene) {
    Bounds b;
    for (const Instance& inst : flatten(scene)) {
        const int m = scene.nodes[inst.node].mesh;
        if (m < 0) continue;
        for (const Primitive& p : scene.meshes[m].primitives)
            for (const glm::vec3& v : p.positions) b.extend(glm::vec3(inst.world * glm::vec4(v, 1.0f)));
    }
    return b;
}

std::vector<glm::vec3> computeVertexNormals(const std::vector<glm::vec3>& positions,
                                            const std::vector<std::uint32_t>& indices) {
    std::vector<glm::vec3> n(positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const glm::vec3 &a = positions[indices[t]], &b = positions[indices[t + 1]], &c = positions[indices[t + 2]];
        const glm::vec3 fn = glm::cross(b - a, c - a); // length = 2 * area: area weighting for free
        for (int k = 0; k < 3; ++k) n[indices[t + k]] += fn;
    }
    for (auto& v : n) {
        const float l = glm::length(v);
        v = l > 0.0f ? v / l : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    return n;
}

Scene sceneFromPrimitive(Primitive primitive, std::string name, std::string sourcePath) {
    Scene s;
    s.sourcePath = std::move(sourcePath);
    Mesh m;
    m.name = name;
    m.primitives.push_back(std::move(primitive));
    s.meshes.push_back(std::move(m));
    Node node;
    node.name = std::move(name);
    node.mesh = 0;
    s.nodes.push_back(node);
    s.roots.push_back(0);
    return s;
}

} // namespace vitrine::asset
