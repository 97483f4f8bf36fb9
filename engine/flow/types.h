// The data the flow stages pass between them, identical for both backends.
#pragma once

#include "core/image.h"

namespace facsimile::flow {

// Covariances are stored as (sxx, sxy, syy, 0): four channels so that a shader reads
// one as a single R32G32B32A32 texel and writes it with a single 16-byte access (on
// lavapipe every access is a gather or a per-lane loop: three of them cost stage 2 a
// fifth of its time).
constexpr int kCovarianceChannels = 4;

// Stage 1 output (eq. 14-15): Ucc as (u,v) and Scc as (sxx, sxy, syy, 0) per pixel.
struct Correlation {
  ImageF ucc;  // 2 channels, px
  ImageF scc;  // kCovarianceChannels, px²
};

// Final flow U (eq. 21) with its covariance (Scc⁻¹ + Sn⁻¹)⁻¹, the uncertainty later
// stages weight region fits by. The flow maps frame t to frame t+1: I1(x) ≈ I2(x + U(x)).
struct FlowField {
  ImageF flow;        // 2 channels, px
  ImageF covariance;  // kCovarianceChannels (sxx, sxy, syy, 0), px²
};

// Intermediate results at full resolution, for stage-by-stage parity checks.
struct FlowTrace {
  ImageF bandpass1;         // band-passed frame t
  ImageF bandpass2;         // band-passed frame t+1
  Correlation correlation;  // last stage-1 result at full resolution
};

// Frames kept between computations by the backends' slot API (GpuFlow and CpuFlow
// load(), compute(requests)): a video loop loads each frame once, its band-passed
// pyramid stays in its slot, and every flow from or to it reuses that pyramid.
constexpr int kFlowSlots = 4;

// One flow of a compute(requests) call: from the frame in slot `from` to the frame
// in slot `to` (loaded with the same size and region of interest), into `out` — a
// full-frame field, NaN outside the slots' region of interest. `trace`, if given,
// gets the intermediate results on the region's pixels.
//
// Chaining, for a track's two flows a frame (track/track_flows.h's TrackFlows): a
// request with `keep` leaves its flow with the backend for the next compute(). A
// request with `via` = slot v starts from the flow between the two flows out of v's
// frame — v → from, kept by the last compute(), and v → to, an earlier request of this
// call (flow::cpu::flowBetween) — and refines it at full resolution only, with the
// chain's own search and K (FlowParams::chainedSearch, chainedIterations): the coarse
// levels, which only find where to look, are skipped. Loading slot `from` or v again
// drops the kept flow.
//
// Without `covariance`, `out->covariance` is left empty and never read back: two
// thirds of what a flow brings back to the host, which a caller that does not
// weight by it (a track's region fits, motion::FitMethod) has no use for.
struct FlowRequest {
  int from = 0;
  int to = 1;
  FlowField* out = nullptr;
  FlowTrace* trace = nullptr;
  int via = -1;
  bool keep = false;
  bool covariance = true;
};

// Time spent per stage (ms) for one frame pair: CPU wall time for the CPU backend,
// device timestamps for the GPU backend.
struct StageTimes {
  bool valid = false;
  double bandpass = 0.0;     // pyramid and band-pass of both frames
  double warp = 0.0;         // the flow each level starts from (upsampled, or a chain's) and the warps by it
  double correlation = 0.0;  // stage 1
  double propagation = 0.0;  // stage 2
  double transfer = 0.0;     // GPU only: upload and readback copies
  [[nodiscard]] double total() const { return bandpass + warp + correlation + propagation + transfer; }
};

}  // namespace facsimile::flow
