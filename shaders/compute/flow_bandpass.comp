#version 450
// Band-pass, one separable Gaussian pass (paper §4.2.1; DESIGN §1):
// out = G*src along one axis, or minuend - G*src for the final difference BP = L1 - L2.
// Mirrors flow::cpu::bandpassPass; `precise` keeps the CPU's rounding order.
//
// Speed: each invocation walks a strip of kBandStrip pixels along the pass's axis with
// the 2r+1 taps in registers, reading one new pixel per step instead of 2r+1 (on
// lavapipe every storage-buffer read is a per-lane gather).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, binding = 2) readonly buffer Minuend { float minuend[]; };
layout(push_constant) uniform Push { BandpassPush p; };
// The radius (FlowParams::radius) as a specialisation constant: the taps unroll.
layout(constant_id = 0) const int kRadius = 3;
const int kTaps = 2 * kRadius + 1;

void main() {
  const int w = p.width, h = p.height;
  const bool alongRows = p.direction == 0;
  // Along rows: invocation (strip, y) covers x = strip·kBandStrip …; along columns: (x, strip).
  const int strip = int(alongRows ? gl_GlobalInvocationID.x : gl_GlobalInvocationID.y);
  const int across = int(alongRows ? gl_GlobalInvocationID.y : gl_GlobalInvocationID.x);
  const int length = alongRows ? w : h;
  if (across >= (alongRows ? h : w) || strip * kBandStrip >= length) return;
  const int start = strip * kBandStrip;
  // Pixel i along the axis, replicate border.
#define AT(i) src[alongRows ? across * w + clamp(i, 0, w - 1) : clamp(i, 0, h - 1) * w + across]

  float taps[kTaps];
  [[unroll]] for (int t = 1; t < kTaps; ++t) taps[t] = AT(start - kRadius + t - 1);
  [[unroll]] for (int s = 0; s < kBandStrip; ++s) {
    const int at = start + s;
    if (at >= length) return;
    [[unroll]] for (int t = 0; t + 1 < kTaps; ++t) taps[t] = taps[t + 1];
    taps[kTaps - 1] = AT(at + kRadius);
    precise float sum = 0.0;
    [[unroll]] for (int t = 0; t < kTaps; ++t) sum += p.weights[abs(t - kRadius)] * taps[t];
    const int index = alongRows ? across * w + at : at * w + across;
    precise float result = p.subtract != 0 ? minuend[index] - sum : sum;
    dst[index] = result;
  }
#undef AT
}
