// Builds the generic face (see generic_face.h). Three kinds of pieces:
//  - structured rings: per eye, the lid margin loop (the opening), the lid fold loop
//    and a skin ring; for the mouth, the inner lip margins (the opening), a middle
//    row of each lip, the vermilion border and a skin ring. Consecutive rings have
//    the same number of points and are joined by quads (split on the shorter
//    diagonal). Upper and lower margins meet only at the corners, so lips and lids
//    are separate rows that can part and close.
//  - separate recessed patches behind the openings: the eyeballs and the mouth
//    interior, larger than the openings so nothing behind them shows.
//  - Delaunay skin: the outer ring of each structure, brows, forehead rows, nose,
//    cheek and chin key points, the outline and a hexagonal fill, triangulated
//    together; the triangles inside the structures' outer rings are dropped. The
//    outer rings' edges survive the triangulation because they are Gabriel edges
//    (no other point lies near them); this is checked, and the build throws if not.
#include "face/generic_face.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>
#include <utility>

#include "core/error.h"
#include "face/delaunay.h"
#include "face/face_shape.h"
#include "face/feature_points.h"

namespace facsimile::face {
namespace {

using glm::dvec2;
using glm::dvec3;
constexpr double kPi = std::numbers::pi;

struct Builder {
  std::vector<dvec3> pos;
  std::vector<dvec2> tex;  // where in the neutral face's frontal picture each vertex takes its colour
  std::vector<Part> parts;
  std::vector<Region> regions;
  std::vector<std::array<uint32_t, 3>> tris;
  std::vector<VertexRow> rows;
  std::vector<std::pair<std::string, uint32_t>> named;
  std::vector<uint32_t> delaunaySet;      // vertices triangulated together
  std::vector<std::vector<uint32_t>> holes;  // outer rings of the structures (closed)

  uint32_t add(dvec3 p, Part part, Region region) {
    pos.push_back(p);
    tex.emplace_back(p);
    parts.push_back(part);
    regions.push_back(region);
    return static_cast<uint32_t>(pos.size() - 1);
  }
  uint32_t addSkin(dvec2 p, Part part, Region region, double dz = 0.0) {
    return add({p.x, p.y, shape::skinZ(p.x, p.y) + dz}, part, region);
  }
  void name(const std::string& n, uint32_t v) { named.emplace_back(n, v); }
  void row(const std::string& n, std::vector<uint32_t> v) { rows.push_back({n, std::move(v)}); }

