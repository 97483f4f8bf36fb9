// Shared by the C++ flow backend and the flow compute shaders: workgroup sizes, push
// constant layouts and constants. Both sides see the same bytes (std430 push
// constants of 4-byte scalars), so a field added here is added everywhere at once.
#ifndef FACSIMILE_FLOW_SHARED_H
#define FACSIMILE_FLOW_SHARED_H

#ifdef __cplusplus
#include <cmath>
#include <algorithm>
#include <cstdint>
namespace facsimile::flow::shader {
using std::max;
using uint = uint32_t;
using std::floor;
using std::ldexp;
#define FS_CONST constexpr
#define FS_INLINE inline
#define FS_PRECISE
#else
#define FS_CONST const
#define FS_INLINE
#define FS_PRECISE precise
#endif

// The per-pixel stages: workgroups of 16×4 invocations, one pixel each (on lavapipe
// at 440×330, 16×4 measured ~15% faster than 16×16 and no slower than 8×8 or 32×2).
FS_CONST uint kGroupX = 16;
FS_CONST uint kGroupY = 4;
// Stage 2: each invocation walks down a strip of this many rows (flow_propagate.comp).
FS_CONST int kStripRows = 8;
// Band-pass: each invocation walks this many pixels along its pass's axis.
FS_CONST int kBandStrip = 16;

// Stage 1: a workgroup of 16×4 invocations, each a vertical strip of 8 pixels, so
// that a row of window sums serves all the strip's pixels (flow_correlate.comp).
FS_CONST uint kCorrelateGroupX = 16;
FS_CONST uint kCorrelateGroupY = 4;
FS_CONST uint kCorrelateStrip = 8;
// Above any real SSD (49 px × (2·255)² ≈ 1.3e7): the running minimum's start.
FS_CONST float kHugeEnergy = 1e30;
// exp(-30) ≈ 1e-13 of the best match's response: responses below are not summed.
FS_CONST float kNegligibleExponent = 30.0;

// Largest band-pass radius a push constant carries (weights[0..kMaxRadius]).
FS_CONST int kMaxRadius = 7;
// Largest correlation window and search half-sizes the shader's arrays allow.
FS_CONST int kMaxN = 3;
FS_CONST int kMaxSearch = 6;
// Guards the normalised responses against a zero energy scale (exact matches).
FS_CONST float kEnergyFloor = 1e-6;
// -ln(0.95): Singh's normalisation gives the best match a response of 0.95.
FS_CONST float kSinghLogResponse = 0.051293294;

// Response modes of stage 1 (FlowParams::Response).
FS_CONST int kResponseFixed = 0;
FS_CONST int kResponseSingh = 1;
FS_CONST int kResponseRelative = 2;

// One separable Gaussian pass: out = blur(src) along `direction`, or, with
// `subtract`, out = minuend - blur(src) (the band-pass difference of eq. §4.2.1).
struct BandpassPush {
  int width;
  int height;
  int direction;  // 0: along rows (x), 1: along columns (y)
  int subtract;
  float weights[8];  // weights[|i|], i = -radius..radius
};

// 2× decimation with a 5×5 binomial low-pass (pyramid levels).
struct DownsamplePush {
  int srcWidth;
  int srcHeight;
  int dstWidth;
  int dstHeight;
};

// dst(x) = src(x + U(x)), bilinear, replicate borders.
struct WarpPush {
  int width;
  int height;
};

// Stage 1, eq. 12-15.
struct CorrelatePush {
  int width;
  int height;
  int response;
  float k;
  float kappa;
  float noiseEnergy;  // Response::Relative: energy of pure noise, added to the self-energy
  int hasPrior;  // add the prior flow (coarse-to-fine / warping) to the residual mean
};

// Stage 2, eq. 16-21, one Jacobi iteration.
struct PropagatePush {
  int width;
  int height;
  float eps;
  int passthrough;  // K = 0: U = Ucc and covariance Scc + ε·I, no propagation
  float mask[9];  // Table 1, row-major, normalised by its own sum in the shader
};

// Coarse flow → fine flow: bilinear at (x/2, y/2), times 2.
struct UpsamplePush {
  int srcWidth;
  int srcHeight;
  int dstWidth;
  int dstHeight;
};

// exp(x) for the responses of eq. 13, written once for both backends out of
// operations IEEE rounds exactly (add, multiply, floor, ldexp; the C++ build and
// `precise` forbid contraction), so the CPU and the GPU get the same bits. A libm or
// GLSL exp may differ by an ulp, and at ill-conditioned pixels stage 2 and the
// pyramid amplify that past 1e-3 px. Cody–Waite reduction x = m·ln2 + r with a split
// ln2, then a degree-6 Taylor polynomial on |r| ≤ ln2/2 (error ≈ 1e-7, an ulp).
// Arguments below -80 are taken as -80 (e^-80 ≈ 2e-35, still a normal float).
FS_INLINE float flowExp(float x) {
  FS_PRECISE float a = max(x, -80.0f);
  FS_PRECISE float m = floor(a * 1.44269504f + 0.5f);
  FS_PRECISE float r = (a - m * 0.693145751953125f) - m * 1.428606765330187e-6f;
  FS_PRECISE float p =
      1.0f + r * (1.0f + r * (0.5f + r * (0.16666667f + r * (0.041666668f + r * (0.008333334f + r * 0.0013888889f)))));
  return ldexp(p, int(m));
}

#ifdef __cplusplus
}  // namespace facsimile::flow::shader
#endif
#undef FS_CONST
#undef FS_INLINE
#undef FS_PRECISE
#endif
