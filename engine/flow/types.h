// The data the flow stages pass between them, identical for both backends.
#pragma once

#include "core/image.h"

namespace facsimile::flow {

// Stage 1 output (eq. 14-15): Ucc as (u,v) and Scc as (sxx, sxy, syy) per pixel.
struct Correlation {
  ImageF ucc;  // 2 channels, px
  ImageF scc;  // 3 channels, px²
};

// Final flow U (eq. 21) with its covariance (Scc⁻¹ + Sn⁻¹)⁻¹, the uncertainty later
// stages weight region fits by. The flow maps frame t to frame t+1: I1(x) ≈ I2(x + U(x)).
struct FlowField {
  ImageF flow;        // 2 channels, px
  ImageF covariance;  // 3 channels (sxx, sxy, syy), px²
};

// Intermediate results at full resolution, for stage-by-stage parity checks.
struct FlowTrace {
  ImageF bandpass1;         // band-passed frame t
  ImageF bandpass2;         // band-passed frame t+1
  Correlation correlation;  // last stage-1 result at full resolution
};

// Time spent per stage (ms) for one frame pair: CPU wall time for the CPU backend,
// device timestamps for the GPU backend.
struct StageTimes {
  bool valid = false;
  double bandpass = 0.0;     // pyramid and band-pass of both frames
  double correlation = 0.0;  // warps and stage 1
  double propagation = 0.0;  // stage 2 and coarse-to-fine upsampling
  double transfer = 0.0;     // GPU only: upload and readback copies
  [[nodiscard]] double total() const { return bandpass + correlation + propagation + transfer; }
};

}  // namespace facsimile::flow
