// Surface BSDF. References (cited as [n] below):
//  [1] Burley 2012, "Physically-Based Shading at Disney", SIGGRAPH course notes, §5.3 (diffuse), §5.4 (GGX).
//  [2] Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces" (GGX distribution).
//  [3] Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", Eq. 99
//      (height-correlated Smith G2), written as the visibility V = G2 / (4 NoL NoV).
//  [4] Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering" (Fresnel).
//  [5] Karis 2013, "Real Shading in Unreal Engine 4" (split-sum environment BRDF).
//  [6] glTF 2.0 specification, Appendix B (fresnel_mix of the dielectric and metal BRDFs).
#ifndef BRDF_GLSL
#define BRDF_GLSL

const float PI = 3.14159265358979;

// GGX / Trowbridge-Reitz normal distribution [2], alpha = roughness^2 [1].
float D_GGX(float NoH, float alpha) {
    float a2 = alpha * alpha;
    float d = NoH * NoH * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

// Height-correlated Smith visibility [3].
float V_SmithGGXCorrelated(float NoV, float NoL, float alpha) {
    float a2 = alpha * alpha;
    float gv = NoL * sqrt(NoV * NoV * (1.0 - a2) + a2);
    float gl = NoV * sqrt(NoL * NoL * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-7);
}

vec3 F_Schlick(vec3 f0, vec3 f90, float VoH) {
    float f = pow(1.0 - VoH, 5.0);
    return f0 + (f90 - f0) * f;
}

// Burley diffuse [1] §5.3, with the artist-facing (perceptual) roughness in F_D90. Returns the factor
// that multiplies albedo/pi; it is exactly 1 for light and view along the normal.
float Fd_Burley(float NoV, float NoL, float LoH, float perceptualRoughness) {
    float fd90 = 0.5 + 2.0 * perceptualRoughness * LoH * LoH;
    float lightScatter = 1.0 + (fd90 - 1.0) * pow(1.0 - NoL, 5.0);
    float viewScatter = 1.0 + (fd90 - 1.0) * pow(1.0 - NoV, 5.0);
    return lightScatter * viewScatter;
}

struct Surface {
    vec3 diffuseColor;  // albedo of the diffuse lobe (0 for metals)
    vec3 f0;            // specular reflectance at normal incidence
    vec3 f90;           // at grazing incidence (KHR_materials_specular scales it)
    float perceptualRoughness;
    float alpha;        // GGX alpha = perceptualRoughness^2
    vec3 N;
    vec3 V;
    float NoV;
};

// Outgoing radiance per unit irradiance (times NoL) for one light direction L:
// f = (1 - F) * diffuse + F * D * V  [6].
// `energyCompensation` scales the specular lobe for the energy single scattering loses (1 disables it).
vec3 evaluateBsdfCompensated(Surface s, vec3 L, vec3 energyCompensation) {
    vec3 H = normalize(s.V + L);
    float NoL = clamp(dot(s.N, L), 0.0, 1.0);
    float NoH = clamp(dot(s.N, H), 0.0, 1.0);
    float LoH = clamp(dot(L, H), 0.0, 1.0);
    vec3 F = F_Schlick(s.f0, s.f90, LoH);
    vec3 spec = F * (D_GGX(NoH, s.alpha) * V_SmithGGXCorrelated(s.NoV, NoL, s.alpha)) * energyCompensation;
    vec3 diff = (1.0 - F) * s.diffuseColor * (Fd_Burley(s.NoV, NoL, LoH, s.perceptualRoughness) / PI);
    return (diff + spec) * NoL;
}

vec3 evaluateBsdf(Surface s, vec3 L) { return evaluateBsdfCompensated(s, L, vec3(1.0)); }

// The two lobes of evaluateBsdfCompensated on their own (their sum is that function's value up to
// rounding), for materials whose diffuse light goes through the subsurface pass (subsurface.glsl).
vec3 evaluateDiffuseLobe(Surface s, vec3 L) {
    vec3 H = normalize(s.V + L);
    float NoL = clamp(dot(s.N, L), 0.0, 1.0);
    float LoH = clamp(dot(L, H), 0.0, 1.0);
    vec3 F = F_Schlick(s.f0, s.f90, LoH);
    return (1.0 - F) * s.diffuseColor * (Fd_Burley(s.NoV, NoL, LoH, s.perceptualRoughness) / PI) * NoL;
}
vec3 evaluateSpecularLobe(Surface s, vec3 L, vec3 energyCompensation) {
    vec3 H = normalize(s.V + L);
    float NoL = clamp(dot(s.N, L), 0.0, 1.0);
    float NoH = clamp(dot(s.N, H), 0.0, 1.0);
    float LoH = clamp(dot(L, H), 0.0, 1.0);
    vec3 F = F_Schlick(s.f0, s.f90, LoH);
    return F * (D_GGX(NoH, s.alpha) * V_SmithGGXCorrelated(s.NoV, NoL, s.alpha)) * energyCompensation * NoL;
}
#endif
