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

constexpr const char* kUnknownMarker = " (Middlebury marks unknown flow with |u| or |v| above 1e9)";

std::string awayFrom(int border) {
  return border == 0 ? "" : " at least " + std::to_string(border) + " px from every edge";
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
  long known = 0;
  for (int y = in.y0; y < in.y1; ++y) {
    for (int x = in.x0; x < in.x1; ++x) {
      if (!isKnownFlow(truth.at(x, y, 0), truth.at(x, y, 1))) continue;
      sum += std::hypot(double{flow.at(x, y, 0)} - truth.at(x, y, 0), double{flow.at(x, y, 1)} - truth.at(x, y, 1));
      ++known;
    }
  }
  if (known == 0)
    throw InputError("meanEndpointError: no pixel of the " + shapeOf(truth) + " ground truth" + awayFrom(border) +
                     " has known flow" + kUnknownMarker);
  return sum / static_cast<double>(known);
}

FlowStats flowStats(const ImageF& flow, int border) {
  const Interior in = interiorOf(flow, border, "flowStats");
  FlowStats stats;
  long known = 0;
  for (int y = in.y0; y < in.y1; ++y) {
    for (int x = in.x0; x < in.x1; ++x) {
      if (!isKnownFlow(flow.at(x, y, 0), flow.at(x, y, 1))) continue;
      const double u = flow.at(x, y, 0), v = flow.at(x, y, 1);
      stats.meanU += u;
      stats.meanV += v;
      stats.meanMagnitude += std::hypot(u, v);
      ++known;
    }
  }
  if (known == 0)
    throw InputError("flowStats: no pixel of the " + shapeOf(flow) + " field" + awayFrom(border) + " has known flow" +
                     kUnknownMarker);
  stats.meanU /= static_cast<double>(known);
  stats.meanV /= static_cast<double>(known);
  stats.meanMagnitude /= static_cast<double>(known);
  return stats;
}

}  // namespace facsimile::flow
