#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(push_constant) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv0;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec4 outTangent;
layout(location = 3) out vec2 outUv0;
layout(location = 4) out vec2 outUv1;
layout(location = 5) out vec4 outColor;

void main() {
    vec4 world = draw.model * vec4(inPosition, 1.0);
    mat3 normalMatrix = mat3(draw.normalCol[0].xyz, draw.normalCol[1].xyz, draw.normalCol[2].xyz);
    outWorldPos = world.xyz;
    outNormal = normalMatrix * inNormal;
    outTangent = vec4(mat3(draw.model) * inTangent.xyz, inTangent.w);
    outUv0 = inUv0;
    outUv1 = inUv1;
    outColor = inColor;
    gl_Position = frame.viewProj * world;
}
