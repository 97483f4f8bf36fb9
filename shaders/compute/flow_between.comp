#version 450
// The flow F → T from two flows out of one frame A, AF = A → F and AT = A → T: at
// pixel x of F the point of A that lands there is a = x - AF(x) (to first order in
// AF's gradient), and F → T there is AT(a) - AF(a), both bilinear with replicate
// borders. A track's anchor flows to frames t-1 and t start its flow t-1 → t
// (FlowRequest::via). Mirrors flow::cpu::flowBetween.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"
#include "flow_sample.glsl"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(binding = 0) uniform samplerBuffer toFrom;  // R32G32
layout(binding = 1) uniform samplerBuffer toTo;    // R32G32
layout(std430, binding = 2) writeonly buffer Dst { vec2 dst[]; };
layout(push_constant) uniform Push { WarpPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int index = xy.y * p.width + xy.x;
  const vec2 here = texelFetch(toFrom, index).xy;
  precise float sx = float(xy.x) - here.x;
  precise float sy = float(xy.y) - here.y;
  precise vec2 between = bilinear(toTo, p.width, p.height, sx, sy).xy - bilinear(toFrom, p.width, p.height, sx, sy).xy;
  dst[index] = between;
}
