#version 450
// Stage 1 of Singh's method, correlation (paper eq. 12-15; DESIGN §1):
//   Ec(u,v) = Σ_window (I1(x+i,y+j) - I2(x+u+i,y+v+j))²            (12)
//   Rc = exp(-k·Ec)                                                (13)
//   Ucc = Σ Rc·(u,v) / Σ Rc                                        (14)
//   Scc = Σ Rc·((u,v)-Ucc)((u,v)-Ucc)ᵀ / Σ Rc                      (15)
// Mirrors flow::cpu::correlate operation by operation.
//
// Speed: both frames' tiles (with the window and search halo) are staged in shared
// memory once per workgroup; each invocation then holds its window of frame t and,
// per search row, the rows of frame t+1 it needs in registers, so each value is
// loaded once rather than once per displacement. Eq. 14-15 accumulate in one pass
// with a running minimum of Ec (the responses rescaled when it drops): no per-pixel
// array of (2N+1)² energies.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Bp1 { float bp1[]; };
layout(std430, binding = 1) readonly buffer Bp2 { float bp2[]; };
layout(std430, binding = 2) readonly buffer Prior { float prior[]; };
layout(std430, binding = 3) writeonly buffer Ucc { float ucc[]; };
layout(std430, binding = 4) writeonly buffer Scc { float scc[]; };
layout(push_constant) uniform Push { CorrelatePush p; };
// Window and search half-sizes as specialisation constants (equal to p.n, p.search),
// so that the energy loops have constant bounds and unroll.
layout(constant_id = 0) const int kWindow = 1;
layout(constant_id = 1) const int kSearch = 4;
const int kSide = 2 * kWindow + 1;
const int kSpan = 2 * (kWindow + kSearch) + 1;

// Frame t needs the window plus one pixel (for the self-energy of the relative
// response); frame t+1 needs the window plus the search range.
const int kTile1 = int(kGroupX) + 2 * (kMaxN + 1);
const int kTile2 = int(kGroupX) + 2 * (kMaxN + kMaxSearch);
shared float tile1[kTile1 * kTile1];
shared float tile2[kTile2 * kTile2];

void main() {
  const int n = kWindow, N = kSearch, w = p.width, h = p.height;
  const ivec2 origin = ivec2(gl_WorkGroupID.xy) * ivec2(kGroupX, kGroupY);
  const int local = int(gl_LocalInvocationIndex);
  const int threads = int(kGroupX * kGroupY);

  // Stage the tiles with replicate borders (the clamps the CPU applies per access).
  const int halo1 = n + 1, side1 = int(kGroupX) + 2 * halo1;
  for (int t = local; t < side1 * side1; t += threads) {
    const int tx = t % side1, ty = t / side1;
    const int sx = clamp(origin.x + tx - halo1, 0, w - 1), sy = clamp(origin.y + ty - halo1, 0, h - 1);
    tile1[ty * kTile1 + tx] = bp1[sy * w + sx];
  }
  const int halo2 = n + N, side2 = int(kGroupX) + 2 * halo2;
  for (int t = local; t < side2 * side2; t += threads) {
    const int tx = t % side2, ty = t / side2;
    const int sx = clamp(origin.x + tx - halo2, 0, w - 1), sy = clamp(origin.y + ty - halo2, 0, h - 1);
    tile2[ty * kTile2 + tx] = bp2[sy * w + sx];
  }
  barrier();

  const ivec2 xy = origin + ivec2(gl_LocalInvocationID.xy);
  if (xy.x >= w || xy.y >= h) return;
  // Tile position t holds image pixel clamp(origin + t - halo), so reading the tile at
  // x + offset - origin + halo is reading the image at clamp(x + offset): the CPU's
  // replicate border, without a clamp in the inner loops.
  const ivec2 l1 = ivec2(gl_LocalInvocationID.xy) + halo1;
  const ivec2 l2 = ivec2(gl_LocalInvocationID.xy) + halo2;

  precise float k = p.k;
  if (p.response == kResponseRelative) {
    precise float selfEnergy = 0.0;
    for (int j = -n; j <= n; ++j) {
      const int row = (l1.y + j) * kTile1 + l1.x;
      for (int i = -n; i <= n; ++i) {
        const float c = tile1[row + i];
        precise float dx = c - tile1[row + i + 1];
        precise float dy = c - tile1[row + kTile1 + i];
        selfEnergy += dx * dx + dy * dy;
      }
    }
    k = p.kappa / max(0.5 * selfEnergy + p.noiseEnergy, kEnergyFloor);
  }

  // Frame t's window, loaded once into registers (loops over constants unroll).
  float window[kSide * kSide];
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) window[j * kSide + i] = tile1[(l1.y + j - n) * kTile1 + l1.x + i - n];

  // Singh's k needs min Ec before any response: one extra pass over the energies.
  precise float eMin = 0.0;
  for (int pass = (p.response == kResponseSingh ? 0 : 1); pass < 2; ++pass) {
    precise float sr = 0.0, su = 0.0, sv = 0.0, suu = 0.0, suv = 0.0, svv = 0.0;
    bool first = true;
    for (int v = -N; v <= N; ++v) {
      // The kSide rows of frame t+1 this search row needs, into registers.
      float rows[kSide * kSpan];
      for (int j = 0; j < kSide; ++j)
        for (int t = 0; t < kSpan; ++t) rows[j * kSpan + t] = tile2[(l2.y + v + j - n) * kTile2 + l2.x - n - N + t];
      for (int u = -N; u <= N; ++u) {
        precise float e = 0.0;
        for (int j = 0; j < kSide; ++j) {
          for (int i = 0; i < kSide; ++i) {
            precise float d = window[j * kSide + i] - rows[j * kSpan + (u + N) + i];
            e += d * d;
          }
        }
        if (pass == 0) {
          eMin = first ? e : min(eMin, e);
          first = false;
          continue;
        }
        // Running minimum: responses are exp(-k (Ec - min Ec)), rescaled when the
        // minimum drops. Eq. 14-15 divide the common factor out.
        if (first || e < eMin) {
          if (!first) {
            precise float scale = exp(-k * (eMin - e));
            sr *= scale;
            su *= scale;
            sv *= scale;
            suu *= scale;
            suv *= scale;
            svv *= scale;
          }
          eMin = e;
          first = false;
        }
        precise float r = exp(-k * (e - eMin));
        const float fu = float(u), fv = float(v);
        sr += r;
        su += r * fu;
        sv += r * fv;
        suu += (r * fu) * fu;
        suv += (r * fu) * fv;
        svv += (r * fv) * fv;
      }
    }
    if (pass == 0) {
      k = kSinghLogResponse / max(eMin, kEnergyFloor);
      continue;
    }
    precise float mu = su / sr, mv = sv / sr;
    const int index = xy.y * w + xy.x;
    precise float outU = p.hasPrior != 0 ? prior[2 * index] + mu : mu;
    precise float outV = p.hasPrior != 0 ? prior[2 * index + 1] + mv : mv;
    ucc[2 * index] = outU;
    ucc[2 * index + 1] = outV;
    precise float sxx = max(suu / sr - mu * mu, 0.0);
    precise float sxy = suv / sr - mu * mv;
    precise float syy = max(svv / sr - mv * mv, 0.0);
    scc[3 * index] = sxx;
    scc[3 * index + 1] = sxy;
    scc[3 * index + 2] = syy;
  }
}
