// Image pairs with known motion: a real or generated frame warped by an exact
// motion, so flow accuracy can be measured against ground truth (EPE).
//
// Convention as everywhere in flow/: the flow maps frame 1 to frame 2,
// I1(x) = I2(x + U(x)); for a forward map M, U(x) = M(x) - x and I2(y) = I1(M⁻¹(y)).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/image.h"

namespace facsimile::flow {

// A planar (projective) forward map x' = H x in homogeneous pixel coordinates;
// translations and affine maps are special cases.
struct Motion {
  std::array<double, 9> h{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major 3×3

  static Motion translation(double dx, double dy);
  // Affine about the image point (cx, cy): x' = c + A (x - c) + t.
  static Motion affine(double a11, double a12, double a21, double a22, double tx, double ty, double cx, double cy);
  // A homography about (cx, cy): affine part plus perspective terms (p0, p1), as a
  // head turning slightly in depth moves a face (paper eq. 3-4 to first order).
  static Motion planar(double a11, double a12, double a21, double a22, double tx, double ty, double p0, double p1,
                       double cx, double cy);
  [[nodiscard]] std::string describe() const;
};

struct WarpedPair {
  ImageF frame1, frame2;  // grey 0..255
  ImageF truth;           // 2 channels, px
};

// frame2 = frame1 warped by `motion` (bilinear, replicate borders).
WarpedPair warpPair(const ImageF& frame1, const Motion& motion);

// A deterministic textured grey image (multi-scale smooth noise plus a few soft
// shapes): the built-in input when the user gives none.
ImageF makeTexture(int width, int height, uint32_t seed);

}  // namespace facsimile::flow
