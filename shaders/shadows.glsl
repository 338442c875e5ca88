// Soft shadows from one light: a depth map rendered from the light (orthographic around the scene for a
// directional light, perspective over the cone for a spot light; renderer/shadow_caster.h), read with
// hardware depth comparison and percentage-closer filtering.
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

// lightPos: xyz the spot light's position, w 1 for a perspective map (texels grow with distance).
float shadowVisibility(sampler2DShadow map, mat4 viewProj, vec4 params, vec4 lightPos, vec3 worldPos, vec3 N, vec3 L) {
    // A receiver tilted by theta to the light differs in depth by rho tan(theta) from its own surface
    // rho texels away, where the PCF taps land; offsetting along N by d raises the lookup by about
    // d cos(theta), so d = rho sin(theta) / cos^2(theta) (plus a constant) keeps the taps in front.
    float NoL = clamp(dot(N, L), 0.0, 1.0);
    float sinT = sqrt(1.0 - NoL * NoL);
    float texels = min((params.y + 1.0) * sinT / max(NoL * NoL, 0.05) + params.z, 16.0);
    float texelSize = lightPos.w > 0.5 ? params.x * distance(worldPos, lightPos.xyz) : params.x;
    vec3 offsetPos = worldPos + N * (texelSize * texels);
    vec4 p = viewProj * vec4(offsetPos, 1.0);
    vec3 c = p.xyz / p.w;
    vec2 uv = c.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || c.z > 1.0 || p.w <= 0.0) return 1.0;
    float sum = 0.0;
    for (int i = 0; i < 16; ++i) sum += texture(map, vec3(uv + kPoisson[i] * params.y * params.w, c.z));
    return sum / 16.0;
}
#endif
