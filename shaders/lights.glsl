// Punctual lights in photometric units (KHR_lights_punctual): directional lights give their intensity in
// lux as illuminance on a surface facing them; point and spot lights give candela, so illuminance is
// I / d^2 (d in metres), windowed by the glTF range falloff and the spot cone.
//  [1] KHR_lights_punctual, "Range Property" (recommended window) and "Inner and Outer Cone Angles".
#ifndef LIGHTS_GLSL
#define LIGHTS_GLSL

// Illuminance (lux, per colour channel) arriving from light `l` at `p`, and the direction towards it.
vec3 lightIlluminance(GpuLight l, vec3 p, out vec3 toLight) {
    int type = int(l.positionType.w);
    vec3 E = l.colorIntensity.rgb * l.colorIntensity.w;
    if (type == kLightDirectional) {
        toLight = -l.directionRange.xyz;
        return E;
    }
    vec3 d = l.positionType.xyz - p;
    float dist2 = max(dot(d, d), 1e-8);
    toLight = d * inversesqrt(dist2);
    float attenuation = 1.0 / dist2;
    float range = l.directionRange.w;
    if (range > 0.0) {
        float r = dist2 / (range * range);
        float w = clamp(1.0 - r * r, 0.0, 1.0);
        attenuation *= w * w; // [1]: (1 - (d/range)^4)^2 window
    }
    if (type == kLightSpot) {
        float cd = dot(l.directionRange.xyz, -toLight);
        float a = clamp(cd * l.spot.x + l.spot.y, 0.0, 1.0);
        attenuation *= a * a; // [1]: smooth cone falloff
    }
    return E * attenuation;
}
#endif
