#include "face/skin_texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/error.h"
#include "face/feature_points.h"

namespace facsimile::face {

namespace {

using glm::dvec2;
using glm::dvec3;

// --- deterministic noise ---------------------------------------------------------

// Chris Wellons' "lowbias32" integer mix: every input bit reaches every output bit.
uint32_t mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

double lattice(int64_t i, int64_t j, uint32_t seed) {
  const uint32_t h = mix(static_cast<uint32_t>(i) ^ mix(static_cast<uint32_t>(j) ^ mix(seed)));
  return h * (1.0 / 4294967296.0);  // 0..1
}

double fade(double t) { return t * t * (3.0 - 2.0 * t); }

// Value noise in -1..1 with features `wavelength` apart (face units).
double noise(dvec2 p, double wavelength, uint32_t seed) {
  const double x = p.x / wavelength, y = p.y / wavelength;
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy);
  const double tx = fade(x - fx), ty = fade(y - fy);
  const double a = lattice(i, j, seed), b = lattice(i + 1, j, seed);
  const double c = lattice(i, j + 1, seed), d = lattice(i + 1, j + 1, seed);
  return 2.0 * ((a + (b - a) * tx) * (1 - ty) + (c + (d - c) * tx) * ty) - 1.0;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// --- colour ---------------------------------------------------------------------

void blend(dvec3& colour, const dvec3& over, double alpha) { colour += (over - colour) * std::clamp(alpha, 0.0, 1.0); }

// --- the face's geometry in face units --------------------------------------------

// uv -> face units, per axis, fitted over the 39 points: the uvs are the neutral
// face's frontal projection normalised to its bounding box, so each axis is linear.
struct UvFrame {
  double ax = 0, bx = 1, ay = 0, by = -1;
  [[nodiscard]] dvec2 toFace(dvec2 uv) const { return {ax + bx * uv.x, ay + by * uv.y}; }
};

void fitAxis(const std::vector<double>& u, const std::vector<double>& x, double& a, double& b) {
  const double n = static_cast<double>(u.size());
  double mu = 0, mx = 0;
  for (size_t i = 0; i < u.size(); ++i) mu += u[i], mx += x[i];
  mu /= n, mx /= n;
  double suu = 0, sux = 0;
  for (size_t i = 0; i < u.size(); ++i) suu += (u[i] - mu) * (u[i] - mu), sux += (u[i] - mu) * (x[i] - mx);
  if (suu <= 0) throw Error("skin texture: the fitting points' texture coordinates do not spread");
  b = sux / suu;
  a = mx - b * mu;
}

// A local frame along a feature's axis (eye corner to corner, mouth corner to
// corner): s from 0 at `from` to 1 at `to`, t up (face units) perpendicular to it.
struct AxisFrame {
  dvec2 origin, along, up;
  double length = 1;
  AxisFrame(dvec2 from, dvec2 to) : origin(from) {
    length = std::max(glm::length(to - from), 1e-9);
    along = (to - from) / length;
    up = {-along.y, along.x};
    if (up.y < 0) up = -up;
  }
  [[nodiscard]] dvec2 local(dvec2 p) const { return {glm::dot(p - origin, along) / length, glm::dot(p - origin, up)}; }
};

// The height at s of the arc through (0,0), (peak.x, peak.y), (1,0).
double arc(double s, dvec2 peak) {
  const double a = std::clamp(peak.x, 0.05, 0.95);
  return peak.y * s * (1 - s) / (a * (1 - a));
}

// Piecewise linear through (0,0), the knots (by increasing s), (1,0).
double polyline(double s, const std::vector<dvec2>& knots) {
  dvec2 previous{0, 0};
  for (const dvec2& k : knots) {
    if (s <= k.x) return previous.y + (k.y - previous.y) * (s - previous.x) / std::max(k.x - previous.x, 1e-9);
    previous = k;
  }
  return previous.y * (1 - s) / std::max(1 - previous.x, 1e-9);
}

// Distance from p to the segment ab, and where along it (0..1) the nearest point is.
double segmentDistance(dvec2 p, dvec2 a, dvec2 b, double& along) {
  const dvec2 ab = b - a;
  along = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-18), 0.0, 1.0);
  return glm::length(p - (a + ab * along));
}

struct Features {
  std::array<dvec2, kFittingPointCount> p{};
  [[nodiscard]] dvec2 operator[](std::string_view name) const {
    for (int i = 0; i < kFittingPointCount; ++i)
      if (kFittingPoints[i] == name) return p[i];
    throw Error("skin texture: no fitting point '" + std::string(name) + "'");
  }
};

// --- the layers, each painting over the last ---------------------------------------

