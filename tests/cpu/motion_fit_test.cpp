// Region-model fitting (paper eq. 26-27): CG against a direct least-squares solve,
// exact parameter recovery for each model, the face-flow subtraction, and the
// weighted and robust fits on flow with bad pixels.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "core/error.h"
#include "motion/fit.h"
#include "motion/normal_equations.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

constexpr ModelKind kKinds[] = {ModelKind::Affine, ModelKind::Planar, ModelKind::AffineCurvature};

// Realistic per-frame motion: translations of a pixel or two, deformations of a few
// percent, second-order terms that move a 40-px-wide region's edge by a few tenths.
MotionParams randomParams(ModelKind kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> t(-2.0, 2.0), d(-0.05, 0.05), q(-2e-4, 2e-4);
  MotionParams p;
  p.a = {t(rng), d(rng), d(rng), t(rng), d(rng), d(rng)};
  if (kind == ModelKind::Planar) p.p0 = q(rng), p.p1 = q(rng);
  if (kind == ModelKind::AffineCurvature) p.c = q(rng) * 5.0;
  return p;
}

// A region of the image and a flow field that is exactly `params` on it.
RegionPixels quadRegion() { return rasterize({{60, 40}, {150, 45}, {145, 110}, {55, 100}}, 200, 150); }

ImageF exactFlow(const RegionPixels& region, ModelKind kind, const MotionParams& params, int w = 200, int h = 150) {
  ImageF flow(w, h, 2);
  for (const Pixel& p : region.pixels) {
    const Flow2 f = modelFlow(kind, params, p.x - region.centre.x, p.y - region.centre.y);
    flow.at(p.x, p.y, 0) = static_cast<float>(f.u);
    flow.at(p.x, p.y, 1) = static_cast<float>(f.v);
  }
  return flow;
}

void expectParams(ModelKind kind, const MotionParams& got, const MotionParams& want, double tolerance) {
  double g[kMaxParameters], w[kMaxParameters];
  toVector(kind, got, g);
  toVector(kind, want, w);
  for (int k = 0; k < parameterCount(kind); ++k)
    EXPECT_NEAR(g[k], w[k], tolerance) << modelName(kind) << " parameter " << k;
}

}  // namespace

TEST(MotionModel, InformationFollowsEquations7To11) {
  MotionParams p;
  p.a = {1.5, 0.2, -0.1, -0.7, 0.3, 0.05};
  p.c = 0.01;
  const MotionInfo info = motionInfo(p);
  EXPECT_DOUBLE_EQ(info.horizontal, 1.5);
  EXPECT_DOUBLE_EQ(info.vertical, -0.7);
  EXPECT_DOUBLE_EQ(info.divergence, 0.2 + 0.05);
  EXPECT_DOUBLE_EQ(info.curl, 0.1 + 0.3);
  EXPECT_DOUBLE_EQ(info.deformation, 0.2 - 0.05);
  EXPECT_DOUBLE_EQ(info.curvature, 0.01);
}

TEST(MotionModel, BasisReproducesModelFlow) {
  std::mt19937 rng(3);
  for (ModelKind kind : kKinds) {
    const MotionParams p = randomParams(kind, rng);
    double theta[kMaxParameters], uRow[kMaxParameters], vRow[kMaxParameters];
    toVector(kind, p, theta);
    basis(kind, 12.5, -7.0, uRow, vRow);
    double u = 0.0, v = 0.0;
    for (int k = 0; k < parameterCount(kind); ++k) u += uRow[k] * theta[k], v += vRow[k] * theta[k];
    const Flow2 f = modelFlow(kind, p, 12.5, -7.0);
    EXPECT_NEAR(u, f.u, 1e-12);
    EXPECT_NEAR(v, f.v, 1e-12);
  }
}

TEST(RegionPixels, RasterisesPixelCentresInside) {
  // An axis-aligned 10×4 rectangle with corners between pixel centres.
  const RegionPixels r = rasterize({{9.5, 19.5}, {19.5, 19.5}, {19.5, 23.5}, {9.5, 23.5}}, 100, 100);
  EXPECT_EQ(r.pixels.size(), 40u);
  EXPECT_DOUBLE_EQ(r.centre.x, 14.5);
  EXPECT_DOUBLE_EQ(r.centre.y, 21.5);
  // Clipped at the image edge; nothing for a degenerate polygon.
  EXPECT_EQ(rasterize({{-5.5, -5.5}, {2.5, -5.5}, {2.5, 1.5}, {-5.5, 1.5}}, 100, 100).pixels.size(), 6u);
  EXPECT_TRUE(rasterize({{1, 1}, {5, 5}}, 100, 100).pixels.empty());
}

