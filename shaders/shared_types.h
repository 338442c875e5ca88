// Structures shared by GLSL and C++ (niagara style): one definition, std140 layout, vec4-aligned members.
// Units: positions in metres (the renderer's world space), light intensity in lux (directional) or
// candela (point, spot), radiance in W·sr⁻¹·m⁻² scaled so that a white Lambertian surface lit head-on by
// pi lux has radiance 1 (docs/architecture.md).
#ifndef VITRINE_SHARED_TYPES_H
#define VITRINE_SHARED_TYPES_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace vitrine::gpu {
using vec2 = glm::vec2;
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
using mat4 = glm::mat4;
#define VITRINE_CONST constexpr int
#else
#define VITRINE_CONST const int
#endif

VITRINE_CONST kMaxLights = 8;
VITRINE_CONST kLightDirectional = 0;
VITRINE_CONST kLightPoint = 1;
VITRINE_CONST kLightSpot = 2;

VITRINE_CONST kEnvNone = 0;
VITRINE_CONST kEnvUniform = 1;
VITRINE_CONST kEnvMap = 2;

VITRINE_CONST kToneCalibrated = 0; // exact sRGB of clamp(2^EV * L), no curve
VITRINE_CONST kToneNeutral = 1;    // Khronos PBR Neutral
VITRINE_CONST kToneAces = 2;       // ACES (Hill's RRT+ODT fit)
VITRINE_CONST kToneLinear = 3;     // 2^EV * L, no clamp, no encoding (EXR output)

// Channel views of the viewer's panel (FrameUniforms::counts.z): the material's inputs instead of the
// shaded colour, written as linear values through the usual output pass. kViewShaded everywhere else.
VITRINE_CONST kViewShaded = 0;
VITRINE_CONST kViewBaseColor = 1; // base colour (spec-gloss: diffuse), linear
VITRINE_CONST kViewNormal = 2;    // shading normal (world) * 0.5 + 0.5
VITRINE_CONST kViewHeight = 3;    // the height map's raw value (R), 0 without one
VITRINE_CONST kViewGloss = 4;     // glossiness 1 - perceptual roughness

VITRINE_CONST kTextureSlots = 11;
VITRINE_CONST kSlotBaseColor = 0;  // base colour or spec-gloss diffuse (sRGB)
VITRINE_CONST kSlotMetalRough = 1; // metallic-roughness (linear) or specular-glossiness (sRGB rgb, linear a)
VITRINE_CONST kSlotNormal = 2;
VITRINE_CONST kSlotOcclusion = 3;
VITRINE_CONST kSlotEmissive = 4;
VITRINE_CONST kSlotSpecular = 5;      // KHR_materials_specular specularTexture (A)
VITRINE_CONST kSlotSpecularColor = 6; // KHR_materials_specular specularColorTexture (sRGB)
VITRINE_CONST kSlotHeight = 7;        // VITRINE_materials_height (R, linear): height = offset + scale * R, mm
VITRINE_CONST kSlotTransmission = 8;      // KHR_materials_diffuse_transmission diffuseTransmissionTexture (A)
VITRINE_CONST kSlotTransmissionColor = 9; // diffuseTransmissionColorTexture (sRGB)
VITRINE_CONST kSlotThickness = 10;        // KHR_materials_volume thicknessTexture (G)

struct GpuLight {
    vec4 positionType;    // xyz position (m), w type
    vec4 directionRange;  // xyz unit direction the light travels, w range (m; 0 = infinite)
    vec4 colorIntensity;  // rgb linear colour, w intensity (lux or cd)
    vec4 spot;            // x angle scale, y angle offset (KHR_lights_punctual spot attenuation)
};

// Shadow maps (shadows.glsl, renderer/shadow_caster.h): up to kMaxShadowCasters lights cast, each into
// its own layers of one depth array: one layer for a directional (orthographic) or spot / outside point
// light (perspective), six for a point light inside the scene's bounds (a cube of perspective faces).
VITRINE_CONST kMaxShadowCasters = 4;
VITRINE_CONST kMaxShadowLayers = 12;
VITRINE_CONST kShadowMapSize = 2048;
VITRINE_CONST kShadowOrtho = 0;       // one orthographic layer
VITRINE_CONST kShadowPerspective = 1; // one perspective layer
VITRINE_CONST kShadowCube = 2;        // six perspective layers: +X, -X, +Y, -Y, +Z, -Z from the light

struct GpuShadow {
    vec4 params; // x texel size (m; perspective/cube: at 1 m from the light), y filter radius (texels),
                 // z normal offset (texels), w 1/size
    vec4 light;  // xyz the light's position (m; perspective and cube), w kShadow* projection
    ivec4 index; // x the light's index into lights, y its first layer in the array
};

struct FrameUniforms {
    mat4 viewProj;
    mat4 invViewProj;
    vec4 cameraPosition;  // xyz (m), w: 1 when orthographic
    vec4 cameraForward;   // xyz unit view direction
    vec4 env;             // x mode, y intensity, z rotation about +Y (radians), w mip count of the map
    vec4 envColor;        // uniform environment radiance (rgb)
    vec4 sh[9];           // diffuse irradiance / pi as 9 SH coefficients (Ramamoorthi & Hanrahan 2001)
    vec4 outputParams;    // x exposure scale 2^EV, y tone mapping mode
    ivec4 counts;         // x light count, y index of the brightest shadow-casting light (-1: none), z channel
                          // view (kView*), w number of shadow casters (shadows[0..w-1])
    GpuShadow shadows[kMaxShadowCasters];
    mat4 shadowViewProj[kMaxShadowLayers]; // per layer: world (m) -> that layer's clip space
    vec4 subsurface;      // screen-space subsurface scattering (sss.frag.glsl): x 1 = on, y pixels per metre
                          // across the view at 1 m view depth (orthographic: at any depth), z w unused
    GpuLight lights[kMaxLights];
};

struct MaterialUniforms {
    vec4 baseColorFactor;  // linear rgba (spec-gloss: diffuseFactor)
    vec4 emissive;         // rgb emissive factor, w alpha cutoff
    vec4 params;           // x metallic, y roughness, z normal scale, w occlusion strength
    vec4 specular;         // rgb KHR_materials_specular colour factor, w specular factor
    vec4 flags;            // x workflow (0 metal-rough, 1 spec-gloss), y alpha mode (0 opaque, 1 mask, 2 blend), z unlit, w ior
    vec4 specGloss;        // rgb spec-gloss specularFactor, w glossinessFactor
    vec4 height;           // x height scale (mm), y height offset (mm), z 1 = parallax occlusion mapping on
    vec4 transmission;     // x KHR_materials_diffuse_transmission factor, y KHR_materials_volume thickness (mm),
                           // z attenuation distance (mm; 0 = no attenuation)
    vec4 transmissionColor; // rgb diffuse transmission colour (linear)
    vec4 attenuationColor;  // rgb KHR_materials_volume attenuation colour (linear)
    // Per texture slot: uv' = (dot(row0.xyz, (u,v,1)), dot(row1.xyz, (u,v,1))); row0.w = UV set, row1.w = 1 if bound.
    vec4 uvTransform[2 * kTextureSlots];
};

struct DrawPush {
    mat4 model;         // object -> world (m)
    vec4 normalCol[3];  // inverse-transpose of the model's 3x3, as three columns
    ivec4 shadowLayer;  // x the shadow-array layer the shadow pass renders into (shadow.vert), else unused
};

#ifdef __cplusplus
} // namespace vitrine::gpu
#endif
#endif
