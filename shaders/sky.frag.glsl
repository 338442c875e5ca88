#version 460
// Background: the environment seen through each pixel (black for --env none).
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"
#include "brdf.glsl"
#include "environment.glsl"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1) uniform sampler2D envMap;
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 outColor;
layout(location = 1) out vec4 outDiffuse; // the subsurface target (mesh.frag.glsl): nothing scatters here

void main() {
    int mode = int(frame.env.x);
    vec3 L = vec3(0.0);
    if (mode == kEnvUniform) {
        L = frame.envColor.rgb * frame.env.y;
    } else if (mode == kEnvMap) {
        vec4 nearP = frame.invViewProj * vec4(uv * 2.0 - 1.0, 0.0, 1.0);
        vec4 farP = frame.invViewProj * vec4(uv * 2.0 - 1.0, 1.0, 1.0);
        vec3 dir = normalize(farP.xyz / farP.w - nearP.xyz / nearP.w);
        L = textureLod(envMap, equirectUv(rotateY(dir, frame.env.z)), 0.0).rgb * frame.env.y;
    }
    outColor = vec4(L, 1.0);
    outDiffuse = vec4(0.0);
}
