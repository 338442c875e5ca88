#version 460
// Forward shading of glTF materials: Burley diffuse + GGX specular under punctual lights and the
// environment. See brdf.glsl, material.glsl, lights.glsl and environment.glsl for the references.
// Multiple scattering between microfacets, which single-scattering GGX loses (up to ~40 % for rough
// metals), is restored from the same DFG table:
//  [MS1] Fdez-Agüera 2019, "A Multiple-Scattering Microfacet Model for Real-Time Image-based Lighting",
//        JCGT 8(1), Eqs. 8-13 (environment);
//  [MS2] Kulla & Conty 2017, "Revisiting Physically Based Shading at Imageworks", and Filament's
//        "energy compensation" 1 + F0 (1/Ess - 1) (punctual lights).
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"
#include "brdf.glsl"
#include "colour.glsl"
#include "environment.glsl"
#include "lights.glsl"
#include "material.glsl"
#include "shadows.glsl"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1) uniform sampler2D envMap;
layout(set = 0, binding = 2) uniform sampler2D dfgLut; // (NoV, perceptual roughness) -> (A, B)
layout(set = 0, binding = 3) uniform sampler2DShadow shadowMap;
layout(set = 1, binding = 0) uniform Material { MaterialUniforms material; };
layout(set = 1, binding = 1) uniform sampler2D textures[kTextureSlots];

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv0;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;
layout(location = 0) out vec4 outColor;

vec4 sampleSlot(int slot, vec4 fallback) {
    if (!slotBound(material, slot)) return fallback;
    return texture(textures[slot], slotUv(material, slot, inUv0, inUv1));
}

MaterialSample sampleMaterial() {
    MaterialSample m;
    vec4 base = material.baseColorFactor * sampleSlot(kSlotBaseColor, vec4(1.0)) * inColor;
    m.baseColor = base.rgb;
    m.alpha = base.a;
    m.emissive = material.emissive.rgb * sampleSlot(kSlotEmissive, vec4(1.0)).rgb;
    vec4 occ = sampleSlot(kSlotOcclusion, vec4(1.0));
    m.occlusion = 1.0 + material.params.w * (occ.r - 1.0);
    if (material.flags.x > 0.5) {
        // KHR_materials_pbrSpecularGlossiness: F0 = specular, diffuse scaled by 1 - max(specular).
        vec4 sg = sampleSlot(kSlotMetalRough, vec4(1.0));
        vec3 specular = material.specGloss.rgb * sg.rgb;
        float gloss = material.specGloss.w * sg.a;
        m.metallic = 0.0;
        m.perceptualRoughness = roughnessFromGloss(gloss);
        m.f0 = specular;
        m.f90 = vec3(1.0);
        m.diffuseColor = m.baseColor * (1.0 - max(specular.r, max(specular.g, specular.b)));
    } else {
        vec4 mr = sampleSlot(kSlotMetalRough, vec4(1.0));
        m.metallic = clamp(material.params.x * mr.b, 0.0, 1.0);
        m.perceptualRoughness = material.params.y * mr.g;
        float specularWeight = material.specular.w * sampleSlot(kSlotSpecular, vec4(1.0)).a;
        vec3 specularColor = material.specular.rgb * sampleSlot(kSlotSpecularColor, vec4(1.0)).rgb;
        float ior = material.flags.w;
        float r0 = (ior - 1.0) / (ior + 1.0);
        vec3 dielectricF0 = min(vec3(r0 * r0) * specularColor, vec3(1.0)) * specularWeight;
        m.f0 = mix(dielectricF0, m.baseColor, m.metallic);
        m.f90 = mix(vec3(specularWeight), vec3(1.0), m.metallic);
        m.diffuseColor = m.baseColor * (1.0 - m.metallic);
    }
    m.perceptualRoughness = clamp(m.perceptualRoughness, 0.03, 1.0); // avoids a singular GGX at r = 0
    return m;
}

