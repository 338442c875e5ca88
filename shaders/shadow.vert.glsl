#version 460
// Depth-only pass into one layer of the shadow array (shadows.glsl); the layer's projection comes from
// the draw's push constant (DrawPush::shadowLayer.x).
#extension GL_GOOGLE_include_directive : require
#include "shared_types.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(push_constant) uniform Push { DrawPush draw; };
layout(location = 0) in vec3 inPosition;

void main() {
    gl_Position = frame.shadowViewProj[draw.shadowLayer.x] * (draw.model * vec4(inPosition, 1.0));
}
