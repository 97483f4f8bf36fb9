// Shared by the C++ flow backend and the flow compute shaders: workgroup sizes, push
// constant layouts and constants. Both sides see the same bytes (std430 push
// constants of 4-byte scalars), so a field added here is added everywhere at once.
#ifndef FACSIMILE_FLOW_SHARED_H
#define FACSIMILE_FLOW_SHARED_H

#ifdef __cplusplus
#include <cstdint>
namespace facsimile::flow::shader {
using uint = uint32_t;
#define FS_CONST constexpr
#else
#define FS_CONST const
#endif

// 2D workgroup: 16×16 invocations, one pixel each.
FS_CONST uint kGroupX = 16;
FS_CONST uint kGroupY = 16;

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
  int radius;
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
  int n;
  int search;
  int response;
  float k;
  float kappa;
  float noiseEnergy;  // Response::Relative: energy of pure noise, added to the spread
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

#ifdef __cplusplus
}  // namespace facsimile::flow::shader
#endif
#undef FS_CONST
#endif
