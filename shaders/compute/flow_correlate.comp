#version 450
// Stage 1 of Singh's method, correlation (paper eq. 12-15; DESIGN §1):
//   Ec(u,v) = Σ_window (I1(x+i,y+j) - I2(x+u+i,y+v+j))²            (12)
//   Rc = exp(-k·Ec)                                                (13)
//   Ucc = Σ Rc·(u,v) / Σ Rc                                        (14)
//   Scc = Σ Rc·((u,v)-Ucc)((u,v)-Ucc)ᵀ / Σ Rc                      (15)
// Mirrors flow::cpu::correlate operation by operation.
#extension GL_GOOGLE_include_directive : require
#include "flow_shared.h"

layout(local_size_x = kGroupX, local_size_y = kGroupY) in;
layout(std430, binding = 0) readonly buffer Bp1 { float bp1[]; };
layout(std430, binding = 1) readonly buffer Bp2 { float bp2[]; };
layout(std430, binding = 2) readonly buffer Prior { float prior[]; };
layout(std430, binding = 3) writeonly buffer Ucc { float ucc[]; };
layout(std430, binding = 4) writeonly buffer Scc { float scc[]; };
layout(push_constant) uniform Push { CorrelatePush p; };

const int kMaxSide = 2 * kMaxSearch + 1;

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= p.width || xy.y >= p.height) return;
  const int n = p.n, N = p.search, w = p.width, h = p.height;
  const int side = 2 * N + 1;

  float energy[kMaxSide * kMaxSide];
  precise float eMin = 0.0;
  precise float eSum = 0.0;
  int idx = 0;
  for (int v = -N; v <= N; ++v) {
    for (int u = -N; u <= N; ++u, ++idx) {
      precise float e = 0.0;
      for (int j = -n; j <= n; ++j) {
        const int y1 = clamp(xy.y + j, 0, h - 1), y2 = clamp(xy.y + v + j, 0, h - 1);
        for (int i = -n; i <= n; ++i) {
          precise float d = bp1[y1 * w + clamp(xy.x + i, 0, w - 1)] - bp2[y2 * w + clamp(xy.x + u + i, 0, w - 1)];
          e += d * d;
        }
      }
      energy[idx] = e;
      eMin = idx == 0 ? e : min(eMin, e);
      eSum += e;
    }
  }

  // Subtracting min Ec scales all responses alike (eq. 14-15 divide it out) and keeps
  // the best match at 1 instead of letting every exp underflow for a large k.
  precise float k = p.k;
  if (p.response == kResponseSingh) k = kSinghLogResponse / max(eMin, kEnergyFloor);
  if (p.response == kResponseRelative) k = p.kappa / max(eSum / float(side * side) - eMin + p.noiseEnergy, kEnergyFloor);

  precise float sr = 0.0, su = 0.0, sv = 0.0, suu = 0.0, suv = 0.0, svv = 0.0;
  idx = 0;
  for (int v = -N; v <= N; ++v) {
    for (int u = -N; u <= N; ++u, ++idx) {
      precise float r = exp(-k * (energy[idx] - eMin));
      const float fu = float(u), fv = float(v);
      sr += r;
      su += r * fu;
      sv += r * fv;
      suu += (r * fu) * fu;
      suv += (r * fu) * fv;
      svv += (r * fv) * fv;
    }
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
