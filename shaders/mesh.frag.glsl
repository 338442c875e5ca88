#version 460
// Forward shading of glTF materials: Burley diffuse + GGX specular under punctual lights and the
// environment. See brdf.glsl, material.glsl, lights.glsl and environment.glsl for the references.
// Multiple scattering between microfacets, which single-scattering GGX loses (up to ~40 % for rough
// metals), is restored from the same DFG table:
//  [MS1] Fdez-Agüera 2019, "A Multiple-Scattering Microfacet Model for Real-Time Image-based Lighting",
//        JCGT 8(1), Eqs. 8-13 (environment);
//  [MS2] Kulla & Conty 2017, "Revisiting Physically Based Shading at Imageworks", and Filament's
//        "energy compensation" 1 + F0 (1/Ess - 1) (punctual lights).
//  [DT]  KHR_materials_diffuse_transmission, "BTDF": a fraction t of the diffuse lobe is transmitted
//        as a Lambertian BTDF t * colour / pi for light from the back hemisphere; with
//        KHR_materials_volume, Beer-Lambert attenuation over the thickness d: c^(d / attenuationDistance)
//        (KHR_materials_volume, "Attenuation"). Thin slab: the surface itself is both interfaces.
// Parallax occlusion mapping of height maps: parallax.glsl.
// Subsurface scattering (subsurface.glsl): with FrameUniforms::subsurface.x on, scattering materials
// write their diffuse light (reflected, transmitted, ambient) to outDiffuse instead of outColor, with
// the profile width in pixels in alpha; sss.frag.glsl blurs it and adds it back. Others write 0 there.
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"
#include "brdf.glsl"
#include "colour.glsl"
#include "environment.glsl"
#include "lights.glsl"
#include "material.glsl"
#include "parallax.glsl"
#include "shadows.glsl"
#include "subsurface.glsl"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1) uniform sampler2D envMap;
layout(set = 0, binding = 2) uniform sampler2D dfgLut; // (NoV, perceptual roughness) -> (A, B)
layout(set = 0, binding = 3) uniform sampler2DArrayShadow shadowMap; // kMaxShadowLayers layers (shadows.glsl)
layout(set = 0, binding = 4) uniform samplerCube envCube; // GGX-prefiltered (environment.glsl)
layout(set = 1, binding = 0) uniform Material { MaterialUniforms material; };
layout(set = 1, binding = 1) uniform sampler2D textures[kTextureSlots];

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv0;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;
layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outDiffuse; // subsurface target: rgb diffuse radiance, a profile width d (px)

// The uv sets after parallax displacement, and the undisplaced sets' screen-space derivatives.
vec2 gUv0, gUv1, gDx0, gDy0, gDx1, gDy1;
bool gParallax = false;

vec4 sampleSlot(int slot, vec4 fallback) {
    if (!slotBound(material, slot)) return fallback;
    vec2 uv = slotUv(material, slot, gUv0, gUv1);
    if (!gParallax) return texture(textures[slot], uv);
    // Displaced uvs jump between linear-search steps: take the gradients of the undisplaced mapping
    // (through the slot's KHR_texture_transform) so that the mip level does not ([1] of parallax.glsl).
    vec4 r0 = material.uvTransform[2 * slot], r1 = material.uvTransform[2 * slot + 1];
    vec2 gx = r0.w > 0.5 ? gDx1 : gDx0, gy = r0.w > 0.5 ? gDy1 : gDy0;
    return textureGrad(textures[slot], uv, vec2(dot(r0.xy, gx), dot(r1.xy, gx)), vec2(dot(r0.xy, gy), dot(r1.xy, gy)));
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
        vec3 t = sampleSlot(kSlotNormal, vec4(0.5, 0.5, 1.0, 1.0)).xyz * 2.0 - 1.0;
        t.xy *= material.params.z;
        N = normalize(mat3(T, B, N) * t);
    }
    return frontFacing ? N : -N;
}

// Visibility (0..1) of light i at this fragment: 1 unless i casts a shadow (frame.shadows, shadows.glsl).
// N: the side of the geometric normal the light arrives from.
float lightShadow(int i, vec3 N, vec3 L) {
    for (int c = 0; c < frame.counts.w; ++c) {
        if (frame.shadows[c].index.x != i) continue;
        GpuShadow sh = frame.shadows[c];
        vec3 p = shadowLookupPoint(sh, inWorldPos, N, L);
        int layer = shadowLayer(sh, p);
        return shadowPcf(shadowMap, frame.shadowViewProj[layer], layer, sh.params, p);
    }
    return 1.0;
}

