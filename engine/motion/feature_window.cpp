#include "motion/feature_window.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/image_sample.h"

namespace facsimile::motion {

void normaliseSamples(std::vector<float>& v) {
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

double dotSamples(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += static_cast<double>(a[i]) * b[i];
  return s;
}

FeatureWindow::FeatureWindow(Point origin, int columns, int rows, int reach)
    : origin_(origin), columns_(columns), rows_(rows), reach_(reach) {
  if (columns < 1 || rows < 1) throw Error("FeatureWindow: an empty window");
  if (reach < kSearch) throw Error("FeatureWindow: a reach under the frame-to-frame search");
}

std::vector<float> FeatureWindow::samples(const ImageF& image, const AffineMap& toNow) const {
  const int w = columns_ + 2 * reach_, h = rows_ + 2 * reach_;
  std::vector<float> out(static_cast<size_t>(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const Point p = toNow({origin_.x + offset_.x + c - reach_, origin_.y + offset_.y + r - reach_});
      out[static_cast<size_t>(r) * w + c] = sampleBilinear(image, static_cast<float>(p.x), static_cast<float>(p.y));
    }
  return out;
}

Point FeatureWindow::centre() const {
  return {origin_.x + offset_.x + 0.5 * (columns_ - 1), origin_.y + offset_.y + 0.5 * (rows_ - 1)};
}

std::vector<float> FeatureWindow::part(const std::vector<float>& samples, int dx, int dy) const {
  const int w = columns_ + 2 * reach_;
  std::vector<float> out(static_cast<size_t>(columns_) * rows_);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < columns_; ++c)
      out[static_cast<size_t>(r) * columns_ + c] = samples[static_cast<size_t>(r + reach_ + dy) * w + c + reach_ + dx];
  normaliseSamples(out);
  return out;
}

void FeatureWindow::learn(const ImageF& image, const AffineMap& toNow) {
  neutralWindows_.push_back(part(samples(image, toNow), 0, 0));
}

void FeatureWindow::finishLearning() {
  if (neutralWindows_.empty()) throw Error("FeatureWindow: no neutral frame to learn the feature's picture from");
  const size_t n = neutralWindows_.size(), size = neutralWindows_[0].size();
  std::vector<float> sum(size, 0.0f);
  for (const auto& w : neutralWindows_)
    for (size_t i = 0; i < size; ++i) sum[i] += w[i];
  double s = 0.0, ss = 0.0;
  for (const auto& w : neutralWindows_) {
    std::vector<float> others(size);
    for (size_t i = 0; i < size; ++i) others[i] = n > 1 ? sum[i] - w[i] : sum[i];
    normaliseSamples(others);
    const double v = dotSamples(others, w);
    s += v, ss += v * v;
  }
  neutralSimilarity_ = s / n;
  similaritySpread_ = std::sqrt(std::max(0.0, ss / n - neutralSimilarity_ * neutralSimilarity_));
  template_ = sum;
  normaliseSamples(template_);
  neutralWindows_.clear();
}

double FeatureWindow::similarity(const std::vector<float>& part) const { return dotSamples(template_, part); }

FeatureWindow::Match FeatureWindow::bestMatch(const std::vector<float>& samples, double atOffset, int within) const {
  within = std::clamp(within, 0, reach_);
  // Every shift's NCC at once: OpenCV's normalised correlation coefficient is the
  // dot product of the zero-mean, unit-norm part with the template (similarity()),
  // at a small fraction of the cost of normalising each part apart.
  const int w = columns_ + 2 * reach_, h = rows_ + 2 * reach_;
  const cv::Mat all(h, w, CV_32F, const_cast<float*>(samples.data()));
  const cv::Mat area = all(cv::Rect(reach_ - within, reach_ - within, columns_ + 2 * within, rows_ + 2 * within));
  const cv::Mat pattern(rows_, columns_, CV_32F, const_cast<float*>(template_.data()));
  cv::Mat scores;
  cv::matchTemplate(area, pattern, scores, cv::TM_CCOEFF_NORMED);
  // The unshifted window wins a tie: the offset moves only for a better match.
  Match best{atOffset, 0, 0};
  for (int dy = -within; dy <= within; ++dy)
    for (int dx = -within; dx <= within; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double v = scores.at<float>(dy + within, dx + within);
      if (v > best.similarity) best = {v, dx, dy};
    }
  return best;
}

void FeatureWindow::follow(const Match& best, double rate) {
  if (asAtRest(best)) {
    offset_.x += rate * best.dx;
    offset_.y += rate * best.dy;
  }
}

}  // namespace facsimile::motion