constexpr dvec3 kSkin{222, 170, 140};
constexpr dvec3 kCheek{232, 160, 135};
constexpr dvec3 kBrow{66, 46, 36};
constexpr dvec3 kLash{34, 24, 24};
constexpr dvec3 kSclera{236, 230, 224};
constexpr dvec3 kCaruncle{214, 150, 146};
constexpr dvec3 kIris{92, 68, 46};
constexpr dvec3 kPupil{16, 12, 12};
constexpr dvec3 kLip{176, 88, 88};
constexpr dvec3 kMouth{66, 26, 32};
constexpr dvec3 kNostril{92, 48, 44};

// Skin: a tone with redder cheeks, then detail at four scales (0.3 down to 0.012
// face units, i.e. 3 texels at 512) and sparse pores: the flow needs texture at
// every pixel of a rendered face, not only at its features.
dvec3 skin(dvec2 p, const Features& f) {
  dvec3 c = kSkin;
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    const dvec2 centre = 0.5 * (f["eye_" + s + "_bottom"] + f["mouth_" + s + "_corner"]) +
                         0.3 * (f["eye_" + s + "_outer"] - f["eye_" + s + "_inner"]);
    blend(c, kCheek, 0.8 * (1 - smoothstep(0.0, 0.35, glm::length(p - centre))));
  }
  const double detail = 0.35 * noise(p, 0.3, 1) + 0.25 * noise(p, 0.1, 2) + 0.3 * noise(p, 0.03, 3) + 0.3 * noise(p, 0.012, 4);
  const double pore = lattice(static_cast<int64_t>(std::floor(p.x / 0.008)), static_cast<int64_t>(std::floor(p.y / 0.008)), 5) > 0.92 ? -0.08 : 0.0;
  return c * (1.0 + 0.11 * detail + pore);
}

// Brows: a band along inner -> middle -> outer, thick at the inner end and tapering,
// drawn as hairs (noise fast across the brow, slow along it).
void brow(dvec3& c, dvec2 p, const Features& f, const std::string& side) {
  const dvec2 inner = f["brow_" + side + "_inner"], middle = f["brow_" + side + "_middle"], outer = f["brow_" + side + "_outer"];
  double t1 = 0, t2 = 0;
  const double d1 = segmentDistance(p, inner, middle, t1), d2 = segmentDistance(p, middle, outer, t2);
  const bool first = d1 <= d2;
  const double d = first ? d1 : d2;
  const double t = first ? 0.5 * t1 : 0.5 + 0.5 * t2;  // 0 inner .. 1 outer
  const double half = 0.05 * (1 - t) + 0.018 * t;
  const double cover = 1 - smoothstep(0.6 * half, half, d);
  if (cover <= 0) return;
  const dvec2 dir = glm::normalize(first ? middle - inner : outer - middle);
  const dvec2 q{glm::dot(p, dir), glm::dot(p, dvec2{-dir.y, dir.x})};
  const double hair = noise({q.x / 10.0, q.y}, 0.006, 6);  // stretched 10x along the brow
  blend(c, kBrow * (1 + 0.25 * hair), cover * (0.8 + 0.2 * hair));
}

// Eyes: the opening between the lid margins (arcs through the corners and the top or
// bottom point) holds the white, the iris and the pupil; above the upper margin a
// darker lid and the lash line, a fainter line under the lower margin.
void eye(dvec3& c, dvec2 p, const Features& f, const std::string& side) {
  const dvec2 inner = f["eye_" + side + "_inner"], outer = f["eye_" + side + "_outer"];
  const dvec2 top = f["eye_" + side + "_top"], bottom = f["eye_" + side + "_bottom"];
  const AxisFrame frame(inner, outer);
  const dvec2 q = frame.local(p);
  if (q.x < -0.2 || q.x > 1.2) return;
  const double s = std::clamp(q.x, 0.0, 1.0);
  const double upper = arc(s, frame.local(top)), lower = arc(s, frame.local(bottom));
  const double opening = std::max(upper - lower, 1e-6), width = frame.length;
  // The lid above the margin: a soft shadow up to the crease.
  const double lid = (q.x > 0 && q.x < 1) ? 1 - smoothstep(0.0, 0.5 * opening + 0.02, q.y - upper) : 0;
  if (q.y > upper) blend(c, c * dvec3(0.9, 0.85, 0.88), 0.7 * lid);
  if (q.x > 0 && q.x < 1 && q.y < upper && q.y > lower) {
    dvec3 ball = q.x < 0.08 ? kCaruncle : kSclera;
    const dvec2 centre = 0.5 * (top + bottom);
    const double r = std::min(0.21 * width, 0.75 * glm::distance(top, bottom));
    const double d = glm::length(p - centre);
    const double speckle = noise(p, 0.004, 7);
    blend(ball, kIris * (1 + 0.2 * speckle) * (0.75 + 0.25 * smoothstep(r, 0.6 * r, d)), 1 - smoothstep(0.92 * r, r, d));
    blend(ball, kPupil, 1 - smoothstep(0.38 * r, 0.44 * r, d));
    c = ball;
  }
  // Lash lines, thicker towards the outer corner.
  if (q.x > -0.03 && q.x < 1.06) {
    const double lash = 0.006 + 0.006 * s;
    // Above the margin only: inside the opening is the eye, which a lid raised
    // over the eyeball (AU05) uncovers (generic_face.cpp).
    if (q.y >= upper) blend(c, kLash, 1 - smoothstep(lash, 1.6 * lash, q.y - upper));
    blend(c, kLash, 0.45 * (1 - smoothstep(0.0015, 0.004, std::abs(q.y - lower))));
  }
}

