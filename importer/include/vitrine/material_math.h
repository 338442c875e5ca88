#pragma once
// The one definition of the gloss/roughness mapping (docs/architecture.md), shared by the baker and, through
// shaders/material.glsl which mirrors it line for line, by the shader:
//   perceptual roughness r = 1 - glossiness g   (KHR_materials_pbrSpecularGlossiness)
//   GGX alpha            a = r^2                (Burley 2012, "Physically-Based Shading at Disney" §5.4)
namespace vitrine::material {
constexpr float roughnessFromGloss(float g) { return 1.0f - g; }
constexpr float glossFromRoughness(float r) { return 1.0f - r; }
constexpr float alphaFromRoughness(float r) { return r * r; }
} // namespace vitrine::material
