#include "motion/lip_appearance.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/image_sample.h"
#include "motion/affine_map.h"
#include "motion/profile_shift.h"

namespace facsimile::motion {

namespace {

// The window: the outline's box and kSide of its width beyond each corner,
// kAboveBelow of its height above and below.
constexpr double kSide = 0.3, kAboveBelow = 0.5;
// The middle columns whose row profile holds the borders and the line (the middle
// third of the mouth), and the rows round the line whose column profile holds the
// corners (a third of each lip's height either side).
constexpr double kMiddle = 1.0 / 6.0, kRoundLine = 1.0 / 3.0;
// Each band's reach: half a lip's height (rows) round a border or the line, a
// quarter of the mouth's width round a corner; looked for up to kReach of it, in
// steps of kStep samples.
constexpr double kBorderBand = 0.5, kCornerBand = 0.25, kReach = 0.6, kStep = 0.1;
// The line's ends: the columns from kEndFrom to kEndTo of the mouth's width inside
// each corner.
constexpr double kEndFrom = 0.02, kEndTo = 0.12;
// The narrowest mouth (px) the picture is read on.
constexpr double kSmallest = 12.0;

// How far the band of `now` within `half` samples of `at` has moved against `neutral`
// (profileShift), looked for up to `search` samples each way in steps of kStep;
// `match`, if given, gets the best NCC.
double bandShift(const std::vector<double>& now, const std::vector<double>& neutral, double at, double half,
                 double search, double* match = nullptr) {
  const int from = static_cast<int>(std::floor(at - half)), to = static_cast<int>(std::ceil(at + half)) + 1;
  return profileShift(now, neutral, from, to, static_cast<int>(std::ceil(search / kStep)), kStep, match);
}

}  // namespace

LipAppearance::LipAppearance(const std::vector<Point>& faceAtStart, const std::vector<Point>& mouthAtStart)
    : faceAtStart_(faceAtStart) {
  if (faceAtStart.size() != 4 || mouthAtStart.size() < 4)
    throw Error("LipAppearance: the face needs 4 corners and the mouth an outline of at least 4 points");
  const Bounds box = boundsOf(mouthAtStart);
  // A mouth a few pixels across has no profile to match: never learnt, never read.
  if (box.width() < kSmallest || box.height() < 0.25 * kSmallest) return;
  origin_ = {box.minX - kSide * box.width(), box.minY - kAboveBelow * box.height()};
  columns_ = static_cast<int>(std::lround((1.0 + 2.0 * kSide) * box.width()));
  rows_ = std::max(6, static_cast<int>(std::lround((1.0 + 2.0 * kAboveBelow) * box.height())));
  // The line: the corners' height (the leftmost and rightmost points').
  const auto [lo, hi] = std::minmax_element(mouthAtStart.begin(), mouthAtStart.end(),
                                            [](const Point& a, const Point& b) { return a.x < b.x; });
  left_ = box.minX - origin_.x;
  right_ = box.maxX - origin_.x;
  line_ = 0.5 * (lo->y + hi->y) - origin_.y;
  top_ = box.minY - origin_.y;
  bottom_ = box.maxY - origin_.y;
}

std::vector<float> LipAppearance::window(const ImageF& image, const std::vector<Point>& face) const {
  const AffineMap toNow = fitAffineMap(faceAtStart_, face);
  std::vector<float> out(static_cast<size_t>(columns_) * rows_);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < columns_; ++c) {
      const Point p = toNow({origin_.x + c, origin_.y + r});
      out[static_cast<size_t>(r) * columns_ + c] =
          sampleBilinear(image, static_cast<float>(p.x), static_cast<float>(p.y));
    }
  return out;
}

void LipAppearance::learn(const ImageF& image, const std::vector<Point>& face) {
  if (columns_ == 0) return;
  const std::vector<float> w = window(image, face);
  if (windowSum_.empty()) windowSum_.assign(w.size(), 0.0);
  for (size_t i = 0; i < w.size(); ++i) windowSum_[i] += w[i];
  ++neutralFrames_;
}

