#include "motion/fit.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "motion/normal_equations.h"

namespace facsimile::motion {

FitMethod parseFitMethod(std::string_view name) {
  if (name == "least-squares") return FitMethod::LeastSquares;
  if (name == "weighted") return FitMethod::Weighted;
  if (name == "robust") return FitMethod::Robust;
  throw InputError("unknown fit method '" + std::string(name) + "' (known: least-squares, weighted, robust)");
}

std::string_view fitMethodName(FitMethod method) {
  switch (method) {
    case FitMethod::LeastSquares: return "least-squares";
    case FitMethod::Weighted: return "weighted";
    case FitMethod::Robust: return "robust";
  }
  return "?";
}

namespace {

// One usable pixel: model coordinates (scaled), measured flow, its 2×2 weight.
struct Sample {
  double x, y, u, v, wuu, wuv, wvv;
};

bool finite(double a) { return std::isfinite(a); }

// The parameters in coordinates divided by `s` (the region's RMS radius), where the
// normal equations are well conditioned: a1 = ã1/s, p0 = p̃0/s², ...
void scaleFactors(ModelKind kind, double s, double* factor) {
  const double f[kMaxParameters] = {1.0, s, s, 1.0, s, s, s * s, s * s};
  for (int k = 0; k < parameterCount(kind); ++k) factor[k] = f[k];
}

}  // namespace

FitResult fitRegion(const ImageF& flow, const ImageF* covariance, const RegionPixels& region, ModelKind kind,
                    const MotionParams& start, const FitOptions& options, const BaseMotion* base) {
  if (flow.channels != 2) throw Error("fitRegion: flow needs 2 channels, has " + std::to_string(flow.channels));
  const bool weighted = options.method == FitMethod::Weighted;
  if (weighted && (!covariance || covariance->channels < 3 || covariance->width != flow.width ||
                   covariance->height != flow.height))
    throw Error("fitRegion: the weighted fit needs the flow's covariance, same size, 3+ channels");
  const int n = parameterCount(kind);
  FitResult result;
  result.params = start;

  // Region-centred coordinates, scaled by the region's RMS radius.
  double spread = 0.0;
  for (const Pixel& p : region.pixels) {
    const double dx = p.x - region.centre.x, dy = p.y - region.centre.y;
    spread += dx * dx + dy * dy;
  }
  const double s = std::max(1.0, std::sqrt(spread / std::max<size_t>(1, region.pixels.size())));

  // Scratch kept between calls: a fresh megabyte per fit is, on a VM, mostly the
  // page faults of touching it (bench regions: 10 ms a frame instead of 2).
  thread_local std::vector<Sample> samples;
  thread_local std::vector<double> robustWeight, r, sorted;
  samples.clear();
  for (const Pixel& p : region.pixels) {
    if (p.x < 0 || p.y < 0 || p.x >= flow.width || p.y >= flow.height) continue;
    double u = flow.at(p.x, p.y, 0), v = flow.at(p.x, p.y, 1);
    if (!finite(u) || !finite(v)) continue;
    if (base) {
      const Flow2 b = modelFlow(base->kind, base->params, p.x - base->centre.x, p.y - base->centre.y);
      u -= b.u;
      v -= b.v;
    }
    Sample sample{(p.x - region.centre.x) / s, (p.y - region.centre.y) / s, u, v, 1.0, 0.0, 1.0};
    if (weighted) {
      // W = Σ⁻¹ of the pixel's flow covariance.
      const double sxx = covariance->at(p.x, p.y, 0), sxy = covariance->at(p.x, p.y, 1),
                   syy = covariance->at(p.x, p.y, 2);
      const double det = sxx * syy - sxy * sxy;
      if (!finite(det) || !(det > 0.0) || !(sxx > 0.0)) continue;
      sample.wuu = syy / det;
      sample.wuv = -sxy / det;
      sample.wvv = sxx / det;
    }
    samples.push_back(sample);
  }
  result.pixels = static_cast<int>(samples.size());
  if (result.pixels < n) return result;

  double factor[kMaxParameters], theta[kMaxParameters];
  scaleFactors(kind, s, factor);
  toVector(kind, start, theta);
  for (int k = 0; k < n; ++k) theta[k] *= factor[k];
  if (!std::all_of(theta, theta + n, finite)) std::fill(theta, theta + n, 0.0);  // a broken start

  robustWeight.assign(samples.size(), 1.0);
  double uRow[kMaxParameters], vRow[kMaxParameters];
  auto solve = [&] {
    NormalEquations equations(kind);
    for (size_t i = 0; i < samples.size(); ++i) {
      const Sample& q = samples[i];
      const double w = robustWeight[i];
      basis(kind, q.x, q.y, uRow, vRow);
      equations.add(uRow, vRow, q.u, q.v, w * q.wuu, w * q.wuv, w * q.wvv);
    }
    const CgSolution solution = conjugateGradient(equations, theta);
    result.iterations += solution.iterations;
    std::copy(solution.theta.begin(), solution.theta.begin() + n, theta);
    return solution.converged;
  };
  auto residuals = [&](std::vector<double>& out) {
    const MotionParams scaled = fromVector(kind, theta);
    out.resize(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      const Flow2 m = modelFlow(kind, scaled, samples[i].x, samples[i].y);
      const double du = m.u - samples[i].u, dv = m.v - samples[i].v;
      out[i] = std::sqrt(du * du + dv * dv);
    }
  };

  bool converged = solve();
  if (options.method == FitMethod::Robust && converged) {
    // Geman–McClure ρ(r) = r²/(σ² + r²) by IRLS: weight ψ(r)/r ∝ (σ²/(σ² + r²))²,
    // σ fixed from the least-squares residuals (1.4826·median: their spread if most
    // pixels follow the model).
    residuals(r);
    sorted = r;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double sigma = std::max(options.robustScaleFloor, 1.4826 * sorted[sorted.size() / 2]);
    for (int round = 0; round < options.robustIterations && converged; ++round) {
      for (size_t i = 0; i < samples.size(); ++i) {
        const double t = sigma * sigma / (sigma * sigma + r[i] * r[i]);
        robustWeight[i] = t * t;
      }
      converged = solve();
      residuals(r);
    }
  }
  if (!converged || !std::all_of(theta, theta + n, finite)) return result;

  residuals(r);
  double e = 0.0;
  for (double x : r) e += x * x;
  for (int k = 0; k < n; ++k) theta[k] /= factor[k];
  result.params = fromVector(kind, theta);
  result.rmse = std::sqrt(e / static_cast<double>(r.size()));
  result.ok = true;
  return result;
}

}  // namespace facsimile::motion