  double area2(const std::array<uint32_t, 3>& t) const {
    const dvec3 &a = pos[t[0]], &b = pos[t[1]], &c = pos[t[2]];
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  }
  // Adds a triangle counter-clockwise from +z whatever order it came in.
  void triangle(uint32_t a, uint32_t b, uint32_t c) {
    std::array<uint32_t, 3> t{a, b, c};
    const double area = area2(t);
    if (std::abs(area) < 1e-10)
      throw Error("generic face: degenerate triangle " + std::to_string(a) + "," + std::to_string(b) + "," +
                  std::to_string(c));
    if (area < 0) std::swap(t[1], t[2]);
    tris.push_back(t);
  }
  // Smallest angle's sine-like quality of a triangle: 2·area / (longest edge)².
  double quality(uint32_t a, uint32_t b, uint32_t c) const {
    const dvec2 pa(pos[a]), pb(pos[b]), pc(pos[c]);
    const double area = std::abs((pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x));
    const double longest = std::max({glm::length(pb - pa), glm::length(pc - pb), glm::length(pa - pc)});
    return area / (longest * longest);
  }
  void quad(uint32_t a0, uint32_t a1, uint32_t b0, uint32_t b1) {
    // a0-a1 on one ring, b0-b1 the matching edge on the next: split on the diagonal
    // whose worse triangle is the fatter, so no sliver is left where rings converge
    // (the mouth corners), where a sliver would flip under the smallest motion.
    const double q1 = std::min(quality(a0, a1, b1), quality(a0, b1, b0));
    const double q2 = std::min(quality(a0, a1, b0), quality(a1, b1, b0));
    if (q1 >= q2) {
      triangle(a0, a1, b1);
      triangle(a0, b1, b0);
    } else {
      triangle(a0, a1, b0);
      triangle(a1, b1, b0);
    }
  }
  // Joins two closed rings of equal size.
  void ringStrip(const std::vector<uint32_t>& inner, const std::vector<uint32_t>& outer) {
    const size_t n = inner.size();
    for (size_t i = 0; i < n; ++i) quad(inner[i], inner[(i + 1) % n], outer[i], outer[(i + 1) % n]);
  }
};

// A closed ring [corner_a, upper_1..upper_n, corner_b, lower_n..lower_1] from its parts.
std::vector<uint32_t> ring(uint32_t cornerA, const std::vector<uint32_t>& upper, uint32_t cornerB,
                           const std::vector<uint32_t>& lower) {
  std::vector<uint32_t> r{cornerA};
  r.insert(r.end(), upper.begin(), upper.end());
  r.push_back(cornerB);
  r.insert(r.end(), lower.rbegin(), lower.rend());
  return r;
}
std::vector<uint32_t> withCorners(uint32_t a, const std::vector<uint32_t>& mid, uint32_t b) {
  std::vector<uint32_t> r{a};
  r.insert(r.end(), mid.begin(), mid.end());
  r.push_back(b);
  return r;
}

const char* sideName(int side) { return side > 0 ? "left" : "right"; }

// ---- Eyes ----------------------------------------------------------------------
// Margin points at t = i/8 (i = 1..7) between the inner (t = 0) and outer (t = 1)
// corners; u = -cos(pi t) runs from -1 (inner) to +1 (outer), denser at the corners.
constexpr int kLidPoints = 7;
constexpr double kEyeHalfWidth = 0.16, kLidUp = 0.055, kLidDown = 0.04;

void buildEye(Builder& b, int side) {
  const std::string s = sideName(side);
  const Region region = side > 0 ? Region::EyeLeft : Region::EyeRight;
  const double cx = side * shape::kEyeX, cy = shape::kEyeY;
  // Growth of the rings beyond the margin: half-width, upper and lower heights.
  const std::array<double, 3> growA{0.0, 0.035, 0.075}, growUp{0.0, 0.035, 0.075}, growDown{0.0, 0.03, 0.065};
  const std::array<double, 3> lift{0.005, 0.0, 0.0};  // the margins stand a little proud of the surface
  std::array<std::vector<uint32_t>, 3> rings;
  for (int k = 0; k < 3; ++k) {
    const double a = kEyeHalfWidth + growA[k], up = kLidUp + growUp[k], down = kLidDown + growDown[k];
    auto at = [&](double t, double height) {
      const double u = -std::cos(kPi * t);
      // The almond is tilted: the outer corner sits a little higher.
      return dvec2(cx + side * a * u, cy + height * std::sin(kPi * t) + 0.012 * u);
    };
    const Part upPart = k < 2 ? Part::UpperLid : Part::Skin, downPart = k < 2 ? Part::LowerLid : Part::Skin;
    const uint32_t inner = b.addSkin(at(0.0, 0.0), Part::Skin, region, lift[k]);
    std::vector<uint32_t> upper, lower;
    for (int i = 1; i <= kLidPoints; ++i) upper.push_back(b.addSkin(at(i / 8.0, up), upPart, region, lift[k]));
    const uint32_t outer = b.addSkin(at(1.0, 0.0), Part::Skin, region, lift[k]);
    for (int i = 1; i <= kLidPoints; ++i) lower.push_back(b.addSkin(at(i / 8.0, -down), downPart, region, lift[k]));
    rings[k] = ring(inner, upper, outer, lower);
    if (k == 0) {
      b.row("eye_" + s + "_margin_upper", withCorners(inner, upper, outer));
      b.row("eye_" + s + "_margin_lower", withCorners(inner, lower, outer));
      b.name("eye_" + s + "_inner", inner);
      b.name("eye_" + s + "_outer", outer);
      b.name("eye_" + s + "_top", upper[kLidPoints / 2]);
      b.name("eye_" + s + "_bottom", lower[kLidPoints / 2]);
    } else if (k == 1) {
      b.row("eye_" + s + "_fold_upper", withCorners(inner, upper, outer));
      b.row("eye_" + s + "_fold_lower", withCorners(inner, lower, outer));
    }
  }
  b.ringStrip(rings[0], rings[1]);
  b.ringStrip(rings[1], rings[2]);
  b.delaunaySet.insert(b.delaunaySet.end(), rings[2].begin(), rings[2].end());
  b.holes.push_back(rings[2]);

  // The eyeball: a shallow dome 0.02 behind where the skin would be, reaching under
  // the lids past the corners and above the highest a raised lid goes (AU05: 0.03 over
  // the margin's 0.055), so that a closing or opening lid never uncovers an edge.
  // Inside the opening it takes its colour where it is; under the lids, from inside
  // the opening (a ring along the margins takes it from 0.9 of the way out, the outer
  // ring from 0.75): the neutral picture there is the lids and the lash line, and a
  // lid raised over the eyeball uncovers more of the eye, not a second lash line.
  auto ball = [&](double ux, double uy) {
    const double x = cx + side * ux, y = cy + uy;
    const double r2 = ux * ux + uy * uy;
    return b.add({x, y, shape::skinZ(x, y) - 0.02 - 0.8 * r2}, Part::Eyeball, region);
  };
  // A point of the ellipse through the margins (at angle a, `out` of the way out),
  // relative to the eye's centre.
  auto onMargins = [&](double a, double out) {
    const double h = std::sin(a) > 0 ? kLidUp : kLidDown;
    return dvec2(out * kEyeHalfWidth * std::cos(a), out * h * std::sin(a) + 0.012 * out * std::cos(a));
  };
  auto takesColourAt = [&](uint32_t v, dvec2 d) { b.tex[v] = {cx + side * d.x, cy + d.y}; };
  std::vector<uint32_t> eyeball{ball(0.0, 0.0)};
  b.name("eyeball_" + s + "_centre", eyeball[0]);
  std::vector<uint32_t> ring1, margins, ring2;
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * kPi * i / 8;
    ring1.push_back(ball(0.55 * kEyeHalfWidth * std::cos(a), 0.6 * kLidUp * std::sin(a)));
  }
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * kPi * i / 16;
    const dvec2 m = onMargins(a, 1.0);
    margins.push_back(ball(m.x, m.y));
    takesColourAt(margins.back(), onMargins(a, 0.9));
    const double h = std::sin(a) > 0 ? 1.9 * kLidUp : 1.5 * kLidDown;
    ring2.push_back(ball(1.1 * kEyeHalfWidth * std::cos(a), h * std::sin(a) + 0.012 * std::cos(a)));
    takesColourAt(ring2.back(), onMargins(a, 0.75));
  }
  for (int i = 0; i < 8; ++i) {
    b.triangle(eyeball[0], ring1[i], ring1[(i + 1) % 8]);
    b.triangle(ring1[i], margins[2 * i], margins[2 * i + 1]);
    b.triangle(ring1[i], margins[2 * i + 1], ring1[(i + 1) % 8]);
    b.triangle(ring1[(i + 1) % 8], margins[2 * i + 1], margins[(2 * i + 2) % 16]);
  }
  for (int i = 0; i < 16; ++i) {
    b.triangle(margins[i], ring2[i], ring2[(i + 1) % 16]);
    b.triangle(margins[i], ring2[(i + 1) % 16], margins[(i + 1) % 16]);
  }
  eyeball.insert(eyeball.end(), ring1.begin(), ring1.end());
  eyeball.insert(eyeball.end(), margins.begin(), margins.end());
  eyeball.insert(eyeball.end(), ring2.begin(), ring2.end());
  b.row("eyeball_" + s, eyeball);
}

