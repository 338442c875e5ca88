#include "scenes.h"

#include <cmath>
#include <numbers>

namespace vitrine::test {

asset::Primitive uvSphere(float r, glm::vec3 c, int rings, int segments) {
    asset::Primitive p;
    const float pi = std::numbers::pi_v<float>;
    for (int i = 0; i <= rings; ++i) {
        const float theta = pi * float(i) / float(rings);
        for (int j = 0; j <= segments; ++j) {
            const float phi = 2.0f * pi * float(j) / float(segments);
            const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
            p.positions.push_back(c + r * n);
            p.normals.push_back(n);
            p.uv0.emplace_back(float(j) / float(segments), float(i) / float(rings));
        }
    }
    const int row = segments + 1;
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const uint32_t a = uint32_t(i * row + j), b = a + 1, d = a + uint32_t(row), e = d + 1;
            p.indices.insert(p.indices.end(), {a, d, b, b, d, e});
        }
    return p;
}

asset::Primitive quad(float s, glm::vec3 c) {
    asset::Primitive p;
    const float h = 0.5f * s;
    p.positions = {c + glm::vec3(-h, -h, 0), c + glm::vec3(h, -h, 0), c + glm::vec3(h, h, 0), c + glm::vec3(-h, h, 0)};
    p.normals.assign(4, glm::vec3(0, 0, 1));
    p.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    p.indices = {0, 1, 2, 0, 2, 3};
    return p;
}

int addObject(asset::Scene& scene, asset::Primitive prim, const asset::Material& material) {
    scene.materials.push_back(material);
    prim.material = int(scene.materials.size()) - 1;
    asset::Mesh mesh;
    mesh.primitives.push_back(std::move(prim));
    scene.meshes.push_back(std::move(mesh));
    asset::Node node;
    node.mesh = int(scene.meshes.size()) - 1;
    scene.nodes.push_back(node);
    scene.roots.push_back(int(scene.nodes.size()) - 1);
    return prim.material;
}

asset::Material lambertian(glm::vec3 albedo) {
    asset::Material m;
    m.baseColorFactor = glm::vec4(albedo, 1.0f);
    m.metallicFactor = 0.0f;
    m.roughnessFactor = 1.0f;
    m.specularFactor = 0.0f;
    return m;
}

asset::Material pbr(glm::vec3 baseColor, float metallic, float roughness) {
    asset::Material m;
    m.baseColorFactor = glm::vec4(baseColor, 1.0f);
    m.metallicFactor = metallic;
    m.roughnessFactor = roughness;
    return m;
}

void addOrthoCamera(asset::Scene& scene, float ymag) {
    asset::Camera cam;
    cam.type = asset::Camera::Type::Orthographic;
    cam.xmag = cam.ymag = ymag;
    cam.znear = 1.0f;
    cam.zfar = 5000.0f;
    scene.cameras.push_back(cam);
    asset::Node node;
    node.camera = int(scene.cameras.size()) - 1;
    node.local[3] = glm::vec4(0, 0, 1000.0f, 1.0f);
    scene.nodes.push_back(node);
    scene.roots.push_back(int(scene.nodes.size()) - 1);
}

} // namespace vitrine::test