vec3 shadingNormal(bool frontFacing) {
    vec3 N = normalize(inNormal);
    if (slotBound(material, kSlotNormal) && dot(inTangent.xyz, inTangent.xyz) > 1e-12) {
        vec3 T = normalize(inTangent.xyz - N * dot(N, inTangent.xyz));
        vec3 B = cross(N, T) * inTangent.w;
        vec3 t = texture(textures[kSlotNormal], slotUv(material, kSlotNormal, inUv0, inUv1)).xyz * 2.0 - 1.0;
        t.xy *= material.params.z;
        N = normalize(mat3(T, B, N) * t);
    }
    return frontFacing ? N : -N;
}

void main() {
    MaterialSample m = sampleMaterial();
    if (material.flags.y == 1.0 && m.alpha < material.emissive.w) discard;
    if (material.flags.z > 0.5) { // KHR_materials_unlit
        outColor = vec4(m.baseColor, m.alpha);
        return;
    }
    Surface s;
    s.N = shadingNormal(gl_FrontFacing);
    s.V = frame.cameraPosition.w > 0.5 ? -frame.cameraForward.xyz : normalize(frame.cameraPosition.xyz - inWorldPos);
    s.NoV = max(dot(s.N, s.V), 1e-4);
    s.diffuseColor = m.diffuseColor;
    s.f0 = m.f0;
    s.f90 = m.f90;
    s.perceptualRoughness = m.perceptualRoughness;
    s.alpha = alphaFromRoughness(m.perceptualRoughness);

    // Directional albedo of the single-scattering lobe (Ess) and the split-sum weights [Karis 2013].
    // Table entries sit at 0, 1/(n-1), ..., 1 (environment.h): map [0,1] onto the texel centres.
    float lutSize = float(textureSize(dfgLut, 0).x);
    vec2 lutUv = (vec2(s.NoV, s.perceptualRoughness) * (lutSize - 1.0) + 0.5) / lutSize;
    vec2 dfg = texture(dfgLut, lutUv).rg;
    float Ess = dfg.x + dfg.y;
    vec3 energyCompensation = 1.0 + s.f0 * (1.0 / max(Ess, 1e-3) - 1.0); // [MS2]

    vec3 color = vec3(0.0);
    for (int i = 0; i < frame.counts.x; ++i) {
        vec3 L;
        vec3 E = lightIlluminance(frame.lights[i], inWorldPos, L);
        if (i == frame.counts.y) E *= shadowVisibility(shadowMap, frame.shadowViewProj, frame.shadowParams, inWorldPos, normalize(inNormal) * (gl_FrontFacing ? 1.0 : -1.0), L);
        color += evaluateBsdfCompensated(s, L, energyCompensation) * E;
    }

    int envMode = int(frame.env.x);
    if (envMode != kEnvNone) {
        vec3 R = reflect(-s.V, s.N);
        vec3 diffuseRadiance, specularRadiance;
        if (envMode == kEnvUniform) {
            diffuseRadiance = frame.envColor.rgb;
            specularRadiance = frame.envColor.rgb;
        } else {
            diffuseRadiance = shIrradiance(frame.sh, rotateY(s.N, frame.env.z));
            float lod = s.perceptualRoughness * (frame.env.w - 1.0);
            specularRadiance = textureLod(envMap, equirectUv(rotateY(R, frame.env.z)), lod).rgb;
        }
        // [MS1]: single scattering F_ss E_ss plus the multiple-scattering lobe F_ms E_ms, lit by the
        // cosine-weighted (diffuse) radiance; the diffuse lobe gets what both leave.
        vec3 FssEss = s.f0 * dfg.x + s.f90 * dfg.y;
        float Ems = 1.0 - Ess;
        vec3 Favg = s.f0 + (s.f90 - s.f0) / 21.0;
        vec3 Fms = FssEss * Favg / (1.0 - Ems * Favg);
        vec3 kd = s.diffuseColor * (1.0 - FssEss - Fms * Ems);
        vec3 ambient = FssEss * specularRadiance + (Fms * Ems + kd) * diffuseRadiance;
        color += ambient * frame.env.y * m.occlusion;
    }
    color += m.emissive;
    outColor = vec4(color, m.alpha);
}
