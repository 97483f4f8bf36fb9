// A 2D affine map fitted by least squares to point pairs: how the face's four
// corners moved, used to take the head's motion out of a feature's shape.
#pragma once

#include <vector>

#include "motion/region_pixels.h"

namespace facsimile::motion {

struct AffineMap {
  double m[6] = {1, 0, 0, 0, 1, 0};  // x' = m0 x + m1 y + m2, y' = m3 x + m4 y + m5
  [[nodiscard]] Point operator()(const Point& p) const {
    return {m[0] * p.x + m[1] * p.y + m[2], m[3] * p.x + m[4] * p.y + m[5]};
  }
};

// The map that takes `from[i]` closest to `to[i]` (three or more points, not all on
// a line; otherwise the identity).
AffineMap fitAffineMap(const std::vector<Point>& from, const std::vector<Point>& to);

// How much taller than wide `map` makes what it carries: the length it gives a unit
// step down over the length it gives a unit step across (1 for a similarity).
double heightOverWidth(const AffineMap& map);

}  // namespace facsimile::motion