// CG on the normal equations equals a direct solve of the same weighted least
// squares (Eigen, column-pivoting QR on the square-root-weighted system).
TEST(ConjugateGradient, EqualsDirectLeastSquares) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), target(-3.0, 3.0), w(0.2, 2.0), corr(-0.6, 0.6);
  for (int trial = 0; trial < 60; ++trial) {
    const ModelKind kind = kKinds[trial % 3];
    const int n = parameterCount(kind);
    const int m = 40 + trial * 5;
    const double extent = trial % 2 ? 1.0 : 30.0;  // scaled coordinates, and raw pixel ones
    NormalEquations eq(n);
    Eigen::MatrixXd a(2 * m, n);
    Eigen::VectorXd b(2 * m);
    double uRow[kMaxParameters], vRow[kMaxParameters];
    for (int i = 0; i < m; ++i) {
      basis(kind, extent * coord(rng), extent * coord(rng), uRow, vRow);
      const double bu = target(rng), bv = target(rng);
      // A random SPD weight W = L Lᵀ; the direct solve uses Lᵀ A, Lᵀ b.
      const double l00 = w(rng), l10 = corr(rng), l11 = w(rng);
      eq.add(uRow, vRow, bu, bv, l00 * l00, l00 * l10, l10 * l10 + l11 * l11);
      for (int k = 0; k < n; ++k) {
        a(2 * i, k) = l00 * uRow[k] + l10 * vRow[k];
        a(2 * i + 1, k) = l11 * vRow[k];
      }
      b(2 * i) = l00 * bu + l10 * bv;
      b(2 * i + 1) = l11 * bv;
    }
    const Eigen::VectorXd direct = a.colPivHouseholderQr().solve(b);
    double start[kMaxParameters];
    for (int k = 0; k < n; ++k) start[k] = target(rng);
    const CgSolution cg = conjugateGradient(eq, start);
    EXPECT_TRUE(cg.converged) << "trial " << trial;
    double diff = 0.0;
    for (int k = 0; k < n; ++k) diff = std::max(diff, std::abs(cg.theta[k] - direct(k)));
    EXPECT_LE(diff, 1e-6 * std::max(1.0, direct.cwiseAbs().maxCoeff())) << "trial " << trial << ", n " << n;
  }
}

TEST(FitRegion, RecoversEachModelFromExactFlow) {
  std::mt19937 rng(5);
  const RegionPixels region = quadRegion();
  for (ModelKind kind : kKinds) {
    for (int trial = 0; trial < 5; ++trial) {
      const MotionParams truth = randomParams(kind, rng);
      const ImageF flow = exactFlow(region, kind, truth);
      // Started anywhere (eq. 27 starts from the previous frame's parameters).
      const FitResult fit = fitRegion(flow, nullptr, region, kind, randomParams(kind, rng));
      ASSERT_TRUE(fit.ok);
      EXPECT_EQ(fit.pixels, static_cast<int>(region.pixels.size()));
      expectParams(kind, fit.params, truth, 1e-6);
      EXPECT_LT(fit.rmse, 1e-6);
    }
  }
}

TEST(FitRegion, SubtractsTheFaceMotionFirst) {
  std::mt19937 rng(8);
  const RegionPixels face = rasterize({{20, 10}, {180, 10}, {180, 140}, {20, 140}}, 200, 150);
  const RegionPixels eye = quadRegion();
  const MotionParams faceMotion = randomParams(ModelKind::Planar, rng);
  const MotionParams eyeMotion = randomParams(ModelKind::Affine, rng);
  ImageF flow(200, 150, 2);
  for (const Pixel& p : face.pixels) {
    Flow2 f = modelFlow(ModelKind::Planar, faceMotion, p.x - face.centre.x, p.y - face.centre.y);
    flow.at(p.x, p.y, 0) = static_cast<float>(f.u);
    flow.at(p.x, p.y, 1) = static_cast<float>(f.v);
  }
  for (const Pixel& p : eye.pixels) {
    const Flow2 e = modelFlow(ModelKind::Affine, eyeMotion, p.x - eye.centre.x, p.y - eye.centre.y);
    flow.at(p.x, p.y, 0) += static_cast<float>(e.u);
    flow.at(p.x, p.y, 1) += static_cast<float>(e.v);
  }
  const BaseMotion base{ModelKind::Planar, faceMotion, face.centre};
  const FitResult fit = fitRegion(flow, nullptr, eye, ModelKind::Affine, {}, {}, &base);
  ASSERT_TRUE(fit.ok);
  expectParams(ModelKind::Affine, fit.params, eyeMotion, 1e-5);
}