// ---- Mouth ---------------------------------------------------------------------
// Each lip row has 9 points at t = i/10 between the right (t = 0) and left (t = 1)
// corners, at x = halfWidth * u with u = -cos(pi t).
constexpr int kLipPoints = 9;
constexpr double kMouthHalfWidth = 0.25;
constexpr double kMouthGap = 0.006;  // half the neutral opening: the lips rest just apart

void buildMouth(Builder& b) {
  const double ym = shape::kMouthY, w = kMouthHalfWidth;
  struct RingShape {
    double halfWidth;
    double (*upper)(double t, double x);
    double (*lower)(double t);
    double dz;
    Part upPart, downPart, cornerPart;
    const char* rowName;
  };
  const RingShape shapes[] = {
      {w, [](double t, double) { return kMouthGap * std::pow(std::sin(kPi * t), 0.5); },
       [](double t) { return -kMouthGap * std::pow(std::sin(kPi * t), 0.5); }, 0.02, Part::UpperLip, Part::LowerLip, Part::UpperLip,
       "inner"},
      {w + 0.012, [](double t, double) { return 0.04 * std::pow(std::sin(kPi * t), 0.6); },
       [](double t) { return -0.05 * std::pow(std::sin(kPi * t), 0.6); }, 0.045, Part::UpperLip, Part::LowerLip,
       Part::UpperLip, "middle"},
      {w + 0.025,
       [](double t, double x) {
         // Cupid's bow: two peaks either side of a shallow dip over the philtrum.
         const double bow = 0.075 + 0.02 * std::exp(-std::pow(std::abs(x) - 0.085, 2) / (2 * 0.03 * 0.03)) -
                            0.01 * std::exp(-x * x / (2 * 0.02 * 0.02));
         return bow * std::pow(std::sin(kPi * t), 0.5);
       },
       [](double t) { return -0.1 * std::pow(std::sin(kPi * t), 0.6); }, 0.03, Part::UpperLip, Part::LowerLip,
       Part::Skin, "border"},
      {w + 0.075, [](double t, double) { return 0.165 * std::pow(std::sin(kPi * t), 0.5); },
       [](double t) { return -0.2 * std::pow(std::sin(kPi * t), 0.6); }, 0.0, Part::Skin, Part::Skin, Part::Skin,
       "skin"},
  };
  std::vector<std::vector<uint32_t>> rings;
  for (const RingShape& r : shapes) {
    // The skin round the lips: the philtrum above, the skin over the chin's top below,
    // the corners' sides (AU14's dimples, AU23 and AU28 move it: au_catalog.h).
    const bool skinRing = std::string_view(r.rowName) == "skin";
    auto region = [&](double y, double x) {
      if (!skinRing) return y >= ym ? Region::UpperLip : Region::LowerLip;
      if (y >= ym) return Region::UpperLip;
      return std::abs(x) < 0.2 ? Region::Chin : Region::LowerLip;
    };
    auto point = [&](double t, bool up, Part part) {
      const double x = r.halfWidth * -std::cos(kPi * t);
      const double y = ym + (up ? r.upper(t, x) : r.lower(t));
      // The lips stand out from the surface, most at the middle, nothing at the corners.
      const double dz = r.dz * std::pow(std::sin(kPi * t), 0.5);
      return b.addSkin({x, y}, part, region(up ? ym : ym - 1e-9, x), dz);
    };
    const uint32_t right = b.addSkin({-r.halfWidth, ym}, r.cornerPart, region(ym, -r.halfWidth));
    std::vector<uint32_t> upper, lower;
    for (int i = 1; i <= kLipPoints; ++i) upper.push_back(point(i / 10.0, true, r.upPart));
    const uint32_t left = b.addSkin({r.halfWidth, ym}, r.cornerPart, region(ym, r.halfWidth));
    for (int i = 1; i <= kLipPoints; ++i) lower.push_back(point(i / 10.0, false, r.downPart));
    rings.push_back(ring(right, upper, left, lower));
    b.row(std::string("mouth_") + r.rowName + "_upper", withCorners(right, upper, left));
    b.row(std::string("mouth_") + r.rowName + "_lower", withCorners(right, lower, left));
    if (std::string_view(r.rowName) == "inner") {
      b.name("mouth_right_corner", right);
      b.name("mouth_left_corner", left);
      b.name("upper_lip_inner", upper[kLipPoints / 2]);
      b.name("lower_lip_inner", lower[kLipPoints / 2]);
    } else if (std::string_view(r.rowName) == "border") {
      b.name("upper_lip_right_peak", upper[kLipPoints / 2 - 1]);
      b.name("upper_lip_left_peak", upper[kLipPoints / 2 + 1]);
      b.name("upper_lip_outer", upper[kLipPoints / 2]);
      b.name("lower_lip_outer", lower[kLipPoints / 2]);
    }
  }
  for (size_t k = 0; k + 1 < rings.size(); ++k) b.ringStrip(rings[k], rings[k + 1]);
  b.delaunaySet.insert(b.delaunaySet.end(), rings.back().begin(), rings.back().end());
  b.holes.push_back(rings.back());

  // The interior: a recessed grid behind the lips, wider than the mouth and reaching
  // well below it, so that the jaw can drop without showing its edge. Its rows follow
  // the lips (face/au_catalog.cpp): the top one the upper lip, the lower ones the jaw.
  const std::array<double, 4> rowY{ym + 0.08, ym, ym - 0.1, ym - 0.22};
  constexpr int kCols = 7;
  std::vector<std::vector<uint32_t>> grid;
  for (size_t r = 0; r < rowY.size(); ++r) {
    std::vector<uint32_t> line;
    for (int c = 0; c < kCols; ++c) {
      const double x = (w + 0.02) * (2.0 * c / (kCols - 1) - 1.0);
      const double y = rowY[r];
      // Deepest in the middle, like the back of a mouth.
      const double z = shape::skinZ(x, y) - 0.09 - 0.05 * (1.0 - std::pow(x / (w + 0.02), 2));
      line.push_back(b.add({x, y, z}, Part::MouthInterior, Region::MouthInterior));
    }
    b.row("mouth_interior_" + std::to_string(r), line);
    grid.push_back(line);
  }
  for (size_t r = 0; r + 1 < grid.size(); ++r)
    for (int c = 0; c + 1 < kCols; ++c) b.quad(grid[r][c], grid[r][c + 1], grid[r + 1][c], grid[r + 1][c + 1]);
}

