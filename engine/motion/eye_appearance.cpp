#include "motion/eye_appearance.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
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
// How far from where the face carries it an eye that does not look as at rest is
// looked for, in the window's rows (0.4 of the eye's width): a face quad that
// mis-tracks a head turn leaves the window that far off an open eye (Megamind's
// animated heads: 5-14 px of 24-33 rows), which then reads as a closure.
constexpr double kReach = 0.6;

FeatureWindow eyeWindow(const std::vector<Point>& faceAtStart, const std::vector<Point>& eyeAtStart) {
  if (faceAtStart.size() != 4 || eyeAtStart.size() != 4) throw Error("EyeAppearance: the face and the eye need 4 corners");
  const Bounds eye = boundsOf(eyeAtStart);
  const double height = eye.height(), centre = 0.5 * (eye.minY + eye.maxY);
  const int rows = std::max(6, static_cast<int>(std::lround((kAbove + kBelow) * height)));
  return FeatureWindow({eye.minX, centre - kAbove * height}, std::max(6, static_cast<int>(std::lround(eye.width()))),
                       rows, std::max(FeatureWindow::kSearch, static_cast<int>(std::lround(kReach * rows))));
}

}  // namespace

EyeAppearance::EyeAppearance(const std::vector<Point>& faceAtStart, const std::vector<Point>& eyeAtStart)
    : faceAtStart_(faceAtStart), window_(eyeWindow(faceAtStart, eyeAtStart)), startCentre_(window_.centre()) {}

Point EyeAppearance::centre(const std::vector<Point>& face) const {
  return window_.centre(fitAffineMap(faceAtStart_, face));
}

// The window moves rigidly with the face: carried by its corners' affine map, which
// the lids' own motion does not move.
void EyeAppearance::learn(const ImageF& image, const std::vector<Point>& face) {
  window_.learn(image, fitAffineMap(faceAtStart_, face));
}

void EyeAppearance::finishLearning() {
  window_.finishLearning();
  scaleTemplates();
}

void EyeAppearance::scaleTemplates() {
  const int rows = window_.rows(), columns = window_.columns();
  const std::vector<float>& neutral = window_.neutralTemplate();
  const double middle = kPivot * (rows - 1);
  scaled_.clear();
  for (double scale = kMinScale; scale <= kMaxScale + 1e-9; scale += kScaleStep)
    for (int shift = -kScaleShift; shift <= kScaleShift; ++shift) {
      // Row r of the window shows the template's row middle + (r - middle - shift) / scale.
      std::vector<float> scaled(neutral.size());
      for (int r = 0; r < rows; ++r) {
        const double from = std::clamp(middle + (r - middle - shift) / scale, 0.0, rows - 1.0);
        const int r0 = static_cast<int>(from), r1 = std::min(rows - 1, r0 + 1);
        const float f = static_cast<float>(from - r0);
        for (int c = 0; c < columns; ++c)
          scaled[static_cast<size_t>(r) * columns + c] = (1.0f - f) * neutral[static_cast<size_t>(r0) * columns + c] +
                                                         f * neutral[static_cast<size_t>(r1) * columns + c];
      }
      normaliseSamples(scaled);
      scaled_.push_back({scale, std::move(scaled)});
    }
}

EyeLook EyeAppearance::scaleMatch(const std::vector<float>& now) const {
  EyeLook best;
  best.match = -2.0;
  for (const auto& [scale, scaled] : scaled_) {
    const double v = dotSamples(scaled, now);
    if (v > best.match) best.match = v, best.openness = scale;
  }
  return best;
}

EyeLook EyeAppearance::look(const ImageF& image, const std::vector<Point>& face) {
  if (!learnt()) return {};
  const std::vector<float> samples = window_.samples(image, fitAffineMap(faceAtStart_, face));
  const std::vector<float> now = window_.part(samples, 0, 0);
  const double similarity = window_.similarity(now);
  // An eye unlike its open self where the window is may be an open eye a little
  // further off: if one within reach looks as at rest, that is the eye this frame.
  // The window itself follows only what it finds near (below): a far match is also
  // where a gaze has taken the iris, and the brows are measured against the window
  // (moving it there, tried: Megamind's AU01/AU02/AU04 at 1 or more in 22/27/30% of
  // their resting frames, against 7/7/20%).
  FeatureWindow::Match found{similarity, 0, 0};
  if (!window_.asAtRest(found)) {
    const FeatureWindow::Match far = window_.bestMatch(samples, similarity, window_.reach());
    if (window_.asAtRest(far)) found = far;
  }
  EyeLook out = scaleMatch(found.dx == 0 && found.dy == 0 ? now : window_.part(samples, found.dx, found.dy));
  out.similarity = found.similarity;
  // Follow the eye where it matches best nearby, as well as at rest.
  window_.follow(window_.bestMatch(samples, similarity));
  return out;
}

}  // namespace facsimile::motion
