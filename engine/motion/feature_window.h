// A feature's picture, in a window that the face carries (issue 19).
//
// What the flow cannot follow, the picture still shows: a lid that closes in two
// frames, lips that part faster than the pyramid reaches. So an eye or the mouth is
// also looked at directly — in a window placed round its first outline and carried
// by the affine map of the face's corners (the feature's own motion does not move
// it), one sample per working-image pixel — and compared with its own neutral
// appearance: the mean of its windows over the neutral frames.
//  - similarity: the normalised cross-correlation (NCC) of the window with that
//    template, 1 for the same picture;
//  - the neutral similarity and its spread: each neutral window against the
//    template of the others, what "at rest" reads like for a window the template has
//    not seen.
// The window follows its feature slowly: where the template matches best a pixel or
// two away, with the match as good as at rest, the window's offset moves a third of
// the way there (a head turn the face's corners carry imperfectly, the face quad's
// slow slide on a real face), but not while the feature is moving — a blink, a word,
// is over before the offset has moved.
#pragma once

#include <vector>

#include "core/image.h"
#include "motion/affine_map.h"
#include "motion/region_pixels.h"

namespace facsimile::motion {

class FeatureWindow {
 public:
  // The window's top-left `origin` and size in the start frame (the estimator's
  // initial regions' frame). `reach`: how far from its offset it is looked for
  // (samples() takes that much more on every side), at least kSearch.
  FeatureWindow(Point origin, int columns, int rows, int reach = kSearch);

  // The window's samples (rows() × columns(), row-major) at its offset, with reach()
  // more on every side, where `toNow` carries the start frame into `image`.
  [[nodiscard]] std::vector<float> samples(const ImageF& image, const AffineMap& toNow) const;
  // The columns() × rows() part of `samples` shifted by (dx, dy) (|d| ≤ reach()),
  // zero-mean and unit-norm.
  [[nodiscard]] std::vector<float> part(const std::vector<float>& samples, int dx, int dy) const;

  // A neutral frame: its window joins the template.
  void learn(const ImageF& image, const AffineMap& toNow);
  // Ends the neutral frames: the template, the neutral similarity and its spread.
  void finishLearning();
  [[nodiscard]] bool learnt() const { return !template_.empty(); }

  // NCC of the template with a normalised part.
  [[nodiscard]] double similarity(const std::vector<float>& part) const;
  // The best match within `within` (≤ reach()) of the window's offset: its NCC and
  // shift, given the NCC at the offset itself (the caller's already).
  struct Match {
    double similarity = -2.0;
    int dx = 0, dy = 0;
  };
  [[nodiscard]] Match bestMatch(const std::vector<float>& samples, double atOffset, int within = kSearch) const;
  // Whether `m` matches about as well as at rest (within kFollowMargin of the
  // neutral similarity).
  [[nodiscard]] bool asAtRest(const Match& m) const { return m.similarity >= neutralSimilarity_ - kFollowMargin; }
  // Moves the offset `rate` of the way towards `best` where it matches about as
  // well as at rest.
  void follow(const Match& best, double rate = kFollowRate);

  // Zero-mean, unit-norm; empty until learnt.
  [[nodiscard]] const std::vector<float>& neutralTemplate() const { return template_; }
  [[nodiscard]] double neutralSimilarity() const { return neutralSimilarity_; }
  [[nodiscard]] double similaritySpread() const { return similaritySpread_; }
  // The window's offset from where the face carries it, in start-frame pixels.
  [[nodiscard]] Point offset() const { return offset_; }
  // Its centre, at its offset, in the start frame and carried by `toNow`.
  [[nodiscard]] Point centre() const;
  [[nodiscard]] Point centre(const AffineMap& toNow) const { return toNow(centre()); }
  [[nodiscard]] int columns() const { return columns_; }
  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] int reach() const { return reach_; }
  // How far the window follows its feature from a frame to the next.
  static constexpr int kSearch = 2;
  // The window follows (a third of the way a frame) only where the best shifted
  // match is within this much of the neutral similarity.
  static constexpr double kFollowMargin = 0.15;
  static constexpr double kFollowRate = 1.0 / 3.0;

 private:
  Point origin_{};
  int columns_ = 0, rows_ = 0, reach_ = kSearch;
  Point offset_{};
  std::vector<std::vector<float>> neutralWindows_;
  std::vector<float> template_;
  double neutralSimilarity_ = 1.0, similaritySpread_ = 0.0;
};

// `v` made zero-mean and unit-norm (all zeros for a flat one).
void normaliseSamples(std::vector<float>& v);
double dotSamples(const std::vector<float>& a, const std::vector<float>& b);

}  // namespace facsimile::motion
