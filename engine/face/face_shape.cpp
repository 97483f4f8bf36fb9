// The generic face's height field and outline (see face_shape.h): a sum of smooth
// bumps on a rounded base, each named after the anatomy it stands for. Values are
// chosen by eye against average adult proportions; nothing downstream depends on
// them beyond "plausible and smooth".
#include "face/face_shape.h"

#include <algorithm>
#include <cmath>

namespace facsimile::face::shape {
namespace {

double gauss(double dx, double dy, double sx, double sy) {
  return std::exp(-0.5 * (dx * dx / (sx * sx) + dy * dy / (sy * sy)));
}

// The nose: a ridge along the midline rising from the bridge to the tip, falling
// steeply under the tip to the base, widening as it descends; plus the two alae.
double nose(double x, double y) {
  double height = 0.0, width = 0.085;
  if (y > 0.2) {
    height = 0.03 * std::exp(-std::pow((y - 0.2) / 0.1, 2.0));
    width = 0.045;
  } else if (y >= kNoseTipY) {
    const double f = (0.2 - y) / (0.2 - kNoseTipY);
    height = 0.03 + 0.19 * std::pow(f, 1.3);
    width = 0.045 + 0.04 * f;
  } else {
    height = 0.22 * std::exp(-std::pow((y - kNoseTipY) / 0.07, 2.0));
  }
  const double ridge = height * std::exp(-0.5 * x * x / (width * width));
  const double alae = 0.05 * gauss(std::abs(x) - 0.13, y + 0.24, 0.045, 0.04);
  return ridge + alae;
}

}  // namespace

double skinZ(double x, double y) {
  const double ax = std::abs(x);
  const double base = 0.55 * std::sqrt(std::max(0.02, 1.0 - (x / 0.86) * (x / 0.86))) - 0.1 * y * y;
  const double sockets = -0.045 * gauss(ax - kEyeX, y - kEyeY, 0.13, 0.09);
  const double browRidge = 0.025 * gauss(ax - 0.33, y - 0.33, 0.2, 0.06);
  const double cheekbones = 0.03 * gauss(ax - 0.45, y + 0.02, 0.12, 0.1);
  const double muzzle = 0.05 * gauss(x, y - kMouthY, 0.3, 0.2);
  const double chin = 0.035 * gauss(x, y + 0.87, 0.15, 0.08);
  return base + nose(x, y) + sockets + browRidge + cheekbones + muzzle + chin;
}

glm::dvec2 jawPoint(double theta) {
  // Super-ellipse of exponent 2.4: squarer than an ellipse, as a jaw is.
  constexpr double kExponent = 2.0 / 2.4;
  const double c = std::cos(theta), s = std::sin(theta);
  const double x = -kTempleX * std::copysign(std::pow(std::abs(c), kExponent), c);
  const double y = kTempleY - (kTempleY - kChinY) * std::pow(std::abs(s), kExponent);
  return {x, y};
}

glm::dvec2 foreheadPoint(double phi) {
  return {kTempleX * std::cos(phi), kTempleY + (kTopY - kTempleY) * std::sin(phi)};
}

}  // namespace facsimile::face::shape
