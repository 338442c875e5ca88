// Soft shadows from up to kMaxShadowCasters lights, each in its own layers of one depth array
// (renderer/shadow_caster.h): orthographic around the scene (directional), perspective over a cone (spot,
// point outside the bounds), or a cube of six perspective faces around a point light inside the bounds
// (the face is the major axis of the light-to-point vector, as in cube-map addressing: Vulkan spec
// §16.5.4 "Cube Map Face Selection"). Read with hardware depth comparison and percentage-closer filtering.
//  [1] Reeves, Salesin & Cook 1987, "Rendering Antialiased Shadows with Depth Maps" (PCF).
//  [2] Holbert 2011, "Normal Offset Shadows" (and Isidoro, GDC 2006, "Shadow Mapping: GPU-based Tips and
//      Techniques" on receiver slopes): the lookup point moves along the normal, more at grazing light,
//      which removes acne without the peter-panning of a large constant bias.
#ifndef SHADOWS_GLSL
#define SHADOWS_GLSL

// A 16-tap Poisson disc (unit radius), fixed so that renders are deterministic.
const vec2 kPoisson[16] = vec2[](
    vec2(-0.94201624, -0.39906216), vec2(0.94558609, -0.76890725), vec2(-0.09418410, -0.92938870),
    vec2(0.34495938, 0.29387760), vec2(-0.91588581, 0.45771432), vec2(-0.81544232, -0.87912464),
    vec2(-0.38277543, 0.27676845), vec2(0.97484398, 0.75648379), vec2(0.44323325, -0.97511554),
    vec2(0.53742981, -0.47373420), vec2(-0.26496911, -0.41893023), vec2(0.79197514, 0.19090188),
    vec2(-0.24188840, 0.99706507), vec2(-0.81409955, 0.91437590), vec2(0.19984126, 0.78641367),
    vec2(0.14383161, -0.14100790));

// The point where the map is read: worldPos moved along N by a slope-scaled normal offset [2].
vec3 shadowLookupPoint(GpuShadow sh, vec3 worldPos, vec3 N, vec3 L) {
    // A receiver tilted by theta to the light differs in depth by rho tan(theta) from its own surface
    // rho texels away, where the PCF taps land; offsetting along N by d raises the lookup by about
    // d cos(theta), so d = rho sin(theta) / cos^2(theta) (plus a constant) keeps the taps in front.
    float NoL = clamp(dot(N, L), 0.0, 1.0);
    float sinT = sqrt(1.0 - NoL * NoL);
    float texels = min((sh.params.y + 1.0) * sinT / max(NoL * NoL, 0.05) + sh.params.z, 16.0);
    // Perspective and cube maps: texels grow with the distance from the light.
    float texelSize = int(sh.light.w) != kShadowOrtho ? sh.params.x * distance(worldPos, sh.light.xyz) : sh.params.x;
    return worldPos + N * (texelSize * texels);
}

// The array layer holding p: the caster's only layer, or for a cube the face of the largest component
// of p - light (+X, -X, +Y, -Y, +Z, -Z).
int shadowLayer(GpuShadow sh, vec3 p) {
    if (int(sh.light.w) != kShadowCube) return sh.index.y;
    vec3 v = p - sh.light.xyz, a = abs(v);
    int face = a.x >= a.y && a.x >= a.z ? (v.x >= 0.0 ? 0 : 1) : a.y >= a.z ? (v.y >= 0.0 ? 2 : 3) : (v.z >= 0.0 ? 4 : 5);
    return sh.index.y + face;
}

// 16-tap PCF [1] of layer `layer` at p (world, m) with the layer's projection; 1 outside the map.
float shadowPcf(sampler2DArrayShadow map, mat4 viewProj, int layer, vec4 params, vec3 p) {
    vec4 clip = viewProj * vec4(p, 1.0);
    vec3 c = clip.xyz / clip.w;
    vec2 uv = c.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || c.z > 1.0 || clip.w <= 0.0) return 1.0;
    float sum = 0.0;
    for (int i = 0; i < 16; ++i) sum += texture(map, vec4(uv + kPoisson[i] * params.y * params.w, float(layer), c.z));
    return sum / 16.0;
}
#endif
