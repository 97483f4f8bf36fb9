#version 450
// The flow F → T from two flows out of one frame (flow_between.glsl): a track's
// anchor flows to frames t-1 and t start its flow t-1 → t (FlowRequest::via).
// Mirrors flow::cpu::flowBetween.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"
#include "flow_between.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(binding = 0) uniform samplerBuffer toFrom;  // R32G32
layout(binding = 1) uniform samplerBuffer toTo;    // R32G32
layout(std430, binding = 2) writeonly buffer Dst { vec2 dst[]; };
layout(push_constant) uniform Push { WarpPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  dst[xy.y * p.width + xy.x] = betweenAt(toFrom, toTo, p.width, p.height, xy);
}
