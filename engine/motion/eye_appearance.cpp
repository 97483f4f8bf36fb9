#include "motion/eye_appearance.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/image_sample.h"
#include "motion/affine_map.h"

namespace facsimile::motion {

namespace {

// The window round the eye's first quad: its width, and its height from kAbove of
// the quad's height over its centre to kBelow under it — a closing lid's lash line
// ends below the open eye's middle line, and the brow must stay out.
constexpr double kAbove = 0.65, kBelow = 0.75;
// The template's vertical scales and shifts tried for the openness, and the row it
// is scaled about: 0.7 of the way down the window, about the lower lid's line (the
// quad's bottom edge lies at 0.82), onto which a closing upper lid comes down.
constexpr double kMinScale = 0.3, kMaxScale = 1.6, kScaleStep = 0.05;
constexpr int kScaleShift = 2;
constexpr double kPivot = 0.7;
// The window follows the eye (a third of the way a frame) only where the best
// shifted match is within this much of the neutral similarity.
constexpr double kFollowMargin = 0.15;
constexpr double kFollowRate = 1.0 / 3.0;

// `v` made zero-mean and unit-norm (all zeros for a flat one).
void normalise(std::vector<float>& v) {
  double mean = 0.0;
  for (float x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double norm = 0.0;
  for (float& x : v) {
    x = static_cast<float>(x - mean);
    norm += static_cast<double>(x) * x;
  }
  norm = std::sqrt(norm);
  for (float& x : v) x = norm > 1e-9 ? static_cast<float>(x / norm) : 0.0f;
}

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += static_cast<double>(a[i]) * b[i];
  return s;
}

}  // namespace

EyeAppearance::EyeAppearance(const std::vector<Point>& faceAtStart, const std::vector<Point>& eyeAtStart)
    : faceAtStart_(faceAtStart) {
  if (faceAtStart.size() != 4 || eyeAtStart.size() != 4) throw Error("EyeAppearance: the face and the eye need 4 corners");
  double minX = eyeAtStart[0].x, maxX = minX, minY = eyeAtStart[0].y, maxY = minY;
  for (const Point& p : eyeAtStart) {
    minX = std::min(minX, p.x), maxX = std::max(maxX, p.x);
    minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
  }
  const double height = maxY - minY, centre = 0.5 * (minY + maxY);
  origin_ = {minX, centre - kAbove * height};
  columns_ = std::max(6, static_cast<int>(std::lround(maxX - minX)));
  rows_ = std::max(6, static_cast<int>(std::lround((kAbove + kBelow) * height)));
}

std::vector<float> EyeAppearance::window(const ImageF& image, const std::vector<Point>& face) const {
  // From the start frame to this one: where the face's corners are now.
  const AffineMap toNow = fitAffineMap(faceAtStart_, face);
  const int w = columns_ + 2 * kSearch, h = rows_ + 2 * kSearch;
  std::vector<float> samples(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const Point p = toNow({origin_.x + offset_.x + c - kSearch, origin_.y + offset_.y + r - kSearch});
      samples[static_cast<size_t>(r) * w + c] = sampleBilinear(image, static_cast<float>(p.x), static_cast<float>(p.y));
    }
  return samples;
}

namespace {

// The columns×rows part of `samples` (a window with `search` more on every side)
// shifted by (dx, dy), normalised.
std::vector<float> part(const std::vector<float>& samples, int columns, int rows, int search, int dx, int dy) {
  const int w = columns + 2 * search;
  std::vector<float> out(static_cast<size_t>(columns) * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c)
      out[static_cast<size_t>(r) * columns + c] = samples[static_cast<size_t>(r + search + dy) * w + c + search + dx];
  normalise(out);
  return out;
}

}  // namespace

void EyeAppearance::learn(const ImageF& image, const std::vector<Point>& face) {
  neutralWindows_.push_back(part(window(image, face), columns_, rows_, kSearch, 0, 0));
}

void EyeAppearance::finishLearning() {
  if (neutralWindows_.empty()) throw Error("EyeAppearance: no neutral frame to learn the open eye from");
  const size_t n = neutralWindows_.size(), size = neutralWindows_[0].size();
  std::vector<float> sum(size, 0.0f);
  for (const auto& w : neutralWindows_)
    for (size_t i = 0; i < size; ++i) sum[i] += w[i];
  // Each neutral window against the template of the others: what "at rest" reads
  // like for a window the template has not seen.
  double s = 0.0, ss = 0.0;
  for (const auto& w : neutralWindows_) {
    std::vector<float> others(size);
    for (size_t i = 0; i < size; ++i) others[i] = n > 1 ? sum[i] - w[i] : sum[i];
    normalise(others);
    const double v = dot(others, w);
    s += v, ss += v * v;
  }
  neutralSimilarity_ = s / n;
  similaritySpread_ = std::sqrt(std::max(0.0, ss / n - neutralSimilarity_ * neutralSimilarity_));
  template_ = sum;
  normalise(template_);
  neutralWindows_.clear();
  scaleTemplates();
}

double EyeAppearance::similarityAt(const std::vector<float>& samples, int dx, int dy) const {
  return dot(template_, part(samples, columns_, rows_, kSearch, dx, dy));
}

void EyeAppearance::scaleTemplates() {
  const double middle = kPivot * (rows_ - 1);
  scaled_.clear();
  for (double scale = kMinScale; scale <= kMaxScale + 1e-9; scale += kScaleStep)
    for (int shift = -kScaleShift; shift <= kScaleShift; ++shift) {
      // Row r of the window shows the template's row middle + (r - middle - shift) / scale.
      std::vector<float> scaled(template_.size());
      for (int r = 0; r < rows_; ++r) {
        const double from = std::clamp(middle + (r - middle - shift) / scale, 0.0, rows_ - 1.0);
        const int r0 = static_cast<int>(from), r1 = std::min(rows_ - 1, r0 + 1);
        const float f = static_cast<float>(from - r0);
        for (int c = 0; c < columns_; ++c)
          scaled[static_cast<size_t>(r) * columns_ + c] = (1.0f - f) * template_[static_cast<size_t>(r0) * columns_ + c] +
                                                          f * template_[static_cast<size_t>(r1) * columns_ + c];
      }
      normalise(scaled);
      scaled_.push_back({scale, std::move(scaled)});
    }
}

EyeLook EyeAppearance::scaleMatch(const std::vector<float>& now) const {
  EyeLook best;
  best.match = -2.0;
  for (const auto& [scale, scaled] : scaled_) {
    const double v = dot(scaled, now);
    if (v > best.match) best.match = v, best.openness = scale;
  }
  return best;
}

EyeLook EyeAppearance::look(const ImageF& image, const std::vector<Point>& face) {
  if (!learnt()) return {};
  const std::vector<float> samples = window(image, face);
  const std::vector<float> now = part(samples, columns_, rows_, kSearch, 0, 0);
  EyeLook out = scaleMatch(now);
  out.similarity = dot(template_, now);
  // Follow the eye where it matches best nearby, as well as at rest.
  double best = out.similarity;
  int bestX = 0, bestY = 0;
  for (int dy = -kSearch; dy <= kSearch; ++dy)
    for (int dx = -kSearch; dx <= kSearch; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double v = similarityAt(samples, dx, dy);
      if (v > best) best = v, bestX = dx, bestY = dy;
    }
  if (best >= neutralSimilarity_ - kFollowMargin) {
    offset_.x += kFollowRate * bestX;
    offset_.y += kFollowRate * bestY;
  }
  return out;
}

}  // namespace facsimile::motion
