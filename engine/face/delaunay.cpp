// Delaunay triangulation through cv::Subdiv2D (see delaunay.h).
//
// Subdiv2D works in float inside an integer rectangle and closes the subdivision
// with three virtual vertices at three times the rectangle's size. The points are
// therefore moved to the origin and scaled by a power of two (exact in float) to
// lie within ±1, inside a rectangle of ±kHalfRect: the virtual vertices end up
// thousands of point-set widths away, far enough that they do not cut off the
// thin triangles along the convex hull. Triangles are read off the quad-edge
// structure by vertex id, so no float coordinate is ever compared to map back.
#include "face/delaunay.h"

#include <glm/common.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace facsimile::face {
namespace {

constexpr int kHalfRect = 4096;

// Subdiv2D keeps its quad-edges protected; the count and the free flag are all
// that is read, to walk every live edge once.
class Subdivision : public cv::Subdiv2D {
 public:
  using cv::Subdiv2D::Subdiv2D;
  int quadEdgeCount() const { return static_cast<int>(qedges.size()); }
  bool isLive(int quadEdge) const { return !qedges[static_cast<size_t>(quadEdge)].isfree(); }
};

double orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
glm::dvec2 toDouble(const cv::Point2f& p) { return {p.x, p.y}; }

}  // namespace

std::vector<std::array<uint32_t, 3>> delaunayTriangulate(const std::vector<glm::dvec2>& input) {
  if (input.size() < 3) throw Error("delaunay: needs at least 3 points, got " + std::to_string(input.size()));
  glm::dvec2 lo = input[0], hi = input[0];
  for (const auto& p : input) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw Error("delaunay: a point is not finite");
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::dvec2 mid = 0.5 * (lo + hi);
  const double half = std::max(hi.x - lo.x, hi.y - lo.y) / 2.0;
  if (half == 0.0) throw Error("delaunay: points 0 and 1 coincide");
  const double scale = std::ldexp(1.0, -std::ilogb(half) - 1);  // half * scale in [0.5, 1)

  const auto n = static_cast<uint32_t>(input.size());
  std::vector<cv::Point2f> scaled;
  scaled.reserve(n);
  for (const auto& p : input) {
    const glm::dvec2 q = (p - mid) * scale;
    scaled.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  }

  Subdivision subdiv(cv::Rect(-kHalfRect, -kHalfRect, 2 * kHalfRect, 2 * kHalfRect));
  // Subdiv2D vertex id -> input index; its own virtual vertices stay at n.
  std::vector<uint32_t> inputOf;
  try {
    for (uint32_t i = 0; i < n; ++i) {
      const int id = subdiv.insert(scaled[i]);
      if (id < 0) throw Error("delaunay: Subdiv2D could not insert point " + std::to_string(i));
      if (static_cast<size_t>(id) >= inputOf.size()) inputOf.resize(static_cast<size_t>(id) + 1, n);
      // insert() returns the existing vertex for a point it locates on one.
      if (inputOf[static_cast<size_t>(id)] != n)
        throw Error("delaunay: points " + std::to_string(inputOf[static_cast<size_t>(id)]) + " and " +
                    std::to_string(i) + " coincide");
      inputOf[static_cast<size_t>(id)] = i;
    }
  } catch (const cv::Exception& e) {
    throw Error(std::string("delaunay: Subdiv2D failed: ") + e.what());
  }
  const auto indexOf = [&](int id) { return static_cast<size_t>(id) < inputOf.size() ? inputOf[static_cast<size_t>(id)] : n; };

  // Every face of the subdivision is the left face of its edges; a triangle is
  // taken once, from the edge leaving its lowest input index.
  std::vector<std::array<uint32_t, 3>> out;
  for (int q = 1; q < subdiv.quadEdgeCount(); ++q) {
    if (!subdiv.isLive(q)) continue;
    for (const int edge : {4 * q, 4 * q + 2}) {  // the two primal directions
      const int e1 = subdiv.getEdge(edge, cv::Subdiv2D::NEXT_AROUND_LEFT);
      const int e2 = subdiv.getEdge(e1, cv::Subdiv2D::NEXT_AROUND_LEFT);
      if (subdiv.getEdge(e2, cv::Subdiv2D::NEXT_AROUND_LEFT) != edge) continue;  // not a triangle
      cv::Point2f fa, fb, fc;
      const std::array<uint32_t, 3> t{indexOf(subdiv.edgeOrg(edge, &fa)), indexOf(subdiv.edgeOrg(e1, &fb)),
                                      indexOf(subdiv.edgeOrg(e2, &fc))};
      if (t[0] == n || t[1] == n || t[2] == n) continue;  // touches a virtual vertex
      if (t[0] > t[1] || t[0] > t[2]) continue;            // taken from another edge
      // Orient by Subdiv2D's own float geometry, then confirm in the input's doubles.
      const bool ccw = orient(toDouble(fa), toDouble(fb), toDouble(fc)) > 0.0;
      const std::array<uint32_t, 3> tri = ccw ? t : std::array<uint32_t, 3>{t[0], t[2], t[1]};
      if (!(orient(input[tri[0]], input[tri[1]], input[tri[2]]) > 0.0))
        throw Error("delaunay: triangle " + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
                    std::to_string(tri[2]) + " is degenerate at float precision");
      out.push_back(tri);
    }
  }

  // The triangles must tile the convex hull: their areas add up to the hull's.
  std::vector<int> hull;
  cv::convexHull(scaled, hull, /*clockwise=*/false, /*returnPoints=*/false);
  double hullArea = 0.0, area = 0.0;
  for (size_t i = 0; i < hull.size(); ++i)
    hullArea += orient(mid, input[static_cast<size_t>(hull[i])], input[static_cast<size_t>(hull[(i + 1) % hull.size()])]);
  for (const auto& t : out) area += orient(input[t[0]], input[t[1]], input[t[2]]);
  if (out.empty()) throw Error("delaunay: all " + std::to_string(n) + " points are collinear");
  if (std::abs(area - std::abs(hullArea)) > 1e-6 * std::abs(hullArea))
    throw Error("delaunay: the triangles cover " + std::to_string(area / 2.0) + " of the convex hull's " +
                std::to_string(std::abs(hullArea) / 2.0) + " (collinear or near-degenerate points)");
  return out;
}

}  // namespace facsimile::face
