// Material inputs -> Surface. Gloss and roughness follow vitrine/material_math.h exactly:
// r = 1 - g (KHR_materials_pbrSpecularGlossiness), alpha = r^2 (Burley 2012 §5.4).
// Dielectric F0 = ((ior - 1) / (ior + 1))^2 * specularColor, scaled by specular, and F90 = specular
// (KHR_materials_specular, "Implementation"); metals take F0 from the base colour (glTF 2.0 Appendix B).
#ifndef MATERIAL_GLSL
#define MATERIAL_GLSL

float roughnessFromGloss(float g) { return 1.0 - g; }
float alphaFromRoughness(float r) { return r * r; }

vec2 slotUv(MaterialUniforms m, int slot, vec2 uv0, vec2 uv1) {
    vec4 r0 = m.uvTransform[2 * slot], r1 = m.uvTransform[2 * slot + 1];
    vec3 uv = vec3(r0.w > 0.5 ? uv1 : uv0, 1.0);
    return vec2(dot(r0.xyz, uv), dot(r1.xyz, uv));
}
bool slotBound(MaterialUniforms m, int slot) { return m.uvTransform[2 * slot + 1].w > 0.5; }

struct MaterialSample {
    vec3 baseColor; // metal-rough: base colour; spec-gloss: diffuse
    float alpha;
    float metallic;
    float perceptualRoughness;
    vec3 f0;
    vec3 f90;
    vec3 diffuseColor;
    vec3 emissive;
    float occlusion;
};
#endif
