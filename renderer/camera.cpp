#include "vitrine/renderer/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace vitrine::render {
namespace {

// Vulkan clip space has y pointing down and depth in [0,1] (GLM_FORCE_DEPTH_ZERO_TO_ONE is set).
glm::mat4 flipY(glm::mat4 p) {
    p[1][1] *= -1.0f;
    return p;
}

} // namespace

float PhysicalCamera::ev100() const {
    return std::log2(aperture * aperture / shutterSeconds) - std::log2(iso / 100.0f);
}

float exposureScale(const RenderSettings& s) {
    const float comp = std::exp2(s.exposureStops);
    return s.physicalCamera ? comp / (1.2f * std::exp2(s.physicalCamera->ev100())) : comp;
}

SceneFraming framingOf(const asset::Scene& scene) {
    SceneFraming f;
    f.sourcePath = scene.sourcePath;
    f.bounds = asset::worldBounds(scene);
    f.cameras = scene.cameras;
    f.cameraWorld.resize(scene.cameras.size());
    for (const auto& inst : asset::flatten(scene)) {
        const int c = scene.nodes[size_t(inst.node)].camera;
        if (c >= 0 && !f.cameraWorld[size_t(c)]) f.cameraWorld[size_t(c)] = inst.world;
    }
    return f;
}

Result<CameraState> resolveCamera(const SceneFraming& scene, const CameraSpec& spec, float aspect) {
    CameraState cam;
    CameraSpec s = spec;
    if (s.kind == CameraSpec::Kind::Default) s.kind = scene.cameras.empty() ? CameraSpec::Kind::Orbit : CameraSpec::Kind::Gltf;

    if (s.kind == CameraSpec::Kind::Gltf) {
        if (s.gltfIndex < 0 || size_t(s.gltfIndex) >= scene.cameras.size())
            return makeError(scene.sourcePath + ": has " + std::to_string(scene.cameras.size()) + " camera(s); there is no camera " +
                             std::to_string(s.gltfIndex));
        if (!scene.cameraWorld[size_t(s.gltfIndex)])
            return makeError(scene.sourcePath + ": camera " + std::to_string(s.gltfIndex) + " is not attached to any node of the scene");
        glm::mat4 world = *scene.cameraWorld[size_t(s.gltfIndex)];
        world[3] = glm::vec4(glm::vec3(world[3]) * kMmToMetres, 1.0f);
        // Cameras look along their local -Z with +Y up; remove any scale from the node transform.
        glm::vec3 pos = glm::vec3(world[3]);
        glm::vec3 fwd = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
        glm::vec3 up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
        cam.view = glm::lookAt(pos, pos + fwd, up);
        cam.position = pos;
        cam.forward = fwd;
        const asset::Camera& c = scene.cameras[size_t(s.gltfIndex)];
        const float znear = c.znear * kMmToMetres;
        if (c.type == asset::Camera::Type::Orthographic) {
            cam.orthographic = true;
            // ymag is kept; xmag follows the image aspect so that pixels stay square.
            const float ymag = c.ymag * kMmToMetres, xmag = ymag * aspect;
            cam.projection = flipY(glm::orthoRH_ZO(-xmag, xmag, -ymag, ymag, znear, c.zfar.value_or(1e6f) * kMmToMetres));
        } else {
            if (c.zfar) {
                cam.projection = flipY(glm::perspectiveRH_ZO(c.yfov, aspect, znear, *c.zfar * kMmToMetres));
            } else { // glTF 2.0 §3.10.3 infinite projection, with Vulkan's [0,1] depth and y down
                glm::mat4 p(0.0f);
                const float f = 1.0f / std::tan(c.yfov / 2.0f);
                p[0][0] = f / aspect;
                p[1][1] = -f;
                p[2][2] = -1.0f;
                p[2][3] = -1.0f;
                p[3][2] = -znear;
                cam.projection = p;
            }
        }
        return cam;
    }

    const asset::Bounds& b = scene.bounds;
    if (b.empty()) return makeError(scene.sourcePath + ": the scene has no geometry to frame");
    const glm::vec3 centre = (s.targetMm ? *s.targetMm : b.center()) * kMmToMetres;
    const float radius = std::max(0.5f * b.diagonal() * kMmToMetres, 1e-6f);
    const float yfov = glm::radians(s.yfovDeg);
    const float xfov = 2.0f * std::atan(std::tan(yfov / 2.0f) * aspect);
    // Framing: the bounding sphere fits the narrower field of view, with 5 % margin.
    const float dist = s.distanceMm ? *s.distanceMm * kMmToMetres : 1.05f * radius / std::sin(0.5f * std::min(yfov, xfov));
    const float az = glm::radians(s.azimuthDeg), el = glm::radians(s.elevationDeg);
    const glm::vec3 dir(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    cam.position = centre + dir * dist;
    cam.forward = -dir;
    const glm::vec3 up = std::abs(dir.y) > 0.999f ? glm::vec3(0, 0, -std::copysign(1.0f, dir.y)) : glm::vec3(0, 1, 0);
    cam.view = glm::lookAt(cam.position, centre, up);
    const float znear = std::max(dist - 2.0f * radius, dist * 1e-3f);
    const float zfar = dist + 2.0f * radius;
    cam.projection = flipY(glm::perspectiveRH_ZO(yfov, aspect, znear, zfar));
    return cam;
}

} // namespace vitrine::render
