#version 460
// Depth-only pass from the shadow-casting directional light (see shadows.glsl).
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(push_constant) uniform Push { DrawPush draw; };
layout(location = 0) in vec3 inPosition;

void main() {
    gl_Position = frame.shadowViewProj * (draw.model * vec4(inPosition, 1.0));
}