void LipAppearance::finishLearning() {
  if (neutralFrames_ == 0) return;
  std::vector<float>& mean = neutral_;
  mean.resize(windowSum_.size());
  for (size_t i = 0; i < windowSum_.size(); ++i) mean[i] = static_cast<float>(windowSum_[i] / neutralFrames_);
  neutralRows_ = middleRows(mean);
  neutralColumns_ = roundLine(mean);
}

double LipAppearance::upperHeight() const {
  return std::max(1.0, line_ - top_);
}
double LipAppearance::lowerHeight() const {
  return std::max(1.0, bottom_ - line_);
}

std::vector<double> LipAppearance::middleRows(const std::vector<float>& w) const {
  const double middle = 0.5 * (left_ + right_), width = right_ - left_;
  return rowProfile(w, rows_, columns_, static_cast<int>(middle - kMiddle * width),
                    static_cast<int>(middle + kMiddle * width) + 1);
}

std::vector<double> LipAppearance::roundLine(const std::vector<float>& w) const {
  return columnProfile(w, rows_, columns_, static_cast<int>(line_ - kRoundLine * upperHeight()),
                       static_cast<int>(line_ + kRoundLine * lowerHeight()) + 1);
}

LipLook LipAppearance::look(const ImageF& image, const std::vector<Point>& face) const {
  LipLook out;
  if (!learnt()) return out;
  const std::vector<float> w = window(image, face);
  const double width = right_ - left_, upperHeight = this->upperHeight(), lowerHeight = this->lowerHeight();
  const std::vector<double> rows = middleRows(w);
  out.match = 1.0;
  const auto rise = [&](double at, double reach) {
    double match = -1.0;
    const double shift = bandShift(rows, neutralRows_, at, reach, kReach * 2.0 * reach, &match);
    out.match = std::min(out.match, match);
    return shift;
  };
  const double lineBand = kBorderBand * std::min(upperHeight, lowerHeight);
  const double lineRise = rise(line_, lineBand);
  const double topRise = rise(top_, kBorderBand * upperHeight), bottomRise = rise(bottom_, kBorderBand * lowerHeight);
  // A border come down towards the line (the upper) or up (the lower), against the
  // line's own move.
  out.upperThin = (lineRise - topRise) / upperHeight;
  out.lowerThin = (bottomRise - lineRise) / lowerHeight;
  const std::vector<double> columns = roundLine(w);
  const double band = kCornerBand * width;
  const auto along = [&](double at) { return bandShift(columns, neutralColumns_, at, band, kReach * band); };
  // A corner moved right by d shows at column c what the neutral showed at c - d:
  // its shift is -d. Each end of the line is looked at where its corner is now.
  const double moved[2] = {-along(left_), -along(right_)};
  for (int side = 0; side < 2; ++side) {
    const double corner = (side == 0 ? left_ : right_) + moved[side], in = side == 0 ? 1.0 : -1.0;
    const double a = corner + in * kEndFrom * width, b = corner + in * kEndTo * width;
    const int c0 = static_cast<int>(std::lround(std::min(a, b))),
              c1 = static_cast<int>(std::lround(std::max(a, b))) + 1;
    // The neutral profile where the corner was at rest: what is at c0..c1 now.
    const double restA = a - moved[side], restB = b - moved[side];
    const int n0 = static_cast<int>(std::lround(std::min(restA, restB))),
              n1 = static_cast<int>(std::lround(std::max(restA, restB))) + 1;
    const std::vector<double> now = rowProfile(w, rows_, columns_, c0, c1),
                              neutral = rowProfile(neutral_, rows_, columns_, n0, n1);
    double match = -1.0;
    out.cornerRise[side] =
        bandShift(now, neutral, line_, 2.0 * lineBand, 2.0 * kReach * 2.0 * lineBand, &match) - lineRise;
    out.endMatch[side] = match;
  }
  return out;
}

}  // namespace facsimile::motion
