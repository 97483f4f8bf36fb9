#version 450
// Stage 1 of Singh's method, correlation (paper eq. 12-15; DESIGN §1):
//   Ec(u,v) = Σ_window (I1(x+i,y+j) - I2(x+u+i,y+v+j))²            (12)
//   Rc = exp(-k·Ec)                                                (13)
//   Ucc = Σ Rc·(u,v) / Σ Rc                                        (14)
//   Scc = Σ Rc·((u,v)-Ucc)((u,v)-Ucc)ᵀ / Σ Rc                      (15)
// Mirrors flow::cpu::correlate operation by operation (same sums in the same order).
//
// Speed. lavapipe runs eight invocations per SIMD instruction, but it turns every
// read into a gather of eight lanes and every write of a buffer into a loop over
// them (gpu/kernel.h's Binding), while arithmetic on registers costs one
// instruction for all eight. So each invocation owns a block of kBlock pixels of a row and walks
// down a strip of rows, holding both frames' neighbourhoods in registers: a step
// reads one new row of each frame (about four values per pixel) and everything else
// is arithmetic on what it already holds.
//  - Eq. 12 sums the window by columns first: the column sums of a displacement
//    serve the 2n+1 pixels of the block they overlap.
//  - All (2N+1)² energies of the block stay in registers, so min Ec is known before
//    the first response: responses are exp(-k (Ec - min Ec)), the common factor that
//    eq. 14-15 divide out and that keeps exp from underflowing for a large k.
//  - Eq. 14-15 accumulate Σ Rc per search column and per search row; the moments
//    in u and in v follow from those at the end, and only Σ Rc·u·v needs a sum over
//    every displacement.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"
#include "flow_strip.glsl"

layout(local_size_x = kStripGroup) in;
// Inputs as texel buffers (gpu/kernel.h's Binding says why): the band-passes R32,
// the prior flow R32G32.
layout(binding = 0) uniform samplerBuffer bp1;
layout(binding = 1) uniform samplerBuffer bp2;
layout(binding = 2) uniform samplerBuffer prior;
layout(std430, binding = 3) writeonly buffer Ucc { vec2 ucc[]; };
layout(std430, binding = 4) writeonly buffer Scc { vec4 scc[]; };  // (sxx, sxy, syy, 0)
layout(push_constant) uniform Push { CorrelatePush p; };
// Window and search half-sizes (FlowParams n, N) and the block width, as
// specialisation constants: every loop below has constant bounds and unrolls, so
// every array index is a constant and the arrays live in registers.
layout(constant_id = 0) const int kWindow = 1;
layout(constant_id = 1) const int kSearch = 4;
layout(constant_id = 2) const int kBlock = 4;

const int kSide = 2 * kWindow + 1;
const int kReach = kWindow + kSearch;
const int kSearchSide = 2 * kSearch + 1;
const int kShifts = kSearchSide * kSearchSide;
// Frame t: the window's rows and columns plus one (the relative response's
// one-pixel self-energy). Frame t+1: the window plus the search range.
const int kRows1 = kSide + 1, kCols1 = kBlock + 2 * kWindow + 1;
const int kRows2 = 2 * kReach + 1, kCols2 = kBlock + 2 * kReach;
const int kColumnSums = kBlock + 2 * kWindow;

float frame1[kRows1 * kCols1];
float frame2[kRows2 * kCols2];

// Row y of each frame into the last row of its window, replicate borders.
void loadRows(int x0, int y) {
  const int w = p.width, h = p.height;
  const int row1 = clamp(y + kWindow + 1, 0, h - 1) * w;
  [[unroll]] for (int c = 0; c < kCols1; ++c)
    frame1[(kRows1 - 1) * kCols1 + c] = texelFetch(bp1, row1 + clamp(x0 - kWindow + c, 0, w - 1)).x;
  const int row2 = clamp(y + kReach, 0, h - 1) * w;
  [[unroll]] for (int c = 0; c < kCols2; ++c)
    frame2[(kRows2 - 1) * kCols2 + c] = texelFetch(bp2, row2 + clamp(x0 - kReach + c, 0, w - 1)).x;
}

void shiftRows() {
  [[unroll]] for (int t = 0; t < (kRows1 - 1) * kCols1; ++t) frame1[t] = frame1[t + kCols1];
  [[unroll]] for (int t = 0; t < (kRows2 - 1) * kCols2; ++t) frame2[t] = frame2[t + kCols2];
}

