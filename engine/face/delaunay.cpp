// Bowyer-Watson Delaunay triangulation (see delaunay.h). The in-circle test is the
// usual 3x3 determinant in doubles, points relative to the query to keep it well
// conditioned; ties on cocircular points (grids) resolve by insertion order.
#include "face/delaunay.h"

#include <glm/common.hpp>

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "core/error.h"

namespace facsimile::face {
namespace {

double orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// > 0 when d lies strictly inside the circumcircle of the counter-clockwise a, b, c.
double inCircle(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
  const glm::dvec2 ad = a - d, bd = b - d, cd = c - d;
  const double a2 = ad.x * ad.x + ad.y * ad.y, b2 = bd.x * bd.x + bd.y * bd.y, c2 = cd.x * cd.x + cd.y * cd.y;
  return ad.x * (bd.y * c2 - b2 * cd.y) - ad.y * (bd.x * c2 - b2 * cd.x) + a2 * (bd.x * cd.y - bd.y * cd.x);
}

}  // namespace

std::vector<std::array<uint32_t, 3>> delaunayTriangulate(const std::vector<glm::dvec2>& input) {
  if (input.size() < 3) throw Error("delaunay: needs at least 3 points, got " + std::to_string(input.size()));
  glm::dvec2 lo = input[0], hi = input[0];
  for (const auto& p : input) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double span = std::max(hi.x - lo.x, hi.y - lo.y) + 1.0;
  const glm::dvec2 mid = 0.5 * (lo + hi);
  std::vector<glm::dvec2> pts = input;
  const auto n = static_cast<uint32_t>(input.size());
  // A super-triangle far outside every point; its corners are n, n+1, n+2.
  pts.push_back(mid + glm::dvec2(-20.0 * span, -10.0 * span));
  pts.push_back(mid + glm::dvec2(20.0 * span, -10.0 * span));
  pts.push_back(mid + glm::dvec2(0.0, 20.0 * span));
  std::vector<std::array<uint32_t, 3>> tris{{n, n + 1, n + 2}};

  for (uint32_t i = 0; i < n; ++i) {
    const glm::dvec2 p = pts[i];
    for (uint32_t j = 0; j < i; ++j)
      if (pts[j] == p) throw Error("delaunay: points " + std::to_string(j) + " and " + std::to_string(i) + " coincide");
    // The cavity: triangles whose circumcircle holds p. Its boundary edges are the
    // edges that belong to exactly one removed triangle.
    std::map<std::pair<uint32_t, uint32_t>, int> edgeCount;
    std::vector<std::array<uint32_t, 3>> kept;
    kept.reserve(tris.size() + 2);
    for (const auto& t : tris) {
      if (inCircle(pts[t[0]], pts[t[1]], pts[t[2]], p) > 0.0) {
        for (int e = 0; e < 3; ++e) {
          const uint32_t a = t[e], b = t[(e + 1) % 3];
          ++edgeCount[{std::min(a, b), std::max(a, b)}];
        }
      } else {
        kept.push_back(t);
      }
    }
    // Re-fan the boundary from p, keeping the removed triangles' orientation.
    std::vector<std::array<uint32_t, 3>> added;
    for (const auto& t : tris) {
      if (inCircle(pts[t[0]], pts[t[1]], pts[t[2]], p) <= 0.0) continue;
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = t[e], b = t[(e + 1) % 3];
        if (edgeCount[{std::min(a, b), std::max(a, b)}] != 1) continue;
        if (orient(pts[a], pts[b], p) <= 0.0)
          throw Error("delaunay: point " + std::to_string(i) + " is degenerate with its neighbours");
        added.push_back({a, b, i});
      }
    }
    kept.insert(kept.end(), added.begin(), added.end());
    tris = std::move(kept);
  }
  std::vector<std::array<uint32_t, 3>> out;
  for (const auto& t : tris)
    if (t[0] < n && t[1] < n && t[2] < n) out.push_back(t);
  return out;
}

}  // namespace facsimile::face