void main() {
    outDiffuse = vec4(0.0);
    gUv0 = inUv0;
    gUv1 = inUv1;
    gDx0 = dFdx(inUv0);
    gDy0 = dFdy(inUv0);
    gDx1 = dFdx(inUv1);
    gDy1 = dFdy(inUv1);
    vec3 geomN = normalize(inNormal) * (gl_FrontFacing ? 1.0 : -1.0);
    vec3 worldPos = inWorldPos;
    // Parallax occlusion mapping: the frame is computed in uniform control flow (derivatives).
    UvFrame pf = uvFrame(inWorldPos * 1000.0, slotUv(material, kSlotHeight, inUv0, inUv1), geomN);
    vec2 heightUv = vec2(0.0);
    vec2 heightSO = material.height.xy; // the height map's (scale, offset) in mm after parallaxFade
    float hitHeight = 0.0;
    if (material.height.z > 0.5 && pf.valid) {
        vec3 V0 = frame.cameraPosition.w > 0.5 ? -frame.cameraForward.xyz : normalize(frame.cameraPosition.xyz - inWorldPos);
        vec2 uvH = slotUv(material, kSlotHeight, inUv0, inUv1);
        heightSO = parallaxFade(material.height.xy, pf, V0); // towards grazing views the relief flattens
        heightUv = parallaxUv(textures[kSlotHeight], uvH, pf, V0, heightSO, hitHeight);
        vec2 d = heightUv - uvH;
        // Back to the height map's own uv set through the inverse of its texture transform's linear part.
        vec4 r0 = material.uvTransform[2 * kSlotHeight], r1 = material.uvTransform[2 * kSlotHeight + 1];
        mat2 lin = mat2(r0.x, r1.x, r0.y, r1.y);
        vec2 raw = abs(determinant(lin)) > 1e-12 ? inverse(lin) * d : d;
        if (r0.w > 0.5) gUv1 += raw; else gUv0 += raw;
        worldPos += (pf.dpdu * d.x + pf.dpdv * d.y + pf.N * hitHeight) * 0.001; // mm -> m
        gParallax = true;
    }

    MaterialSample m = sampleMaterial();
    if (material.flags.y == 1.0 && m.alpha < material.emissive.w) discard;
    if (material.flags.z > 0.5) { // KHR_materials_unlit
        outColor = vec4(m.baseColor, m.alpha);
        return;
    }
    Surface s;
    s.N = shadingNormal(gl_FrontFacing);
    if (frame.counts.z != kViewShaded) { // the viewer's channel views (shared_types.h); uniform control flow
        vec3 c = vec3(1.0 - m.perceptualRoughness);
        if (frame.counts.z == kViewBaseColor) c = m.baseColor;
        else if (frame.counts.z == kViewNormal) c = s.N * 0.5 + 0.5;
        else if (frame.counts.z == kViewHeight)
            c = vec3(material.uvTransform[2 * kSlotHeight + 1].w > 0.5 ? sampleSlot(kSlotHeight, vec4(0.0)).r : 0.0);
        outColor = vec4(c, m.alpha);
        return;
    }
    s.V = frame.cameraPosition.w > 0.5 ? -frame.cameraForward.xyz : normalize(frame.cameraPosition.xyz - worldPos);
    s.NoV = max(dot(s.N, s.V), 1e-4);
    // [DT]: the reflected diffuse lobe keeps 1 - t; the transmitted part is t * colour * attenuation.
    float transmitFraction = material.transmission.x * sampleSlot(kSlotTransmission, vec4(1.0)).a;
    vec3 transmitted = vec3(0.0);
    if (transmitFraction > 0.0) {
        float thickness = material.transmission.y * sampleSlot(kSlotThickness, vec4(1.0)).g; // mm
        vec3 beer = material.transmission.z > 0.0 ? pow(material.attenuationColor.rgb, vec3(thickness / material.transmission.z))
                                                  : vec3(1.0);
        transmitted = transmitFraction * material.transmissionColor.rgb * sampleSlot(kSlotTransmissionColor, vec4(1.0)).rgb * beer;
    }
    s.diffuseColor = m.diffuseColor * (1.0 - transmitFraction);
    s.f0 = m.f0;
    s.f90 = m.f90;
    s.perceptualRoughness = m.perceptualRoughness;
    s.alpha = alphaFromRoughness(m.perceptualRoughness);
    vec3 transmitWeight = transmitted * (1.0 - F_Schlick(s.f0, s.f90, s.NoV)); // leaves through the front interface
    const bool sss = frame.subsurface.x > 0.5 && subsurfaceMaterial(material);
    vec3 diffuse = vec3(0.0); // the subsurface target's radiance (sss only)

    // Directional albedo of the single-scattering lobe (Ess) and the split-sum weights [Karis 2013].
    // Table entries sit at 0, 1/(n-1), ..., 1 (environment.h): map [0,1] onto the texel centres.
    float lutSize = float(textureSize(dfgLut, 0).x);
    vec2 lutUv = (vec2(s.NoV, s.perceptualRoughness) * (lutSize - 1.0) + 0.5) / lutSize;
    vec2 dfg = texture(dfgLut, lutUv).rg;
    float Ess = dfg.x + dfg.y;
    vec3 energyCompensation = 1.0 + s.f0 * (1.0 / max(Ess, 1e-3) - 1.0); // [MS2]

    int keyLight = frame.counts.y >= 0 ? frame.counts.y : 0; // parallax self-shadows follow the key light
    // The shadow map holds the rendered (undisplaced) surface: a parallax-displaced point below it would
    // shadow itself, so the map is read at the rendered position; parallaxShadow adds the relief's own.
    vec3 color = vec3(0.0);
    for (int i = 0; i < frame.counts.x; ++i) {
        vec3 L;
        vec3 E = lightIlluminance(frame.lights[i], worldPos, L);
        float NoLg = dot(geomN, L);
        if (transmitFraction > 0.0 && NoLg < 0.0) {
            // [DT]: light reaching the back. The shadow lookup offsets towards the light (the back side).
            vec3 Et = E;
            Et *= lightShadow(i, -geomN, L);
            vec3 t = transmitWeight * (max(-dot(s.N, L), 0.0) / PI) * Et;
            if (sss) diffuse += t; else color += t;
        }
        E *= lightShadow(i, geomN, L);
        if (gParallax && i == keyLight) E *= parallaxShadow(textures[kSlotHeight], heightUv, hitHeight, pf, L, heightSO);
        if (sss) {
            diffuse += evaluateDiffuseLobe(s, L) * E;
            color += evaluateSpecularLobe(s, L, energyCompensation) * E;
        } else {
            color += evaluateBsdfCompensated(s, L, energyCompensation) * E;
        }
    }

    int envMode = int(frame.env.x);
    if (envMode != kEnvNone) {
        vec3 R = reflect(-s.V, s.N);
        vec3 diffuseRadiance, specularRadiance, backRadiance;
        if (envMode == kEnvUniform) {
            diffuseRadiance = frame.envColor.rgb;
            specularRadiance = frame.envColor.rgb;
            backRadiance = frame.envColor.rgb;
        } else {
            diffuseRadiance = shIrradiance(frame.sh, rotateY(s.N, frame.env.z));
            backRadiance = transmitFraction > 0.0 ? shIrradiance(frame.sh, rotateY(-s.N, frame.env.z)) : vec3(0.0);
            float lod = s.perceptualRoughness * (frame.env.w - 1.0);
            specularRadiance = textureLod(envCube, rotateY(R, frame.env.z), lod).rgb;
        }
        // [MS1]: single scattering F_ss E_ss plus the multiple-scattering lobe F_ms E_ms, lit by the
        // cosine-weighted (diffuse) radiance; the diffuse lobe gets what both leave.
        vec3 FssEss = s.f0 * dfg.x + s.f90 * dfg.y;
        float Ems = 1.0 - Ess;
        vec3 Favg = s.f0 + (s.f90 - s.f0) / 21.0;
        vec3 Fms = FssEss * Favg / (1.0 - Ems * Favg);
        vec3 kd = s.diffuseColor * (1.0 - FssEss - Fms * Ems);
        if (sss) {
            diffuse += (kd * diffuseRadiance + transmitted * (1.0 - FssEss - Fms * Ems) * backRadiance) * frame.env.y * m.occlusion;
            color += (FssEss * specularRadiance + Fms * Ems * diffuseRadiance) * frame.env.y * m.occlusion;
        } else {
            vec3 ambient = FssEss * specularRadiance + (Fms * Ems + kd) * diffuseRadiance;
            ambient += transmitted * (1.0 - FssEss - Fms * Ems) * backRadiance; // [DT] from the back hemisphere
            color += ambient * frame.env.y * m.occlusion;
        }
    }
    color += m.emissive;
    outColor = vec4(color, m.alpha);
    if (sss)
        outDiffuse = vec4(diffuse, subsurfaceWidthPx(material, m.diffuseColor, inWorldPos, frame.cameraPosition,
                                                     frame.cameraForward.xyz, frame.subsurface.y));
}
