// Display encoding and tone curves. IEC 61966-2-1:1999 §5.2 for sRGB (not pow(1/2.2)).
#ifndef COLOUR_GLSL
#define COLOUR_GLSL

vec3 srgbEncode(vec3 c) {
    c = max(c, vec3(0.0));
    vec3 lo = 12.92 * c;
    vec3 hi = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(hi, lo, lessThanEqual(c, vec3(0.0031308)));
}

// Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024 specification, "Reference implementation").
vec3 toneNeutral(vec3 color) {
    const float startCompression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(color.r, min(color.g, color.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    color -= offset;
    float peak = max(color.r, max(color.g, color.b));
    if (peak < startCompression) return color;
    const float d = 1.0 - startCompression;
    float newPeak = 1.0 - d * d / (peak + d - startCompression);
    color *= newPeak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
    return mix(color, vec3(newPeak), g);
}

// ACES filmic: Stephen Hill's fit of the RRT+ODT for sRGB displays (BakingLab, 2016), applied to linear
// Rec.709 input through the AP1-ish input and output matrices of that fit.
vec3 toneAces(vec3 color) {
    const mat3 inputM = mat3(0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823, 0.01566, 0.83777);
    const mat3 outputM = mat3(1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276, -0.07367, -0.00605, 1.07602);
    vec3 v = inputM * color;
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return clamp(outputM * (a / b), 0.0, 1.0);
}
#endif
