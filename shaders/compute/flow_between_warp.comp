#version 450
// A chained flow's start (FlowRequest::via) and its first warp: the flow F → T from
// the anchor's flows to F and to T (flow_between.comp), and frame T warped by it
// (flow_warp.comp), in one dispatch, each value as those two give it. The start is
// also written: it is stage 1's prior. One dispatch and one gather of the flow fewer
// than the two kernels on lavapipe.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"
#include "flow_between.glsl"
#include "flow_warp.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(binding = 0) uniform samplerBuffer toFrom;  // R32G32
layout(binding = 1) uniform samplerBuffer toTo;    // R32G32
layout(binding = 2) uniform samplerBuffer src;     // R32
layout(std430, binding = 3) writeonly buffer Start { vec2 start[]; };
layout(std430, binding = 4) writeonly buffer Warped { float warped[]; };
layout(push_constant) uniform Push { WarpPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int index = xy.y * p.width + xy.x;
  const vec2 u = betweenAt(toFrom, toTo, p.width, p.height, xy);
  start[index] = u;
  warped[index] = warpedAt(src, p.width, p.height, xy, u);
}