// ---- Brows and forehead ----------------------------------------------------------
constexpr int kBrowPoints = 7;

double browCentreY(double s) { return 0.33 + 0.05 * std::sin(kPi * s); }
double browX(double s) { return 0.13 + 0.47 * s; }

void buildBrow(Builder& b, int side) {
  const std::string n = sideName(side);
  const Region region = side > 0 ? Region::BrowLeft : Region::BrowRight;
  const char* rowNames[] = {"lower", "centre", "upper"};
  for (int r = 0; r < 3; ++r) {
    std::vector<uint32_t> line;
    for (int i = 0; i < kBrowPoints; ++i) {
      const double s = double(i) / (kBrowPoints - 1);
      const double half = 0.025 * (1.0 - 0.4 * s);  // thinner towards the tail
      const uint32_t v = b.addSkin({side * browX(s), browCentreY(s) + (r - 1) * half}, Part::Brow, region, 0.004);
      line.push_back(v);
      b.delaunaySet.push_back(v);
    }
    b.row("brow_" + n + "_" + rowNames[r], line);
    if (r == 2) {
      b.name("brow_" + n + "_inner", line.front());
      b.name("brow_" + n + "_middle", line[kBrowPoints / 2]);
      b.name("brow_" + n + "_outer", line.back());
    }
  }
  // Two rows of forehead skin above the brow, so that a raised brow carries the
  // forehead with it and folds it, instead of sliding under its neighbours.
  const double lift[] = {0.1, 0.22};
  for (int r = 0; r < 2; ++r) {
    std::vector<uint32_t> line;
    for (int i = 0; i < 5; ++i) {
      const double s = i / 4.0;
      const uint32_t v = b.addSkin({side * browX(s), browCentreY(s) + lift[r]}, Part::Skin, Region::Forehead);
      line.push_back(v);
      b.delaunaySet.push_back(v);
    }
    b.row("forehead_" + n + "_" + std::to_string(r + 1), line);
  }
}

