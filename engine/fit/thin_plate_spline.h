// A 2D thin-plate spline (Bookstein 1989, "Principal warps"): the smoothest map
// R² -> R² (least bending energy ∫ f_xx² + 2 f_xy² + f_yy²) that takes given values
// exactly at given centres. It is an affine part plus Σ w_i U(|x - c_i|) with
// U(r) = r² log r²; the weights solve one (n+3)² linear system.
//
// Why it interpolates the face fit (paper §3.1 "all other vertices follow by
// interpolation"): it hits the 39 points exactly, reproduces any affine residual
// without bending, needs no tuning scale (unlike Gaussian radial functions, which
// fall back to zero between far points), and is defined everywhere, so vertices far
// from every point (forehead, ears, the back of the head) move smoothly with their
// neighbours. With 39 centres the solve is a 42×42 system.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

namespace facsimile::fit {

class ThinPlateSpline {
 public:
  // Interpolates `values[i]` at `centres[i]`. Error if there are fewer than three
  // centres, they lie on one line, or two coincide (the system is then singular).
  ThinPlateSpline(const std::vector<glm::dvec2>& centres, const std::vector<glm::dvec2>& values);

  [[nodiscard]] glm::dvec2 operator()(glm::dvec2 x) const;

 private:
  std::vector<glm::dvec2> centres_;
  std::vector<glm::dvec2> weights_;  // one per centre
  glm::dvec2 affine_[3];             // value = a0 + a1 * x + a2 * y
};

}  // namespace facsimile::fit
