// Shared by the C++ flow backend and the flow compute shaders: workgroup sizes, push
// constant layouts and constants. Both sides see the same bytes (std430 push
// constants of 4-byte scalars), so a field added here is added everywhere at once.
#ifndef FACSIMILE_FLOW_SHARED_H
#define FACSIMILE_FLOW_SHARED_H

#ifdef __cplusplus
#include <cmath>
#include <algorithm>
#include <bit>
#include <cstdint>
namespace facsimile::flow::shader {
using std::max;
using std::min;
using uint = uint32_t;
using std::floor;
#define FS_BITS_TO_FLOAT(bits) std::bit_cast<float>(static_cast<int32_t>(bits))
#define FS_CONST constexpr
#define FS_INLINE inline
#define FS_PRECISE
#else
#define FS_CONST const
#define FS_INLINE
#define FS_PRECISE precise
#define FS_BITS_TO_FLOAT(bits) intBitsToFloat(bits)
#endif

// The per-pixel stages (warp, upsample): workgroups of 16×4 invocations, one pixel
// each (on lavapipe at 440×330, 16×4 measured ~15% faster than 16×16 and no slower
// than 8×8 or 32×2).
FS_CONST uint kGroupX = 16;
FS_CONST uint kGroupY = 4;

// The block stages (band-pass, pyramid, stage 1, stage 2): each invocation owns a
// block of columns of one strip of rows and sweeps down it (the shaders say why).
// Invocations are numbered along the dispatch (flow_strip.glsl) and take the blocks
// strip by strip, so a SIMD batch (8 lanes, one workgroup on a 256-bit lavapipe) is
// full whatever a level's width; the strips are as even as the height allows and as
// many as a level needs to give every thread work (flow/strip_layout.h). lavapipe
// hands each thread one contiguous run of workgroups: equal blocks make equal runs.
FS_CONST uint kStripGroup = 8;
struct StripLayout {
  int columns;  // blocks across the level
  int strips;
  int rows;  // rows a strip has (the last may have fewer)
};
// Stage 2: kPropagateBlock columns a block, up to kMaxFused Jacobi steps a dispatch
// (flow_propagate.comp), strips of at most kPropagateRows rows.
FS_CONST uint kPropagateBlock = 16;
FS_CONST uint kPropagateRows = 64;
FS_CONST int kMaxFused = 3;
// Band-pass (flow_bandpass.comp).
FS_CONST uint kBandBlock = 16;
FS_CONST uint kBandRows = 64;
// Pyramid (flow_downsample.comp), in output pixels.
FS_CONST uint kDownsampleBlock = 8;
FS_CONST uint kDownsampleRows = 32;
// Stage 1: correlateBlock() pixels a block (flow_correlate.comp).
FS_CONST uint kCorrelateRows = 32;
// Above any real SSD (49 px × (2·255)² ≈ 1.3e7): the minimum's start.
FS_CONST float kHugeEnergy = 1e30;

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

// One Gaussian low-pass, along rows then columns: out = G*src, or, with
// `subtract`, out = minuend - G*src (the band-pass difference of §4.2.1), at the
// pixels of a region of a level; src and minuend hold the whole level, whose edges
// the taps clamp to, and dst the whole level or, with `dstIsRegion`, the region alone.
struct BandpassPush {
  StripLayout strips;  // over the region
  int width;  // the whole level
  int height;
  int regionX;
  int regionY;
  int regionWidth;
  int regionHeight;
  int dstIsRegion;
  int subtract;
  float weights[8];  // weights[|i|], i = -radius..radius
};

// 2× decimation with a 5×5 binomial low-pass (pyramid levels).
struct DownsamplePush {
  StripLayout strips;
  int srcWidth;
  int srcHeight;
  int dstWidth;
  int dstHeight;
};

// dst(x) = src(x + U(x)), bilinear, replicate borders; also the flow between two
// flows out of one frame (flow_between.comp).
struct WarpPush {
  int width;
  int height;
};

// Stage 1, eq. 12-15.
struct CorrelatePush {
  StripLayout strips;
  int width;
  int height;
  int response;
  float k;
  float kappa;
  float noiseEnergy;  // Response::Relative: energy of pure noise, added to the self-energy
  int hasPrior;  // add the prior flow (coarse-to-fine / warping) to the residual mean
};

// Stage 2, eq. 16-21: the Jacobi steps of one dispatch.
struct PropagatePush {
  StripLayout strips;
  int width;
  int height;
  float eps;
  int writeCovariance;  // the level's last step: also write the combined covariance
  float maskScale;  // Table 1's weights (1 2 1)ᵀ(1 2 1) less the centre or not: 1 / their sum
};

// Coarse flow → fine flow: bilinear at (x/2 + offsetX, y/2 + offsetY), times 2. The
// offset (coarse pixels) places a fine level's region of interest in a coarse level
// that covers more of the frame (flow/roi.h); 0 elsewhere.
struct UpsamplePush {
  int srcWidth;
  int srcHeight;
  int dstWidth;
  int dstHeight;
  float offsetX;
  float offsetY;
};

// Pixels per invocation of stage 1: the block's (2N+1)² energies are held in
// registers, so wide searches take narrower blocks. A wider block shares each
// column sum of eq. 12 among more pixels, but its unrolled shader is longer, and
// lavapipe compiles it when the pipeline is made. At N = 2 (the facsimile preset) on
// the 2-core VM, 16 pixels against 8: stage 1 0.3 ms a tracked frame faster (5.1
// against 5.4, ~1% of the frame), its pipeline 2.3 s slower to make (`flow A B`
// 3.8-4.1 s against 1.5-1.7, docs/performance.md); 4 pixels: 1.3 s, but stage 1 40%
// slower. The block changes which invocation sums a pixel, not the sums: the flows
// are bit-identical.
FS_INLINE int correlateBlock(int search) { return (2 * search + 1) * (2 * search + 1) <= 25 ? 8 : 4; }

// log2(e): stage 1 takes its responses exp(-k·ΔE) as 2^(-k·log2(e)·ΔE) (flowExp2).
FS_CONST float kLog2E = 1.44269504f;

// 2^x for x ≤ 0, the responses of eq. 13, written once for both backends out of
// operations IEEE rounds exactly (add, multiply, floor; the C++ build and `precise`
// forbid contraction), so the CPU and the GPU get the same bits. A libm or GLSL exp
// may differ by an ulp, and at ill-conditioned pixels stage 2 and the pyramid
// amplify that past 1e-3 px. x = m + f with m the nearest integer (f = x - m is
// exact), a degree-5 Taylor polynomial of 2^f = e^(f ln2) on |f| ≤ 1/2 (relative
// error below 3.3e-6: the responses only weight the search's displacements in
// eq. 14-15), then p·2^m with 2^m built from its exponent bits: x ≥ -100 keeps m,
// and p·2^m, within the normal range, where ldexp would cost lavapipe a dozen
// instructions more. Stage 1 spends most of its arithmetic here, 25 responses a
// pixel: against e^x by a Cody–Waite split of ln2 and a degree-6 polynomial this
// saves the reduction's two products, two terms and the scaling by log2(e), which
// the caller folds into its k once per pixel.
FS_INLINE float flowExp2(float x) {
  FS_PRECISE float a = max(x, -100.0f);
  FS_PRECISE float m = floor(a + 0.5f);
  FS_PRECISE float f = a - m;
  FS_PRECISE float p =
      1.0f + f * (0.69314718f + f * (0.24022651f + f * (0.055504109f + f * (0.0096181291f + f * 0.0013333558f))));
  return p * FS_BITS_TO_FLOAT((int(m) + 127) << 23);
}

#ifdef __cplusplus
}  // namespace facsimile::flow::shader
#endif
#undef FS_CONST
#undef FS_INLINE
#undef FS_PRECISE
#undef FS_BITS_TO_FLOAT
#endif