// ---- Nose, cheeks, chin --------------------------------------------------------------
void buildNose(Builder& b) {
  std::vector<uint32_t> nose;
  auto add = [&](double x, double y) {
    const uint32_t v = b.addSkin({x, y}, Part::Nose, Region::Nose);
    nose.push_back(v);
    b.delaunaySet.push_back(v);
    return v;
  };
  b.name("nose_bridge", add(0.0, shape::kEyeY + 0.02));
  add(0.0, 0.05);
  add(0.0, -0.07);
  b.name("nose_tip", add(0.0, shape::kNoseTipY));
  b.name("nose_base", add(0.0, shape::kNoseBaseY));
  for (int side : {-1, 1}) {
    add(side * 0.065, 0.12);
    add(side * 0.08, 0.0);
    add(side * 0.1, -0.12);
    b.name(std::string("nose_") + sideName(side) + "_wing", add(side * 0.17, -0.26));
    add(side * 0.1, -0.3);
  }
  b.row("nose", nose);
}

void buildCheeksAndChin(Builder& b) {
  for (int side : {-1, 1}) {
    const Region region = side > 0 ? Region::CheekLeft : Region::CheekRight;
    std::vector<uint32_t> line;
    for (dvec2 p : {dvec2(0.45, -0.05), dvec2(0.36, -0.2), dvec2(0.52, -0.2)}) {
      const uint32_t v = b.addSkin({side * p.x, p.y}, Part::Skin, region);
      line.push_back(v);
      b.delaunaySet.push_back(v);
    }
    b.row(std::string("cheek_") + sideName(side), line);
  }
  std::vector<uint32_t> chin;
  for (dvec2 p : {dvec2(-0.13, -0.84), dvec2(0.0, -0.86), dvec2(0.13, -0.84)}) {
    const uint32_t v = b.addSkin(p, Part::Skin, Region::Chin);
    chin.push_back(v);
    b.delaunaySet.push_back(v);
  }
  b.row("chin", chin);
}

