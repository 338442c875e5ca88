#pragma once
// Vitrine's asset model (docs/architecture.md, "The asset model"): what every reader fills and every pipeline
// stage and the renderer consume. Readers validate on the way in; nothing downstream re-checks indices.
//
// Units: lengths in MILLIMETRES (positions, translations, camera clip planes, light ranges); the glTF
// reader converts from metres exactly once on the way in and the glTF writer converts back on the way
// out. Light intensities are photometric: lux for directional lights, candela for point and spot lights
// (KHR_lights_punctual). Colours are scene-linear Rec.709 unless a field says sRGB.
#include "vitrine/image.h"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <limits>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vitrine::asset {

inline constexpr double kMetresToMm = 1000.0;

// KHR_texture_transform: uv' = T * R * S * uv (offset, rotation in radians, scale).
struct TextureTransform {
    glm::vec2 offset{0.0f};
    float rotation = 0.0f;
    glm::vec2 scale{1.0f};
    std::optional<int> texCoord; // overrides TextureRef::texCoord when present
    bool isIdentity() const { return offset == glm::vec2(0) && rotation == 0 && scale == glm::vec2(1) && !texCoord; }
    glm::mat3 matrix() const;    // column-major 3x3 for homogeneous 2D UVs
};

enum class Filter { Nearest, Linear };
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct Sampler {
    Filter magFilter = Filter::Linear;
    Filter minFilter = Filter::Linear;
    bool mipmaps = true;             // minification uses mip levels (trilinear when Linear)
    Wrap wrapS = Wrap::Repeat;
    Wrap wrapT = Wrap::Repeat;
};

struct Texture {
    int image = -1;   // index into Scene::images
    int sampler = -1; // index into Scene::samplers; -1: the default sampler above
};

struct TextureRef {
    int texture = -1; // index into Scene::textures; -1: none
    int texCoord = 0; // which UV set
    float scale = 1.0f; // normalTexture.scale or occlusionTexture.strength
    TextureTransform transform;
    bool valid() const { return texture >= 0; }
};

enum class Workflow { MetallicRoughness, SpecularGlossiness };
enum class AlphaMode { Opaque, Mask, Blend };

struct Material {
    std::string name;
    Workflow workflow = Workflow::MetallicRoughness;

    // glTF 2.0 core, pbrMetallicRoughness.
    glm::vec4 baseColorFactor{1.0f};  // linear
    TextureRef baseColorTexture;      // sRGB-encoded
    float metallicFactor = 1.0f;
    float roughnessFactor = 1.0f;     // perceptual roughness r; alpha = r^2
    TextureRef metallicRoughnessTexture; // B = metal, G = roughness (linear)
    TextureRef normalTexture;            // tangent space, +Y up, linear
    TextureRef occlusionTexture;         // R channel
    TextureRef emissiveTexture;          // sRGB
    glm::vec3 emissiveFactor{0.0f};
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    bool doubleSided = false;
    bool unlit = false; // KHR_materials_unlit

    // KHR_materials_specular: scales the dielectric F0 (0.04 * specularColor) and F90.
    float specularFactor = 1.0f;
    TextureRef specularTexture;          // A channel
    glm::vec3 specularColorFactor{1.0f};
    TextureRef specularColorTexture;     // sRGB

    // KHR_materials_ior (defaults to 1.5, which gives F0 = 0.04).
    float ior = 1.5f;

    // KHR_materials_pbrSpecularGlossiness (used when workflow == SpecularGlossiness).
    // Roughness = 1 - glossiness (see vitrine/material_math.h).
    glm::vec4 diffuseFactor{1.0f};
    TextureRef diffuseTexture;           // sRGB
    glm::vec3 specularFactorSG{1.0f};
    float glossinessFactor = 1.0f;
    TextureRef specularGlossinessTexture; // RGB specular (sRGB), A glossiness (linear)

    // Height map (Vitrine's VITRINE_materials_height extension, docs/gltf-extensions.md): a signed
    // displacement in mm along the surface normal, height = heightOffsetMm + heightScaleMm * R (R linear
    // in [0,1], 16-bit in the pipeline's output). Drives parallax occlusion mapping in the renderer.
    TextureRef heightTexture;
    float heightScaleMm = 0.0f;
    float heightOffsetMm = 0.0f;

