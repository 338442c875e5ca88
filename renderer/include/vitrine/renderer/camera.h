#pragma once
// Camera placement for a render: a glTF camera, or an orbit around the model's bounds.
#include "vitrine/asset.h"
#include "vitrine/renderer/render_settings.h"
#include "vitrine/result.h"

namespace vitrine::render {

struct CameraState {
    glm::mat4 view{1.0f};       // world (m) -> eye
    glm::mat4 projection{1.0f}; // eye -> Vulkan clip (depth 0..1, y down)
    glm::vec3 position{0.0f};   // m
    glm::vec3 forward{0.0f, 0.0f, -1.0f};
    bool orthographic = false;
};

// World space in the renderer is the asset's millimetre space scaled to metres (lights in candela fall
// off with the distance in metres).
inline constexpr float kMmToMetres = 0.001f;

// What camera placement needs from a scene, computed once (the bounds walk every vertex).
struct SceneFraming {
    std::string sourcePath;
    asset::Bounds bounds;                          // mm
    std::vector<asset::Camera> cameras;
    std::vector<std::optional<glm::mat4>> cameraWorld; // first node using each camera (mm); none if unused
};
SceneFraming framingOf(const asset::Scene& scene);

// Errors: a glTF camera index the scene does not have, or an empty scene to frame.
Result<CameraState> resolveCamera(const SceneFraming& scene, const CameraSpec& spec, float aspect);

} // namespace vitrine::render
