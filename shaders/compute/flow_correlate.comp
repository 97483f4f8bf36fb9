#version 450
// Stage 1 of Singh's method, correlation (paper eq. 12-15; DESIGN §1):
//   Ec(u,v) = Σ_window (I1(x+i,y+j) - I2(x+u+i,y+v+j))²            (12)
//   Rc = exp(-k·Ec)                                                (13)
//   Ucc = Σ Rc·(u,v) / Σ Rc                                        (14)
//   Scc = Σ Rc·((u,v)-Ucc)((u,v)-Ucc)ᵀ / Σ Rc                      (15)
// Mirrors flow::cpu::correlate operation by operation (same sums in the same order).
//
// Speed, where lavapipe runs eight invocations per SIMD instruction:
//  - both frames' tiles, with the window and search halo, are staged in shared memory
//    once per workgroup;
//  - each invocation handles a vertical strip of kCorrelateStrip pixels: for each
//    displacement it sums the window's rows once (Σ_i d²) and each pixel adds 2n+1 of
//    them, instead of (2n+1)² terms per pixel;
//  - eq. 14-15 accumulate in one pass over the displacements with a running minimum
//    of Ec (responses exp(-k (Ec - min Ec)), sums rescaled when the minimum drops),
//    and responses below exp(-30) of the best are not summed.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flow_shared.h"

layout(local_size_x = kCorrelateGroupX, local_size_y = kCorrelateGroupY) in;
layout(std430, binding = 0) readonly buffer Bp1 { float bp1[]; };
layout(std430, binding = 1) readonly buffer Bp2 { float bp2[]; };
layout(std430, binding = 2) readonly buffer Prior { float prior[]; };
layout(std430, binding = 3) writeonly buffer Ucc { float ucc[]; };
layout(std430, binding = 4) writeonly buffer Scc { vec4 scc[]; };  // (sxx, sxy, syy, 0)
layout(push_constant) uniform Push { CorrelatePush p; };
// Window and search half-sizes (FlowParams n, N) as specialisation constants,
// so that the loops over the window have constant bounds and unroll into registers.
layout(constant_id = 0) const int kWindow = 1;
layout(constant_id = 1) const int kSearch = 4;

const int kSide = 2 * kWindow + 1;
const int kStrip = int(kCorrelateStrip);
const int kRows = kStrip + 2 * kWindow;  // window rows a strip touches
const int kSpan = 2 * (kWindow + kSearch) + 1;  // columns of frame t+1 a search row touches
const int kBlockW = int(kCorrelateGroupX);
const int kBlockH = int(kCorrelateGroupY) * kStrip;
// Frame t needs the window plus one pixel (the self-energy of the relative
// response); frame t+1 needs the window plus the search range.
const int kHalo1 = kWindow + 1;
const int kHalo2 = kWindow + kSearch;
const int kTile1W = kBlockW + 2 * kHalo1, kTile1H = kBlockH + 2 * kHalo1;
const int kTile2W = kBlockW + 2 * kHalo2, kTile2H = kBlockH + 2 * kHalo2;
shared float tile1[kTile1W * kTile1H];
shared float tile2[kTile2W * kTile2H];