    // KHR_materials_diffuse_transmission: the fraction of diffuse light transmitted through the surface
    // (Carrara marble), tinted by diffuseTransmissionColorFactor (linear).
    float diffuseTransmissionFactor = 0.0f;
    TextureRef diffuseTransmissionTexture;          // A channel
    glm::vec3 diffuseTransmissionColorFactor{1.0f};
    TextureRef diffuseTransmissionColorTexture;     // sRGB
    // KHR_materials_volume: thickness in mm (converted from the file's metres), Beer-Lambert attenuation.
    float thicknessFactor = 0.0f;
    TextureRef thicknessTexture;                    // G channel
    float attenuationDistanceMm = std::numeric_limits<float>::infinity();
    glm::vec3 attenuationColor{1.0f};
};

// One draw: triangles only (readers triangulate or reject other modes).
struct Primitive {
    std::vector<glm::vec3> positions; // mm
    std::vector<glm::vec3> normals;   // unit; empty: the consumer computes them
    std::vector<glm::vec4> tangents;  // xyz unit, w = handedness (+1/-1); empty: computed (MikkTSpace)
    std::vector<glm::vec2> uv0, uv1;  // glTF convention: (0,0) is the top-left of the image
    std::vector<glm::vec4> colors;    // linear RGBA vertex colours
    std::vector<std::uint32_t> indices; // 3 per triangle, each < positions.size()
    int material = -1;                // index into Scene::materials; -1: the default material
    size_t triangleCount() const { return indices.size() / 3; }
};

struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
};

struct Camera {
    std::string name;
    enum class Type { Perspective, Orthographic } type = Type::Perspective;
    float yfov = 0.6f;          // radians (perspective)
    std::optional<float> aspectRatio;
    float xmag = 1.0f, ymag = 1.0f; // half extents in mm (orthographic)
    float znear = 10.0f;        // mm
    std::optional<float> zfar;  // mm; absent: infinite (perspective only)
};

// KHR_lights_punctual. The light shines along the node's local -Z axis.
struct Light {
    std::string name;
    enum class Type { Directional, Point, Spot } type = Type::Directional;
    glm::vec3 color{1.0f};        // linear
    float intensity = 1.0f;       // lux (directional) or candela (point, spot)
    std::optional<float> range;   // mm
    float innerConeAngle = 0.0f;  // radians
    float outerConeAngle = 0.7853982f;
};

struct Node {
    std::string name;
    glm::mat4 local{1.0f};  // translation in mm
    int mesh = -1;
    int camera = -1;
    int light = -1;
    std::vector<int> children;
};

struct Scene {
    std::string sourcePath; // for messages
    std::vector<std::string> warnings; // things read but not used (e.g. line primitives), for the user
    std::vector<Node> nodes;
    std::vector<int> roots;  // the default scene's root nodes
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Sampler> samplers;
    std::vector<ImageData> images; // decoded pixels (level 0)
    // Optional, per image: its full mip chain, level 0 first, read from the KTX2 file that the image's
    // extras name (docs/gltf-extensions.md). Empty (or shorter than images): the renderer generates mips.
    std::vector<std::vector<ImageData>> imageLevels;
    std::vector<Camera> cameras;
    std::vector<Light> lights;
    // Set when COLOR_0 is a signed-deviation colour map (asset.extras.vitrine_deviation,
    // docs/gltf-extensions.md): blue at -range, white at 0, red at +range, in mm.
    std::optional<float> deviationRangeMm;
};

// A node's world transform and the things attached to it, flattened from the hierarchy.
struct Instance {
    int node = -1;
    glm::mat4 world{1.0f};
};
std::vector<Instance> flatten(const Scene& scene);

struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{-std::numeric_limits<float>::max()};
    bool empty() const { return min.x > max.x; }
    glm::vec3 center() const { return 0.5f * (min + max); }
    float diagonal() const { return empty() ? 0.0f : glm::length(max - min); }
    void extend(const glm::vec3& p) { min = glm::min(min, p), max = glm::max(max, p); }
};
// World-space bounds of every mesh instance (mm).
Bounds worldBounds(const Scene& scene);

// Area-weighted smooth vertex normals (for primitives read without normals).
std::vector<glm::vec3> computeVertexNormals(const std::vector<glm::vec3>& positions,
                                            const std::vector<std::uint32_t>& indices);

// A scene holding one mesh with one primitive at the root (what STL, PLY and OBJ readers produce).
Scene sceneFromPrimitive(Primitive primitive, std::string name, std::string sourcePath);

} // namespace vitrine::asset
