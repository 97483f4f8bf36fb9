#include "flow/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace facsimile::flow {

namespace {

std::string shapeOf(const ImageF& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height) + "x" + std::to_string(image.channels);
}

// The pixels at least `border` from every edge, as [x0, x1) x [y0, y1).
struct Interior {
  int x0, x1, y0, y1;
  [[nodiscard]] double pixels() const { return static_cast<double>(x1 - x0) * (y1 - y0); }
};

Interior interiorOf(const ImageF& flow, int border, const char* caller) {
  if (flow.channels != 2)
    throw InputError(std::string(caller) + ": flow must have 2 channels, got " + shapeOf(flow));
  if (border < 0) throw InputError(std::string(caller) + ": border must be >= 0, got " + std::to_string(border));
  const Interior in{border, flow.width - border, border, flow.height - border};
  if (in.x0 >= in.x1 || in.y0 >= in.y1)
    throw InputError(std::string(caller) + ": a border of " + std::to_string(border) + " leaves no pixel of a " +
                     shapeOf(flow) + " field");
  return in;
}

}  // namespace

Difference compareImages(const ImageF& a, const ImageF& b) {
  if (!a.sameShape(b) || a.data.size() != b.data.size())
    throw Error("compareImages: shapes differ (" + shapeOf(a) + " vs " + shapeOf(b) + ")");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Difference result;
  double sum = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    const double x = a.data[i], y = b.data[i];
    // x == y first, so that equal infinities (whose difference is NaN) count 0.
    const double d = x == y ? 0.0 : (std::isnan(x) || std::isnan(y)) ? kInf : std::abs(x - y);
    result.maxAbs = std::max(result.maxAbs, d);
    sum += d;
  }
  if (!a.data.empty()) result.meanAbs = sum / static_cast<double>(a.data.size());
  return result;
}

double meanEndpointError(const ImageF& flow, const ImageF& truth, int border) {
  if (!flow.sameShape(truth))
    throw InputError("meanEndpointError: flow is " + shapeOf(flow) + " but truth is " + shapeOf(truth));
  const Interior in = interiorOf(flow, border, "meanEndpointError");
  double sum = 0;
  for (int y = in.y0; y < in.y1; ++y)
    for (int x = in.x0; x < in.x1; ++x)
      sum += std::hypot(double{flow.at(x, y, 0)} - truth.at(x, y, 0), double{flow.at(x, y, 1)} - truth.at(x, y, 1));
  return sum / in.pixels();
}

FlowStats flowStats(const ImageF& flow, int border) {
  const Interior in = interiorOf(flow, border, "flowStats");
  FlowStats stats;
  for (int y = in.y0; y < in.y1; ++y) {
    for (int x = in.x0; x < in.x1; ++x) {
      const double u = flow.at(x, y, 0), v = flow.at(x, y, 1);
      stats.meanU += u;
      stats.meanV += v;
      stats.meanMagnitude += std::hypot(u, v);
    }
  }
  stats.meanU /= in.pixels();
  stats.meanV /= in.pixels();
  stats.meanMagnitude /= in.pixels();
  return stats;
}

}  // namespace facsimile::flow