// Lips: the upper lip between its inner arc and its outer line through the peaks
// (Cupid's bow), the lower between its inner and outer arcs; between the inner
// arcs, the mouth's dark opening, with a dark line where closed lips meet.
void mouth(dvec3& c, dvec2 p, const Features& f) {
  const AxisFrame frame(f["mouth_right_corner"], f["mouth_left_corner"]);
  const dvec2 q = frame.local(p);
  if (q.x < -0.05 || q.x > 1.05) return;
  const double s = std::clamp(q.x, 0.0, 1.0);
  const double upperOuter = polyline(s, {frame.local(f["upper_lip_right_peak"]), frame.local(f["upper_lip_outer"]),
                                         frame.local(f["upper_lip_left_peak"])});
  const double upperInner = arc(s, frame.local(f["upper_lip_inner"]));
  const double lowerInner = arc(s, frame.local(f["lower_lip_inner"]));
  const double lowerOuter = arc(s, frame.local(f["lower_lip_outer"]));
  const double edge = 0.006;  // the lips' soft border, face units
  const double inside = std::min(smoothstep(-edge, edge, upperOuter - q.y), smoothstep(-edge, edge, q.y - lowerOuter)) *
                        (1 - smoothstep(0.0, 0.04, std::abs(q.x - 0.5) - 0.5));
  if (inside > 0) {
    const double lines = noise({q.x * frame.length, q.y / 8.0}, 0.005, 8);  // the lips' fine vertical lines
    const double lower = q.y < 0.5 * (upperInner + lowerInner) ? 1.08 : 1.0;
    blend(c, kLip * lower * (1 + 0.08 * lines), inside);
  }
  const double mid = 0.5 * (upperInner + lowerInner), gap = std::max(upperInner - lowerInner, 0.0);
  if (q.x > 0.02 && q.x < 0.98) blend(c, kMouth, 1 - smoothstep(0.5 * gap + 0.002, 0.5 * gap + 0.005, std::abs(q.y - mid)));
}

// Nostrils: dark ellipses between each wing and the base of the nose.
void nostrils(dvec3& c, dvec2 p, const Features& f) {
  const dvec2 base = f["nose_base"];
  for (const char* side : {"left", "right"}) {
    const dvec2 wing = f[std::string("nose_") + side + "_wing"];
    const double span = glm::distance(wing, base);
    const AxisFrame frame(wing, base);
    const dvec2 centre = wing + 0.55 * (base - wing) + dvec2(0, 0.12 * span);
    const dvec2 d{glm::dot(p - centre, frame.along) / (0.3 * span), glm::dot(p - centre, frame.up) / (0.13 * span)};
    blend(c, kNostril, 1 - smoothstep(0.8, 1.0, glm::length(d)));
  }
}

}  // namespace

ImageRGBA generateSkinTexture(const FaceMesh& mesh, int size) {
  if (size < 16 || size > 8192) throw Error("skin texture: size " + std::to_string(size) + " outside 16..8192");
  Features f;
  std::vector<double> us, vs, xs, ys;
  for (int i = 0; i < kFittingPointCount; ++i) {
    const uint32_t v = mesh.vertex(kFittingPoints[i]);
    if (v >= mesh.uvs.size()) throw Error("skin texture: the mesh has no texture coordinates for '" + std::string(kFittingPoints[i]) + "'");
    us.push_back(mesh.uvs[v].x), vs.push_back(mesh.uvs[v].y);
    xs.push_back(mesh.positions[v].x), ys.push_back(mesh.positions[v].y);
  }
  UvFrame frame;
  fitAxis(us, xs, frame.ax, frame.bx);
  fitAxis(vs, ys, frame.ay, frame.by);
  for (int i = 0; i < kFittingPointCount; ++i) f.p[i] = {xs[i], ys[i]};

  ImageRGBA image(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const dvec2 p = frame.toFace({(x + 0.5) / size, (y + 0.5) / size});
      dvec3 c = skin(p, f);
      nostrils(c, p, f);
      mouth(c, p, f);
      for (const char* side : {"left", "right"}) {
        brow(c, p, f, side);
        eye(c, p, f, side);
      }
      uint8_t* px = image.at(x, y);
      for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::lround(std::clamp(c[k], 0.0, 255.0)));
      px[3] = 255;
    }
  return image;
}

}  // namespace facsimile::face