TEST(FitRegion, LeavesOutNonFiniteFlowAndRefusesTooFewPixels) {
  std::mt19937 rng(9);
  const RegionPixels region = quadRegion();
  const MotionParams truth = randomParams(ModelKind::Affine, rng);
  ImageF flow = exactFlow(region, ModelKind::Affine, truth);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < region.pixels.size(); i += 7) flow.at(region.pixels[i].x, region.pixels[i].y, i % 2) = i % 3 ? nan : inf;
  const FitResult fit = fitRegion(flow, nullptr, region, ModelKind::Affine, {});
  ASSERT_TRUE(fit.ok);
  EXPECT_LT(fit.pixels, static_cast<int>(region.pixels.size()));
  expectParams(ModelKind::Affine, fit.params, truth, 1e-6);

  RegionPixels tiny;
  tiny.pixels = {{70, 50}, {71, 50}, {70, 51}};
  tiny.centre = centroid(tiny.pixels);
  MotionParams start;
  start.a[0] = 0.25;
  const FitResult refused = fitRegion(flow, nullptr, tiny, ModelKind::Planar, start);
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(refused.params.a[0], 0.25);  // the start, untouched
}

// A fifth of the pixels carry flow unrelated to the region (an occluding hand, a
// mismatched edge): least squares is pulled away, the robust fit is not, and the
// covariance-weighted fit is not either when those pixels are marked uncertain.
TEST(FitRegion, RobustAndWeightedFitsResistBadPixels) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> wild(-6.0, 6.0);
  const RegionPixels region = quadRegion();
  const MotionParams truth = randomParams(ModelKind::Affine, rng);
  ImageF flow = exactFlow(region, ModelKind::Affine, truth);
  ImageF covariance(200, 150, 4);
  for (size_t i = 0; i < region.pixels.size(); ++i) {
    const Pixel& p = region.pixels[i];
    const bool bad = i % 5 == 0;
    if (bad) {
      flow.at(p.x, p.y, 0) = static_cast<float>(wild(rng));
      flow.at(p.x, p.y, 1) = static_cast<float>(wild(rng));
    }
    covariance.at(p.x, p.y, 0) = bad ? 25.0f : 0.01f;
    covariance.at(p.x, p.y, 2) = bad ? 25.0f : 0.01f;
  }
  auto error = [&](FitMethod method) {
    FitOptions options;
    options.method = method;
    const FitResult fit = fitRegion(flow, &covariance, region, ModelKind::Affine, {}, options);
    EXPECT_TRUE(fit.ok) << fitMethodName(method);
    double worst = 0.0;
    for (int k = 0; k < 6; ++k) worst = std::max(worst, std::abs(fit.params.a[k] - truth.a[k]));
    return worst;
  };
  const double ls = error(FitMethod::LeastSquares), robust = error(FitMethod::Robust),
               weighted = error(FitMethod::Weighted);
  std::printf("parameter error: least squares %.4f, robust %.2e, weighted %.2e\n", ls, robust, weighted);
  EXPECT_GT(ls, 0.05);
  EXPECT_LT(robust, 1e-3);
  EXPECT_LT(weighted, 0.05);
  EXPECT_LT(weighted, ls / 10);
}

TEST(FitRegion, MethodNames) {
  EXPECT_EQ(parseFitMethod("robust"), FitMethod::Robust);
  EXPECT_EQ(fitMethodName(parseFitMethod("least-squares")), "least-squares");
  EXPECT_THROW(parseFitMethod("huber"), InputError);
}
