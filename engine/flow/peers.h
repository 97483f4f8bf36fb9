// The optical flows we measure ourselves against, from OpenCV, on the same frames:
// DIS (Kroeger et al. 2016) at its "medium" preset and Farnebäck (2003).
// Same convention as ours: I1(x) ≈ I2(x + U(x)).
#pragma once

#include "core/image.h"

namespace facsimile::flow::peers {

// DIS refuses frames whose width and height are both below this.
constexpr int kMinimumSide = 12;

ImageF disMedium(const ImageF& gray1, const ImageF& gray2);
// OpenCV's documented example parameters: pyramid 0.5, 3 levels, window 15,
// 3 iterations, polynomial n=5, σ=1.2.
ImageF farneback(const ImageF& gray1, const ImageF& gray2);

}  // namespace facsimile::flow::peers
