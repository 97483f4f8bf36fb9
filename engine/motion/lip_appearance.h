// The lips' picture (issue 20): how thick their red is above and below the line, how
// far the corners have come in, and the skin's shading just beyond each corner, each
// against the lips' own neutral picture.
//
// The lip family — AU18 pucker, AU23 tightener, AU24 pressor, AU28 suck — moves the
// mouth outline by a few pixels in nearly the same way, and the flow, losing the lips
// as they thin or roll in, reads that no better (the closed loop's AU28 lifted the
// tracked outline's corner as if smiling, AU12_R 3.3). What tells them apart is on the
// picture: how much of the lips' red is left (AU28's all but gone, AU24's and AU23's
// a little thinner, AU18's as it was) and whether the ends of their line rose. So the
// mouth is looked at in a window round its first outline, carried by the face's
// corners (the lips' own motion does not move it), and its neutral picture is the
// mean of its windows over the neutral frames. In a later frame:
//  - each border of the red (the upper lip's top edge, the lower lip's bottom edge)
//    and the line where the lips meet are found again as the vertical shift of the
//    neutral profile of the mouth's middle columns that matches each band best
//    (profile_shift.h), to a tenth of a row; each lip's thinning is its border's
//    shift towards the line against the line's own;
//  - each corner as the horizontal shift of the profile of the rows round the line
//    (the dark line ends there), and each end of the line — the rows' profile of the
//    columns just inside the corner, moved with it — as its rise against the line's
//    middle: a smile lifts it.
#pragma once

#include <vector>

#include "core/image.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

struct LipLook {
  // The red's thinning: each lip's border come towards the line, in that lip's first
  // heights (0 at rest, 1 where the border has reached the line).
  double upperThin = 0, lowerThin = 0;
  // How well the borders and the line were found again: the lowest of their bands'
  // best NCC with the neutral profile (1 at rest; low where the lips are not there to
  // be found — a mouth open on its teeth).
  double match = 1.0;
  // Each corner's line risen against the middle's (start-frame pixels, up positive),
  // the image's left then right: a smile lifts the line's ends.
  double cornerRise[2] = {0, 0};
  double endMatch[2] = {1, 1};  // how well each end of the line was found again (its band's best NCC)
};

class LipAppearance {
 public:
  // `faceAtStart`: the face quad; `mouthAtStart`: the mouth's first outline (any order).
  LipAppearance(const std::vector<Point>& faceAtStart, const std::vector<Point>& mouthAtStart);

  // A neutral frame: its window joins the neutral picture (`face`: the face quad now).
  void learn(const ImageF& image, const std::vector<Point>& face);
  void finishLearning();
  [[nodiscard]] bool learnt() const { return !neutralRows_.empty(); }
  // The lips in `image` where the face quad is `face` (after finishLearning()).
  [[nodiscard]] LipLook look(const ImageF& image, const std::vector<Point>& face) const;

 private:
  [[nodiscard]] std::vector<float> window(const ImageF& image, const std::vector<Point>& face) const;
  // Each lip's first height at the middle (rows, at least one).
  [[nodiscard]] double upperHeight() const;
  [[nodiscard]] double lowerHeight() const;
  // A window's profiles: the middle columns' mean of each row (the borders and the
  // line), and the rows round the line's mean of each column (the corners).
  [[nodiscard]] std::vector<double> middleRows(const std::vector<float>& w) const;
  [[nodiscard]] std::vector<double> roundLine(const std::vector<float>& w) const;

  std::vector<Point> faceAtStart_;
  Point origin_{};  // the window's top-left in the start frame
  int columns_ = 0, rows_ = 0;
  // The first outline in the window's samples: the corners' columns, the line's row,
  // the upper lip's top and the lower lip's bottom rows.
  double left_ = 0, right_ = 0, line_ = 0, top_ = 0, bottom_ = 0;
  std::vector<double> windowSum_;
  int neutralFrames_ = 0;
  std::vector<float> neutral_;  // the mean window
  std::vector<double> neutralRows_, neutralColumns_;
};

}  // namespace facsimile::motion
