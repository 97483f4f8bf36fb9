#include "motion/non_negative_fit.h"

#include <bit>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "core/error.h"

namespace facsimile::motion {

std::vector<double> nonNegativeFit(const std::vector<double>& measures, const std::vector<std::vector<double>>& columns,
                                   double tolerance) {
  const size_t n = columns.size(), m = measures.size();
  if (n > 8) throw Error("nonNegativeFit: at most 8 columns");
  for (const auto& c : columns)
    if (c.size() != m) throw Error("nonNegativeFit: a column of another length than the measures");
  double size = 0.0;
  for (double v : measures) size += v * v;
  struct Fit {
    std::vector<double> share;
    double residual = std::numeric_limits<double>::infinity();
    int count = 0;
  };
  std::vector<Fit> fits;  // every feasible subset's
  for (unsigned subset = 0; subset < (1u << n); ++subset) {
    std::vector<size_t> used;
    for (size_t j = 0; j < n; ++j)
      if (subset & (1u << j)) used.push_back(j);
    Fit fit;
    fit.share.assign(n, 0.0);
    fit.count = static_cast<int>(used.size());
    if (!used.empty()) {
      const int k = static_cast<int>(used.size());
      cv::Mat normal(k, k, CV_64F), right(k, 1, CV_64F), x;
      for (int a = 0; a < k; ++a) {
        double r = 0.0;
        for (size_t i = 0; i < m; ++i) r += columns[used[a]][i] * measures[i];
        right.at<double>(a) = r;
        for (int b = 0; b < k; ++b) {
          double s = 0.0;
          for (size_t i = 0; i < m; ++i) s += columns[used[a]][i] * columns[used[b]][i];
          normal.at<double>(a, b) = s;
        }
      }
      if (!cv::solve(normal, right, x, cv::DECOMP_CHOLESKY)) continue;
      bool feasible = true;
      for (int a = 0; a < k; ++a) feasible = feasible && x.at<double>(a) >= 0.0;
      if (!feasible) continue;
      for (int a = 0; a < k; ++a) fit.share[used[a]] = x.at<double>(a);
    }
    double residual = 0.0;
    for (size_t i = 0; i < m; ++i) {
      double predicted = 0.0;
      for (size_t j = 0; j < n; ++j) predicted += fit.share[j] * columns[j][i];
      residual += (measures[i] - predicted) * (measures[i] - predicted);
    }
    fit.residual = residual;
    fits.push_back(std::move(fit));
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Fit& f : fits) best = std::min(best, f.residual);
  const Fit* chosen = nullptr;
  for (const Fit& f : fits) {
    if (f.residual > best + tolerance * size + 1e-18) continue;
    if (!chosen || f.count < chosen->count || (f.count == chosen->count && f.residual < chosen->residual)) chosen = &f;
  }
  return chosen ? chosen->share : std::vector<double>(n, 0.0);
}

}  // namespace facsimile::motion
