#include "motion/eye_appearance.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "motion/affine_map.h"
#include "motion/profile_shift.h"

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
// The upper lid's rise: the profile of the columns from kMiddleFrom to kMiddleTo of
// the window's width (where the opening is tallest), its rows from kBandFrom of the
// window's height to the pivot matched against the neutral profile shifted by up to
// kLidReach of the window's rows, in steps of kLidStep rows.
constexpr double kMiddleFrom = 0.25, kMiddleTo = 0.75, kBandFrom = 0.05, kLidReach = 0.15, kLidStep = 0.1;
// The lower lid's band, which the upper lid's rise is measured against.
constexpr double kLowerFrom = 0.5, kLowerTo = 0.95;

// The mean over the middle columns of each row of a rows × columns window.
std::vector<double> middleProfile(const std::vector<float>& window, int rows, int columns) {
  const int from = static_cast<int>(kMiddleFrom * columns), to = static_cast<int>(kMiddleTo * columns);
  return rowProfile(window, rows, columns, from, to);
}

// The window is carried by the face's corners, whose quad an expression stretches
// (the planar face model: the surprise's raised brows and dropped jaw, 11% taller):
// the eye, which did not stretch, shows `stretch` times squashed in its rows, and its
// lids closer together. Its profile stretched back about the window's middle (which
// row it is stretched about moves both lids alike, which the lids' measure does not
// count).
std::vector<double> stretchedBack(const std::vector<double>& squashed, double stretch) {
  const int rows = static_cast<int>(squashed.size());
  std::vector<double> profile(rows);
  const double middle = 0.5 * (rows - 1);
  for (int r = 0; r < rows; ++r) {
    const double at = std::clamp(middle + (r - middle) / stretch, 0.0, rows - 1.0);
    const int r0 = static_cast<int>(at), r1 = std::min(rows - 1, r0 + 1);
    profile[r] = squashed[r0] + (at - r0) * (squashed[r1] - squashed[r0]);
  }
  return profile;
}

// How far rows [from, to) of `now` have risen against `neutral`, in kLidStep rows.
double profileRise(const std::vector<double>& now, const std::vector<double>& neutral, int from, int to, int steps) {
  return profileShift(now, neutral, from, to, steps, kLidStep);
}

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
    : faceAtStart_(faceAtStart),
      window_(eyeWindow(faceAtStart, eyeAtStart)),
      startCentre_(window_.centre()),
      quadHeight_(boundsOf(eyeAtStart).height()) {}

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
  neutralProfile_ = middleProfile(window_.neutralTemplate(), window_.rows(), window_.columns());
}

double EyeAppearance::lidRise(const std::vector<float>& now, double stretch) const {
  const int rows = window_.rows();
  const std::vector<double> profile = stretchedBack(middleProfile(now, rows, window_.columns()), stretch);
  const int steps = static_cast<int>(std::lround(kLidReach * rows / kLidStep));
  // The upper lid against the lower one: the window, carried by the face's corners
  // and following its eye a pixel at a time, moves both alike.
  const int pivot = static_cast<int>(std::lround(kPivot * (rows - 1)));
  const double upper = profileRise(profile, neutralProfile_, static_cast<int>(kBandFrom * rows), pivot, steps);
  const double lower = profileRise(profile, neutralProfile_, static_cast<int>(kLowerFrom * rows),
                                   static_cast<int>(kLowerTo * rows), steps);
  return (upper - lower) / quadHeight_;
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

EyeLook EyeAppearance::look(const ImageF& image, const std::vector<Point>& face, double followRate) {
  if (!learnt()) return {};
  const AffineMap toNow = fitAffineMap(faceAtStart_, face);
  const std::vector<float> samples = window_.samples(image, toNow);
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
  const std::vector<float> eye = found.dx == 0 && found.dy == 0 ? now : window_.part(samples, found.dx, found.dy);
  EyeLook out = scaleMatch(eye);
  out.similarity = found.similarity;
  // As much taller than wide as the face's map has made the window.
  out.lidRise = lidRise(eye, heightOverWidth(toNow));
  // Follow the eye where it matches best nearby, as well as at rest.
  window_.follow(window_.bestMatch(samples, similarity), followRate);
  return out;
}

}  // namespace facsimile::motion
