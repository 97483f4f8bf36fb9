// Fitting a region's parametric model to the optical flow (paper eq. 26-27):
// minimise E = (1/n) Σ_R |model(x) - flow(x)|² by conjugate gradient from the
// previous frame's parameters. Beside the paper's least squares, two choices the
// paper did not have: weighting each pixel by the inverse of its flow covariance
// (stage 2 of the flow computes it), and a robust Geman–McClure fit by iteratively
// reweighted least squares (Black & Yacoob's choice), which ignores pixels whose
// flow disagrees with the region's motion.
#pragma once

#include <string_view>

#include "core/image.h"
#include "motion/model.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

enum class FitMethod { LeastSquares, Weighted, Robust };

FitMethod parseFitMethod(std::string_view name);  // least-squares | weighted | robust
std::string_view fitMethodName(FitMethod method);

struct FitOptions {
  FitMethod method = FitMethod::LeastSquares;
  int robustIterations = 4;
  // Geman–McClure scale: 1.4826·median residual of the least-squares fit, at least this (px).
  double robustScaleFloor = 0.05;
};

// A model already fitted to an enclosing region (the face), whose flow is taken out
// of the measurement first: eyes, brows and mouth are fitted to flow minus face flow.
struct BaseMotion {
  ModelKind kind = ModelKind::Planar;
  MotionParams params;
  Point centre;
};

struct FitResult {
  MotionParams params;
  double rmse = 0.0;  // sqrt(E) of eq. 26 at the result, over the pixels used
  int pixels = 0;     // pixels with finite flow (and covariance, when weighted)
  int iterations = 0; // CG steps, over all reweighting rounds
  bool ok = false;    // false: too few usable pixels; params are the start
};

// `flow`: 2 channels (u, v); `covariance`: 4 channels (sxx, sxy, syy, 0), needed by
// FitMethod::Weighted only. Pixels whose flow (or covariance) is not finite are
// left out, so a NaN in the flow never reaches the parameters.
FitResult fitRegion(const ImageF& flow, const ImageF* covariance, const RegionPixels& region, ModelKind kind,
                    const MotionParams& start, const FitOptions& options = {}, const BaseMotion* base = nullptr);

}  // namespace facsimile::motion