void main() {
  const int w = p.width, h = p.height, n = kWindow, N = kSearch;
  const ivec2 origin = ivec2(gl_WorkGroupID.xy) * ivec2(kBlockW, kBlockH);
  const int local = int(gl_LocalInvocationIndex);
  const int threads = int(kCorrelateGroupX * kCorrelateGroupY);

  // Tile position t holds image pixel clamp(origin + t - halo): reading the tile at
  // x + offset - origin + halo is reading the image at clamp(x + offset), the CPU's
  // replicate border, with no clamp in the inner loops.
  for (int t = local; t < kTile1W * kTile1H; t += threads) {
    const int sx = clamp(origin.x + t % kTile1W - kHalo1, 0, w - 1);
    const int sy = clamp(origin.y + t / kTile1W - kHalo1, 0, h - 1);
    tile1[t] = bp1[sy * w + sx];
  }
  for (int t = local; t < kTile2W * kTile2H; t += threads) {
    const int sx = clamp(origin.x + t % kTile2W - kHalo2, 0, w - 1);
    const int sy = clamp(origin.y + t / kTile2W - kHalo2, 0, h - 1);
    tile2[t] = bp2[sy * w + sx];
  }
  barrier();

  const int lx = int(gl_LocalInvocationID.x), ly = int(gl_LocalInvocationID.y) * kStrip;
  const int x = origin.x + lx, y0 = origin.y + ly;
  if (x >= w || y0 >= h) return;

  // Frame t's window rows for the whole strip, in registers.
  float window[kRows * kSide];
  [[unroll]] for (int r = 0; r < kRows; ++r)
    [[unroll]] for (int i = 0; i < kSide; ++i)
      window[r * kSide + i] = tile1[(ly + r - n + kHalo1) * kTile1W + lx + i - n + kHalo1];

  // Eq. 13's k per pixel: fixed, or relative to the window's own SSD at a one-pixel
  // shift (mean of x and y), the rise a match one pixel off the peak would show.
  float k[kStrip];
  [[unroll]] for (int s = 0; s < kStrip; ++s) {
    k[s] = p.k;
    if (p.response == kResponseRelative) {
      precise float selfEnergy = 0.0;
      [[unroll]] for (int j = -n; j <= n; ++j) {
        const int row = (ly + s + j + kHalo1) * kTile1W + lx + kHalo1;
        [[unroll]] for (int i = -n; i <= n; ++i) {
          const float c = tile1[row + i];
          precise float dx = c - tile1[row + i + 1];
          precise float dy = c - tile1[row + kTile1W + i];
          selfEnergy += dx * dx + dy * dy;
        }
      }
      precise float relative = p.kappa / max(0.5 * selfEnergy + p.noiseEnergy, kEnergyFloor);
      k[s] = relative;
    }
  }

  float eMin[kStrip], sr[kStrip], su[kStrip], sv[kStrip], suu[kStrip], suv[kStrip], svv[kStrip];
  // Singh's k needs min Ec before any response: one extra pass over the energies.
  for (int pass = (p.response == kResponseSingh ? 0 : 1); pass < 2; ++pass) {
    [[unroll]] for (int s = 0; s < kStrip; ++s) {
      sr[s] = 0.0;
      su[s] = 0.0;
      sv[s] = 0.0;
      suu[s] = 0.0;
      suv[s] = 0.0;
      svv[s] = 0.0;
    }
    [[unroll]] for (int s = 0; s < kStrip; ++s) eMin[s] = kHugeEnergy;
    for (int v = -N; v <= N; ++v) {
      // Frame t+1's rows for this search row, every column any displacement u needs.
      float rows[kRows * kSpan];
      const int base = (ly - n + v + kHalo2) * kTile2W + lx - n - N + kHalo2;
      [[unroll]] for (int r = 0; r < kRows; ++r)
        [[unroll]] for (int c = 0; c < kSpan; ++c) rows[r * kSpan + c] = tile2[base + r * kTile2W + c];
      [[unroll]] for (int u = -N; u <= N; ++u) {
        // Eq. 12 by rows: rowSum[r] = Σ_i d² of window row r, then Ec = Σ_j rowSum.
        float rowSum[kRows];
        [[unroll]] for (int r = 0; r < kRows; ++r) {
          precise float acc = 0.0;
          [[unroll]] for (int i = 0; i < kSide; ++i) {
            precise float d = window[r * kSide + i] - rows[r * kSpan + u + N + i];
            acc += d * d;
          }
          rowSum[r] = acc;
        }
        const float fu = float(u), fv = float(v);
        [[unroll]] for (int s = 0; s < kStrip; ++s) {
          precise float e = 0.0;
          [[unroll]] for (int j = 0; j < kSide; ++j) e += rowSum[s + j];
          if (pass == 0) {
            eMin[s] = min(eMin[s], e);
            continue;
          }
          // Running minimum: the first displacement rescales sums that are still zero.
          if (e < eMin[s]) {
            precise float scale = flowExp(-k[s] * (eMin[s] - e));
            sr[s] *= scale;
            su[s] *= scale;
            sv[s] *= scale;
            suu[s] *= scale;
            suv[s] *= scale;
            svv[s] *= scale;
            eMin[s] = e;
          }
          precise float exponent = k[s] * (e - eMin[s]);
          if (exponent < kNegligibleExponent) {
            precise float r = flowExp(-exponent);
            sr[s] += r;
            su[s] += r * fu;
            sv[s] += r * fv;
            suu[s] += (r * fu) * fu;
            suv[s] += (r * fu) * fv;
            svv[s] += (r * fv) * fv;
          }
        }
      }
    }
    if (pass == 0) {
      [[unroll]] for (int s = 0; s < kStrip; ++s) {
        precise float singh = kSinghLogResponse / max(eMin[s], kEnergyFloor);
        k[s] = singh;
      }
    }
  }

  [[unroll]] for (int s = 0; s < kStrip; ++s) {
    const int y = y0 + s;
    if (y >= h) break;
    precise float mu = su[s] / sr[s], mv = sv[s] / sr[s];
    const int index = y * w + x;
    precise float outU = p.hasPrior != 0 ? prior[2 * index] + mu : mu;
    precise float outV = p.hasPrior != 0 ? prior[2 * index + 1] + mv : mv;
    ucc[2 * index] = outU;
    ucc[2 * index + 1] = outV;
    precise float sxx = max(suu[s] / sr[s] - mu * mu, 0.0);
    precise float sxy = suv[s] / sr[s] - mu * mv;
    precise float syy = max(svv[s] / sr[s] - mv * mv, 0.0);
    scc[index] = vec4(sxx, sxy, syy, 0.0);
  }
}
