#include "motion/anthropometric.h"

namespace facsimile::motion {

std::vector<Point> eyeQuad(double cx, double cy, double w, double h) {
  return {{cx - w / 2, cy - h / 2}, {cx + w / 2, cy - h / 2}, {cx + w / 2, cy + h / 2}, {cx - w / 2, cy + h / 2}};
}

// An arch: thicker in the middle, its ends lower than its top.
std::vector<Point> browOutline(double cx, double cy, double w, double h) {
  return {{cx - w / 2, cy + 0.1 * h},  {cx - w / 6, cy - 0.5 * h}, {cx + w / 6, cy - 0.5 * h},
          {cx + w / 2, cy + 0.1 * h},  {cx + w / 2, cy + 0.5 * h}, {cx + w / 6, cy + 0.1 * h},
          {cx - w / 6, cy + 0.1 * h},  {cx - w / 2, cy + 0.5 * h}};
}

// Lips: corners at mid-height, the upper lip's bow and the lower lip's curve, each
// lip with a point in its middle.
std::vector<Point> mouthOutline(double cx, double cy, double w, double h) {
  return {{cx - w / 2, cy},            {cx - w / 4, cy - 0.45 * h}, {cx, cy - 0.35 * h},
          {cx + w / 4, cy - 0.45 * h}, {cx + w / 2, cy},            {cx + w / 4, cy + 0.43 * h},
          {cx, cy + 0.5 * h},          {cx - w / 4, cy + 0.43 * h}};
}

namespace {

// The face quad inside its box: its top corners kQuadSide in from the box's sides,
// the bottom ones kQuadFoot, from kQuadTop to kQuadBottom down.
constexpr double kQuadSide = 0.06, kQuadFoot = 0.10, kQuadTop = 0.06, kQuadBottom = 0.98;

}  // namespace

FaceBox faceBoxOf(const std::vector<Point>& quad) {
  if (quad.empty()) return {};
  const Bounds b = boundsOf(quad);
  const double w = b.width() / (1.0 - 2.0 * kQuadSide), h = b.height() / (kQuadBottom - kQuadTop);
  return {b.minX - kQuadSide * w, b.minY - kQuadTop * h, w, h};
}

FaceRegions anthropometricRegions(const FaceBox& b) {
  FaceRegions r;
  const double x = b.x, y = b.y, w = b.width, h = b.height;
  r[RegionId::Face] = {{x + kQuadSide * w, y + kQuadTop * h},
                       {x + (1.0 - kQuadSide) * w, y + kQuadTop * h},
                       {x + (1.0 - kQuadFoot) * w, y + kQuadBottom * h},
                       {x + kQuadFoot * w, y + kQuadBottom * h}};
  // Subject's right is the image's left.
  const double eyeY = y + 0.40 * h, eyeW = 0.24 * w, eyeH = 0.11 * h;
  r[RegionId::EyeRight] = eyeQuad(x + 0.30 * w, eyeY, eyeW, eyeH);
  r[RegionId::EyeLeft] = eyeQuad(x + 0.70 * w, eyeY, eyeW, eyeH);
  const double browY = y + 0.29 * h, browW = 0.27 * w, browH = 0.07 * h;
  r[RegionId::BrowRight] = browOutline(x + 0.30 * w, browY, browW, browH);
  r[RegionId::BrowLeft] = browOutline(x + 0.70 * w, browY, browW, browH);
  r[RegionId::Mouth] = mouthOutline(x + 0.50 * w, y + 0.78 * h, 0.38 * w, 0.14 * h);
  return r;
}

}  // namespace facsimile::motion
