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
layout(std430, binding = 0) readonly buffer ToFrom { float toFrom[]; };
layout(std430, binding = 1) readonly buffer ToTo { float toTo[]; };
layout(std430, binding = 2) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { WarpPush p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int index = xy.y * p.width + xy.x;
  precise float sx = float(xy.x) - toFrom[2 * index];
  precise float sy = float(xy.y) - toFrom[2 * index + 1];
  precise float fromU, fromV, toU, toV;
  FLOW_BILINEAR(toFrom, p.width, p.height, 2, 0, sx, sy, fromU);
  FLOW_BILINEAR(toFrom, p.width, p.height, 2, 1, sx, sy, fromV);
  FLOW_BILINEAR(toTo, p.width, p.height, 2, 0, sx, sy, toU);
  FLOW_BILINEAR(toTo, p.width, p.height, 2, 1, sx, sy, toV);
  precise float u = toU - fromU;
  precise float v = toV - fromV;
  dst[2 * index] = u;
  dst[2 * index + 1] = v;
}
