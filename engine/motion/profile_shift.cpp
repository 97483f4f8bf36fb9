#include "motion/profile_shift.h"

#include <algorithm>
#include <cmath>

namespace facsimile::motion {

std::vector<double> rowProfile(const std::vector<float>& window, int rows, int columns, int from, int to) {
  from = std::clamp(from, 0, columns - 1);
  to = std::clamp(to, from + 1, columns);
  std::vector<double> profile(rows, 0.0);
  for (int r = 0; r < rows; ++r) {
    for (int c = from; c < to; ++c) profile[r] += window[static_cast<size_t>(r) * columns + c];
    profile[r] /= to - from;
  }
  return profile;
}

std::vector<double> columnProfile(const std::vector<float>& window, int rows, int columns, int from, int to) {
  from = std::clamp(from, 0, rows - 1);
  to = std::clamp(to, from + 1, rows);
  std::vector<double> profile(columns, 0.0);
  for (int r = from; r < to; ++r)
    for (int c = 0; c < columns; ++c) profile[c] += window[static_cast<size_t>(r) * columns + c];
  for (double& p : profile) p /= to - from;
  return profile;
}

double profileShift(const std::vector<double>& now, const std::vector<double>& neutral, int from, int to, int steps,
                    double step, double* match) {
  const int size = static_cast<int>(neutral.size());
  from = std::max(0, from);
  to = std::min(to, size);
  const int n = to - from;
  if (match) *match = -1.0;
  if (n < 3) return 0.0;
  const auto ncc = [&](double shift) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (int i = from; i < to; ++i) {
      const double at = std::clamp(i + shift, 0.0, size - 1.0);
      const int i0 = static_cast<int>(at), i1 = std::min(size - 1, i0 + 1);
      const double b = neutral[i0] + (at - i0) * (neutral[i1] - neutral[i0]), a = now[i];
      sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
    }
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
    return va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : -1.0;
  };
  double best = -2.0, shift = 0.0;
  for (int k = -steps; k <= steps; ++k) {
    const double v = ncc(k * step);
    if (v > best + 1e-9 || (v > best - 1e-9 && std::abs(k * step) < std::abs(shift))) best = v, shift = k * step;
  }
  if (match) *match = best;
  return shift;
}

}  // namespace facsimile::motion
