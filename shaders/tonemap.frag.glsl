#version 460
// Output pass: scene radiance (HDR target) -> display values. Calibrated mode writes the exact sRGB
// encoding of clamp(2^EV * L, 0, 1) with no tone curve, so that measured colours reach the screen as
// measured (docs/architecture.md, "Units and conventions").
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"
#include "colour.glsl"

layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(push_constant) uniform Push { vec4 output_; } pc; // x exposure scale, y mode
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 outColor;

void main() {
    vec3 L = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb * pc.output_.x;
    int mode = int(pc.output_.y);
    vec3 c;
    if (mode == kToneLinear) c = L;
    else if (mode == kToneNeutral) c = srgbEncode(clamp(toneNeutral(L), 0.0, 1.0));
    else if (mode == kToneAces) c = srgbEncode(toneAces(L));
    else c = srgbEncode(clamp(L, 0.0, 1.0));
    outColor = vec4(c, 1.0);
}