// ---- Outline and fill ----------------------------------------------------------------
Region regionAt(dvec2 p) {
  const double ax = std::abs(p.x);
  const bool left = p.x > 0;
  if (p.y > 0.3) return Region::Forehead;
  if (ax < 0.2 && p.y > shape::kNoseBaseY - 0.02) return Region::Nose;
  if (ax < 0.35 && p.y >= shape::kMouthY && p.y < shape::kNoseBaseY) return Region::UpperLip;
  if (p.y < shape::kMouthY) {
    if (ax < 0.35 && p.y < -0.72) return Region::Chin;
    if (ax < 0.35) return Region::LowerLip;
    return left ? Region::JawLeft : Region::JawRight;
  }
  return left ? Region::CheekLeft : Region::CheekRight;
}

std::vector<dvec2> buildOutline(Builder& b) {
  std::vector<uint32_t> jaw, top;
  std::vector<dvec2> polygon;
  constexpr int kJawSegments = 22;  // every other point is a contour feature
  for (int k = 0; k <= kJawSegments; ++k) {
    const dvec2 p = shape::jawPoint(kPi * k / kJawSegments);
    const uint32_t v = b.addSkin(p, Part::Skin, regionAt(p));
    jaw.push_back(v);
    polygon.push_back(p);
    if (k % 2 == 0) {
      char name[16];
      std::snprintf(name, sizeof(name), "contour_%02d", k / 2);
      b.name(name, v);
    }
  }
  constexpr int kTopSegments = 16;
  // The jaw ends at the left temple; the arc goes on over the top to the right one.
  for (int j = 1; j < kTopSegments; ++j) {
    const dvec2 p = shape::foreheadPoint(kPi * j / kTopSegments);
    const uint32_t v = b.addSkin(p, Part::Skin, Region::Forehead);
    top.push_back(v);
    polygon.push_back(p);
    if (j == kTopSegments / 2) b.name("forehead_top", v);
  }
  b.row("outline_jaw", jaw);
  b.row("outline_top", top);
  b.delaunaySet.insert(b.delaunaySet.end(), jaw.begin(), jaw.end());
  b.delaunaySet.insert(b.delaunaySet.end(), top.begin(), top.end());
  return polygon;
}

