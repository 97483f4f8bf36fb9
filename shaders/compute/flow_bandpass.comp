#version 450
// Band-pass, one separable Gaussian low-pass in both directions (paper §4.2.1;
// DESIGN §1): out = G*src, or minuend - G*src for the final difference
// BP = L1 - L2. G*src is the pass along rows, then the pass along columns of its
// result, each summed over the taps -r..r in order, exactly as flow::cpu::bandpassPass
// does it twice (`precise` keeps the CPU's rounding order).
//
// A region of the level: a flow on a region of interest (flow/roi.h) needs the
// band-pass there only, and the low-pass L1 only within the radius around it. The
// taps clamp at the level's edges, never the region's, so every value computed is
// the whole level's, bit for bit.
//
// Speed: on lavapipe every read is a gather and every write a loop over the SIMD
// lanes (gpu/kernel.h's Binding), far dearer than arithmetic, so both
// passes run in one dispatch and the row pass's results never leave registers. An
// invocation owns kBandBlock columns of a strip of rows and sweeps down them: each
// step reads one new source row (kBandBlock + 2r values), blurs it along the row,
// and sums the last 2r+1 blurred rows down the column.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"
#include "flow_strip.glsl"

layout(local_size_x = kStripGroup) in;
layout(binding = 0) uniform samplerBuffer src;  // R32
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(binding = 2) uniform samplerBuffer minuend;  // R32
layout(push_constant) uniform Push { BandpassPush p; };
// The radius (FlowParams::radius) as a specialisation constant: the taps unroll.
layout(constant_id = 0) const int kRadius = 3;
const int kTaps = 2 * kRadius + 1;
const int kBlock = int(kBandBlock);

// The row pass's results for the last kTaps rows, oldest first.
float blurred[kTaps * kBlock];

// The row pass over row y (clamped) for the block's columns, into the newest slot.
void blurRow(int x0, int y) {
  const int w = p.width;
  const int row = clamp(y, 0, p.height - 1) * w;
  float taps[kBlock + 2 * kRadius];
  [[unroll]] for (int c = 0; c < kBlock + 2 * kRadius; ++c) taps[c] = texelFetch(src, row + clamp(x0 - kRadius + c, 0, w - 1)).x;
  [[unroll]] for (int b = 0; b < kBlock; ++b) {
    precise float sum = 0.0;
    [[unroll]] for (int t = 0; t < kTaps; ++t) sum += p.weights[abs(t - kRadius)] * taps[b + t];
    blurred[(kTaps - 1) * kBlock + b] = sum;
  }
}

void main() {
  const int w = p.width;
  int x0, y0, yEnd;
  if (!stripBlock(p.strips, kBlock, p.regionHeight, x0, y0, yEnd)) return;
  x0 += p.regionX;
  y0 += p.regionY;
  yEnd += p.regionY;
  const int xEnd = p.regionX + p.regionWidth;

  // Rows y0-r .. y0+r-1 into slots 0..kTaps-2; each step adds row y+r as the newest.
  [[unroll]] for (int t = 1; t < kTaps; ++t) {
    blurRow(x0, y0 - kRadius + t - 1);
    [[unroll]] for (int i = 0; i < (kTaps - 1) * kBlock; ++i) blurred[i] = blurred[i + kBlock];
  }
  for (int y = y0; y < yEnd; ++y) {
    blurRow(x0, y + kRadius);
    [[unroll]] for (int b = 0; b < kBlock; ++b) {
      precise float sum = 0.0;
      [[unroll]] for (int t = 0; t < kTaps; ++t) sum += p.weights[abs(t - kRadius)] * blurred[t * kBlock + b];
      if (x0 + b < xEnd) {
        const int index = y * w + x0 + b;
        precise float result = p.subtract != 0 ? texelFetch(minuend, index).x - sum : sum;
        dst[p.dstIsRegion != 0 ? (y - p.regionY) * p.regionWidth + x0 + b - p.regionX : index] = result;
      }
    }
    [[unroll]] for (int i = 0; i < (kTaps - 1) * kBlock; ++i) blurred[i] = blurred[i + kBlock];
  }
}
