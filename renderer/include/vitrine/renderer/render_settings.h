#pragma once
// What `vitrine render` (and the viewer, which shares the render path) is asked to draw.
#include <glm/glm.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vitrine::render {

enum class ToneMapping { Calibrated, Neutral, Aces };
enum class OutputFormat { Png8, Png16, Exr };

struct CameraSpec {
    enum class Kind { Default, Gltf, Orbit } kind = Kind::Default; // Default: the file's camera 0, else orbit 0,15
    int gltfIndex = 0;
    float azimuthDeg = 0.0f;   // orbit: 0 looks from +Z towards -Z; positive moves the camera towards +X
    float elevationDeg = 15.0f; // orbit: positive looks down from above
    std::optional<float> distanceMm; // orbit: absent frames the model automatically
    float yfovDeg = 35.0f;     // orbit: vertical field of view
    std::optional<glm::vec3> targetMm; // orbit: the point orbited (mm); absent: the bounds centre
};

struct DirectionalLightSpec {
    glm::vec3 direction{0.0f, 0.0f, -1.0f}; // the direction the light travels, world space
    float lux = 3.14159265f;
    glm::vec3 color{1.0f};                  // linear
};

struct EnvironmentSpec {
    enum class Kind { Default, None, Uniform, Map, Studio } kind = Kind::Default; // Studio: built-in neutral studio
    glm::vec3 radiance{1.0f};          // Uniform
    std::filesystem::path file;        // Map: equirectangular .hdr or .exr
    float intensity = 1.0f;
    float rotationDeg = 0.0f;          // about +Y
};

// A physical camera's exposure (Lagarde & de Rousiers 2014, "Moving Frostbite to PBR" §5.1):
// EV100 = log2(N^2 / t) - log2(S / 100), and the saturation-based sensor response maps luminance L (cd/m²,
// which is the renderer's radiance unit) to 1.2 * 2^EV100 at full scale: value = L / (1.2 * 2^EV100).
struct PhysicalCamera {
    float aperture = 16.0f;        // f-number N
    float shutterSeconds = 0.01f;  // t
    float iso = 100.0f;            // S
    float ev100() const;
};

struct RenderSettings {
    int width = 1280;
    int height = 960;
    CameraSpec camera;
    std::vector<DirectionalLightSpec> lights; // in addition to the file's KHR_lights_punctual
    EnvironmentSpec environment;
    ToneMapping toneMapping = ToneMapping::Calibrated;
    float exposureStops = 0.0f;               // output = 2^stops * radiance (compensation with a camera)
    std::optional<PhysicalCamera> physicalCamera; // when set: output = 2^stops * L / (1.2 * 2^EV100)
    OutputFormat format = OutputFormat::Png8;
    bool msaa = true;                         // 4x multisampling where the device has it
    bool subsurface = true;                   // screen-space subsurface scattering of translucent materials
                                              // (diffuse transmission or volume thickness; shaders/subsurface.glsl)
    // Fixed when the scene is uploaded (SceneRenderer::create), not per frame:
    float maxAnisotropy = 16.0f;              // texture filtering; <= 1 turns anisotropy off (trilinear only);
                                              // clamped to the device limit, unused without samplerAnisotropy
    bool parallax = true;                     // parallax occlusion mapping of materials with a height map
};

// The lighting used when neither the file nor the settings bring any light and no environment was
// asked for, so that an unlit scan still renders recognisably: a key light of pi lux from the upper
// left of the camera and a dim uniform environment (radiance 0.25).
inline constexpr float kDefaultKeyLux = 3.14159265f;
inline constexpr float kDefaultAmbient = 0.25f;
// Base colour of geometry without a material (a scan read from STL or PLY): a matte plaster grey
// (dielectric, roughness 0.6).
inline constexpr float kDefaultAlbedo = 0.6f;

inline constexpr int kMaxRenderSide = 16384;

// The factor between scene radiance and the output value (before tone mapping).
float exposureScale(const RenderSettings& settings);

} // namespace vitrine::render