double segmentDistance(dvec2 p, dvec2 a, dvec2 c) {
  const dvec2 d = c - a;
  const double t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0);
  return glm::length(p - (a + t * d));
}
bool insidePolygon(dvec2 p, const std::vector<dvec2>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}
double polygonDistance(dvec2 p, const std::vector<dvec2>& poly) {
  double d = 1e9;
  for (size_t i = 0; i < poly.size(); ++i) d = std::min(d, segmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

// Hexagonal fill of the skin left between the parts, symmetric about x = 0.
void buildFill(Builder& b, const std::vector<dvec2>& outline) {
  constexpr double kSpacing = 0.107;
  constexpr double kFromOutline = 0.05, kFromStructure = 0.06, kFromPoint = 0.065;
  std::vector<std::vector<dvec2>> holePolys;
  for (const auto& h : b.holes) {
    std::vector<dvec2> poly;
    for (uint32_t v : h) poly.push_back(dvec2(b.pos[v]));
    holePolys.push_back(poly);
  }
  const std::vector<uint32_t> placed = b.delaunaySet;
  std::vector<uint32_t> fill;
  for (int j = 0;; ++j) {
    const double y = shape::kChinY + j * kSpacing * std::sqrt(3.0) / 2.0;
    if (y > shape::kTopY) break;
    const double offset = (j % 2) * 0.5 * kSpacing;
    for (int i = -10; i <= 10; ++i) {
      const dvec2 p(i * kSpacing + offset, y);
      if (!insidePolygon(p, outline) || polygonDistance(p, outline) < kFromOutline) continue;
      bool keep = true;
      for (const auto& poly : holePolys)
        if (insidePolygon(p, poly) || polygonDistance(p, poly) < kFromStructure) keep = false;
      for (uint32_t v : placed)
        if (glm::length(dvec2(b.pos[v]) - p) < kFromPoint) keep = false;
      if (!keep) continue;
      fill.push_back(b.addSkin(p, Part::Skin, regionAt(p)));
    }
  }
  b.delaunaySet.insert(b.delaunaySet.end(), fill.begin(), fill.end());
}

void triangulateSkin(Builder& b) {
  std::vector<dvec2> pts;
  for (uint32_t v : b.delaunaySet) pts.push_back(dvec2(b.pos[v]));
  const auto tris = delaunayTriangulate(pts);
  std::vector<std::vector<dvec2>> holePolys;
  for (const auto& h : b.holes) {
    std::vector<dvec2> poly;
    for (uint32_t v : h) poly.push_back(dvec2(b.pos[v]));
    holePolys.push_back(poly);
  }
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& t : tris) {
    const std::array<uint32_t, 3> v{b.delaunaySet[t[0]], b.delaunaySet[t[1]], b.delaunaySet[t[2]]};
    const dvec2 centroid = (dvec2(b.pos[v[0]]) + dvec2(b.pos[v[1]]) + dvec2(b.pos[v[2]])) / 3.0;
    bool inHole = false;
    for (const auto& poly : holePolys) inHole = inHole || insidePolygon(centroid, poly);
    if (inHole) continue;
    b.triangle(v[0], v[1], v[2]);
    for (int e = 0; e < 3; ++e) edges.insert({std::min(v[e], v[(e + 1) % 3]), std::max(v[e], v[(e + 1) % 3])});
  }
  // The structures' outer rings must be edges of the skin triangulation, or the
  // structured and Delaunay parts would overlap or leave a gap.
  for (const auto& h : b.holes)
    for (size_t i = 0; i < h.size(); ++i) {
      const uint32_t a = h[i], c = h[(i + 1) % h.size()];
      if (!edges.count({std::min(a, c), std::max(a, c)}))
        throw Error("generic face: ring edge " + std::to_string(a) + "-" + std::to_string(c) +
                    " is not a Delaunay edge (a point lies too close to it)");
    }
}

}  // namespace

namespace {
// The neutral positions' bounding box in x and y: the uvs' frame.
std::pair<dvec2, dvec2> frontalBox(const std::vector<glm::vec3>& positions) {
  dvec2 lo(1e9), hi(-1e9);
  for (const glm::vec3& p : positions) {
    lo = glm::min(lo, dvec2(p));
    hi = glm::max(hi, dvec2(p));
  }
  return {lo, hi};
}
}  // namespace

glm::dvec2 texturePoint(const FaceMesh& generic, size_t v) {
  const auto [lo, hi] = frontalBox(generic.positions);
  const glm::vec2 uv = generic.uvs.at(v);
  return {lo.x + uv.x * (hi.x - lo.x), hi.y - uv.y * (hi.y - lo.y)};
}

FaceMesh buildGenericFace() {
  Builder b;
  const std::vector<dvec2> outline = buildOutline(b);
  for (int side : {-1, 1}) buildEye(b, side);
  buildMouth(b);
  for (int side : {-1, 1}) buildBrow(b, side);
  buildNose(b);
  buildCheeksAndChin(b);
  buildFill(b, outline);
  triangulateSkin(b);

  FaceMesh mesh;
  for (const dvec3& p : b.pos) mesh.positions.emplace_back(p);
  // Frontal orthographic projection of the neutral face onto its bounding box, v down.
  const auto [lo, hi] = frontalBox(mesh.positions);
  for (const dvec2& t : b.tex) mesh.uvs.emplace_back((t.x - lo.x) / (hi.x - lo.x), (hi.y - t.y) / (hi.y - lo.y));
  for (const auto& t : b.tris) mesh.indices.insert(mesh.indices.end(), t.begin(), t.end());
  mesh.parts = b.parts;
  mesh.regions = b.regions;
  mesh.rows = b.rows;
  auto find = [&](std::string_view name) {
    for (const auto& [n, v] : b.named)
      if (n == name) return v;
    throw Error("generic face: the generator made no point named '" + std::string(name) + "'");
  };
  for (std::string_view name : kFittingPoints) mesh.features.push_back({std::string(name), find(name)});
  for (const char* name : kMeasurementPoints) mesh.features.push_back({name, find(name)});
  return mesh;
}

}  // namespace facsimile::face