void main() {
  const int w = p.width, h = p.height, n = kWindow, N = kSearch;
  int x0, y0, yEnd;
  if (!stripBlock(p.strips, kBlock, h, x0, y0, yEnd)) return;

  // Fill all but the last row of each window for row y0 (each step loads the last).
  [[unroll]] for (int r = 0; r < kRows1 - 1; ++r) {
    const int row = clamp(y0 - n + r, 0, h - 1) * w;
    [[unroll]] for (int c = 0; c < kCols1; ++c) frame1[r * kCols1 + c] = texelFetch(bp1, row + clamp(x0 - n + c, 0, w - 1)).x;
  }
  [[unroll]] for (int r = 0; r < kRows2 - 1; ++r) {
    const int row = clamp(y0 - kReach + r, 0, h - 1) * w;
    [[unroll]] for (int c = 0; c < kCols2; ++c) frame2[r * kCols2 + c] = texelFetch(bp2, row + clamp(x0 - kReach + c, 0, w - 1)).x;
  }

  for (int y = y0; y < yEnd; ++y) {
    loadRows(x0, y);

    // Eq. 13's k per pixel: fixed, or relative to the window's own SSD at a
    // one-pixel shift (mean of x and y), the rise a match one pixel off the peak shows.
    float k[kBlock];
    [[unroll]] for (int b = 0; b < kBlock; ++b) {
      k[b] = p.k;
      if (p.response == kResponseRelative) {
        precise float selfEnergy = 0.0;
        [[unroll]] for (int j = 0; j < kSide; ++j) {
          [[unroll]] for (int i = 0; i < kSide; ++i) {
            const float c = frame1[j * kCols1 + b + i];
            precise float dx = c - frame1[j * kCols1 + b + i + 1];
            precise float dy = c - frame1[(j + 1) * kCols1 + b + i];
            selfEnergy += dx * dx + dy * dy;
          }
        }
        precise float relative = p.kappa / max(0.5 * selfEnergy + p.noiseEnergy, kEnergyFloor);
        k[b] = relative;
      }
    }

    // Eq. 12 for every displacement, v outer and u inner, and the least energy.
    float energy[kShifts * kBlock];
    float eMin[kBlock];
    [[unroll]] for (int b = 0; b < kBlock; ++b) eMin[b] = kHugeEnergy;
    [[unroll]] for (int v = 0; v < kSearchSide; ++v) {
      [[unroll]] for (int u = 0; u < kSearchSide; ++u) {
        float column[kColumnSums];
        [[unroll]] for (int c = 0; c < kColumnSums; ++c) {
          precise float acc = 0.0;
          [[unroll]] for (int j = 0; j < kSide; ++j) {
            precise float d = frame1[j * kCols1 + c] - frame2[(v + j) * kCols2 + c + u];
            acc += d * d;
          }
          column[c] = acc;
        }
        [[unroll]] for (int b = 0; b < kBlock; ++b) {
          precise float e = 0.0;
          [[unroll]] for (int i = 0; i < kSide; ++i) e += column[b + i];
          energy[(v * kSearchSide + u) * kBlock + b] = e;
          eMin[b] = min(eMin[b], e);
        }
      }
    }
    if (p.response == kResponseSingh) {
      [[unroll]] for (int b = 0; b < kBlock; ++b) {
        precise float singh = kSinghLogResponse / max(eMin[b], kEnergyFloor);
        k[b] = singh;
      }
    }

    // Eq. 13-15: Σ Rc per search column (over v) and per search row (over u), and
    // Σ Rc·u·v, which has no such shortcut.
    float byColumn[kSearchSide * kBlock], byRow[kSearchSide * kBlock];
    precise float suv[kBlock];
    [[unroll]] for (int t = 0; t < kSearchSide * kBlock; ++t) {
      byColumn[t] = 0.0;
      byRow[t] = 0.0;
    }
    [[unroll]] for (int b = 0; b < kBlock; ++b) suv[b] = 0.0;
    [[unroll]] for (int v = 0; v < kSearchSide; ++v) {
      [[unroll]] for (int u = 0; u < kSearchSide; ++u) {
        const float uv = float((u - N) * (v - N));
        [[unroll]] for (int b = 0; b < kBlock; ++b) {
          precise float exponent = k[b] * (energy[(v * kSearchSide + u) * kBlock + b] - eMin[b]);
          precise float r = flowExp(-exponent);
          byColumn[u * kBlock + b] += r;
          byRow[v * kBlock + b] += r;
          if (u != N && v != N) suv[b] += r * uv;
        }
      }
    }

    [[unroll]] for (int b = 0; b < kBlock; ++b) {
      const int x = x0 + b;
      if (x >= w) break;
      precise float sr = 0.0, su = 0.0, suu = 0.0, sv = 0.0, svv = 0.0;
      [[unroll]] for (int t = 0; t < kSearchSide; ++t) {
        const float f = float(t - N);
        sr += byColumn[t * kBlock + b];
        su += f * byColumn[t * kBlock + b];
        suu += (f * f) * byColumn[t * kBlock + b];
        sv += f * byRow[t * kBlock + b];
        svv += (f * f) * byRow[t * kBlock + b];
      }
      precise float mu = su / sr, mv = sv / sr;
      const int index = y * w + x;
      precise vec2 flow = vec2(mu, mv);
      if (p.hasPrior != 0) flow = texelFetch(prior, index).xy + vec2(mu, mv);
      ucc[index] = flow;
      precise float sxx = max(suu / sr - mu * mu, 0.0);
      precise float sxy = suv[b] / sr - mu * mv;
      precise float syy = max(svv / sr - mv * mv, 0.0);
      scc[index] = vec4(sxx, sxy, syy, 0.0);
    }
    shiftRows();
  }
}
