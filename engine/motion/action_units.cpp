#include "motion/action_units.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace facsimile::motion {

namespace {

// What a frame-to-frame motion must exceed to be visible at all, per quantity:
// px/frame for translations, 1/frame for the deformations, 1/(px·frame) for c.
constexpr double kThresholdFloor[kQuantityCount] = {0.05, 0.05, 0.002, 0.002, 0.002, 2e-5};

// A shut eye against its open template, measured on a 400×300 webcam's 12-px eyes
// (cap13_edit2's two blinks): similarity ~0.3, the best template scale ~0.6.
constexpr double kShutSimilarity = 0.35, kShutScale = 0.6;

std::array<double, kQuantityCount> quantitiesOf(const MotionParams& p) {
  const MotionInfo m = motionInfo(p);
  return {m.horizontal, m.vertical, m.divergence, m.deformation, m.curl, m.curvature};
}

}  // namespace

std::string_view quantityName(Quantity q) {
  static constexpr std::string_view names[] = {"horizontal", "vertical", "divergence", "deformation", "curl", "curvature"};
  return names[static_cast<int>(q)];
}

std::string_view actionLabel(Quantity q, double value, double threshold) {
  static constexpr std::string_view above[] = {"moves right", "moves down", "expands", "stretches horizontally",
                                               "turns clockwise", "bends down"};
  static constexpr std::string_view below[] = {"moves left", "moves up", "contracts", "stretches vertically",
                                               "turns counter-clockwise", "bends up"};
  if (value > threshold) return above[static_cast<int>(q)];
  if (value < -threshold) return below[static_cast<int>(q)];
  return "";
}

const std::vector<std::string>& actionUnitNames() {
  static const std::vector<std::string> names = {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09",
                                                 "AU10", "AU12", "AU14", "AU15", "AU17", "AU18", "AU20", "AU23", "AU24",
                                                 "AU25", "AU26", "AU27", "AU28", "AU43", "AU45", "AU45_L", "AU45_R",
                                                 "AU01_L", "AU01_R", "AU02_L", "AU02_R", "AU04_L", "AU04_R",
                                                 "AU12_L", "AU12_R", "AU15_L", "AU15_R"};
  return names;
}

bool readOnEachSide(std::string_view au) {
  const auto& names = actionUnitNames();
  const auto read = [&](const char* side) {
    return std::find(names.begin(), names.end(), std::string(au) + side) != names.end();
  };
  return read("_L") && read("_R");
}

ActionUnitEstimator::ActionUnitEstimator(const FaceRegions& initial, const ActionUnitOptions& options)
    : options_(options),
      initial_(initial),
      intensities_(actionUnitNames().size(), 0.0),
      eyes_{EyeAppearance(initial[RegionId::Face], initial[RegionId::EyeLeft]),
            EyeAppearance(initial[RegionId::Face], initial[RegionId::EyeRight])},
      patches_(initial),
      lipPicture_(initial[RegionId::Face], initial[RegionId::Mouth]) {
  if (options.neutralFrames < 1) throw InputError("neutral frames must be 1 or more");
  if (!(options.fps > 0.0)) throw InputError("frame rate must be positive");
  const auto& face = initial[RegionId::Face];
  if (face.size() != 4) throw Error("ActionUnitEstimator: the face needs 4 corners");
  // Corners in order around the quad: the two sides joining top and bottom edges.
  faceHeight_ = std::max(1.0, quadHeight(face));
  firstMouth_ = boundsOf(initial[RegionId::Mouth]);
  mouthHeight_ = std::max(1.0, firstMouth_.height());
  const Point l = eyes_[0].centreAtStart(), r = eyes_[1].centreAtStart();
  eyeDistance_ = std::max(1.0, std::hypot(l.x - r.x, l.y - r.y));
}

namespace {

// The median of `values` (reordered) together with `priorCount` copies of `prior`.
double medianWithPrior(std::vector<double>& values, double prior, size_t priorCount) {
  size_t below = 0;
  for (double v : values) below += v < prior ? 1 : 0;
  const size_t k = (values.size() + priorCount) / 2;
  if (k >= below && k < below + priorCount) return prior;
  // The k-th of the combined values is one of `values`: past the prior's block it
  // sits priorCount further down their own order.
  const size_t at = k < below ? k : k - priorCount;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at), values.end());
  return values[at];
}

}  // namespace

size_t ActionUnitEstimator::framesOf(double seconds) const {
  return static_cast<size_t>(std::max(1L, std::lround(seconds * options_.fps)));
}

double ActionUnitEstimator::runningNeutral(double Measures::*field, double seconds) const {
  // The median of the recent frames' values together with the neutral frames' mean,
  // which counts as priorSeconds of frames: a track shorter than that keeps the
  // neutral of its first frames, a longer one follows the person's slow changes
  // (OpenFace normalises each person by the median of their descriptors).
  scratch_.clear();
  const size_t recent = framesOf(seconds);
  for (size_t i = history_.size() > recent ? history_.size() - recent : 0; i < history_.size(); ++i)
    scratch_.push_back(history_[i].*field);
  return medianWithPrior(scratch_, baseline_.*field, framesOf(options_.priorSeconds));
}

double ActionUnitEstimator::usualSimilarity(int e) const {
  // As runningNeutral: a real eye's similarity settles a little under its neutral
  // frames' (0.94-0.96 against 0.995 on cap13_edit2, the first frames near copies of
  // each other), and it is against what is usual for this eye that a closing or a
  // widening shows.
  scratch_.clear();
  for (const auto& s : similarities_) scratch_.push_back(s[e]);
  return medianWithPrior(scratch_, eyes_[e].neutralSimilarity(), framesOf(options_.priorSeconds));
}

double ActionUnitEstimator::patternGone(int e) const {
  const double rest = restSimilarity_[e];
  return std::clamp((rest - looks_[e].similarity) / std::max(0.05, rest - kShutSimilarity), 0.0, 1.0);
}

double ActionUnitEstimator::quadReshaped() const {
  // A change of the quad's height over its width from one frame to the next (AU27's
  // ramp: 0.02-0.04 a frame) at which it counts as reshaped fully.
  constexpr double kReshapedFull = 0.01;
  return std::clamp(stretchChange_ / kReshapedFull, 0.0, 1.0);
}

double ActionUnitEstimator::appearanceClosure(int e) const {
  // Closing takes both: the open eye's pattern gone (its similarity down from its
  // neutral level, beyond three spreads of it) and the template squashed to match
  // (a turned head or a gaze aside lowers the similarity too, but matches a
  // stretched or unscaled template, not a squashed one).
  const double squashed = std::clamp((1.0 - looks_[e].openness) / (1.0 - kShutScale), 0.0, 1.0);
  return std::min(patternGone(e), squashed);
}

void ActionUnitEstimator::addFrame(const RegionFits& velocities, const FaceRegions& regions, const ImageF* image,
                                   const Landmarks* landmarks) {
  for (RegionId id : kRegions) velocity_[static_cast<int>(id)] = quantitiesOf(velocities[id].params);
  ++frames_;
  // How much the face quad's height over its width has lately changed (remembered as
  // a window's lag fades). The eye windows are carried by the quad, which a dropping
  // jaw stretches (the planar face model drags it down with the chin), and follow
  // their eyes a third of the way a frame: for a few frames after the quad's shape
  // changes they lagged the eyes by a pixel or two, and a brow measured against them
  // read raised on the way down and lowered on the way back (the closed loop's AU27:
  // AU01_R 1.06, on the photo-fitted face AU04_L 1.21), a closure one frame (AU45_L
  // 1.02). While the quad reshapes they follow all the way; a face whose quad keeps
  // its shape — a blink, a nose wrinkled — keeps the slow follow (following half the
  // way always, tried: the photo-fitted face's AU43 and AU45 read AU02_L 1.23).
  {
    const double stretch = heightOverWidth(fitAffineMap(initial_[RegionId::Face], regions[RegionId::Face]));
    stretchChange_ = std::max(std::abs(stretch - lastStretch_), (1.0 - FeatureWindow::kFollowRate) * stretchChange_);
    lastStretch_ = stretch;
  }
  const double followRate = FeatureWindow::kFollowRate + (1.0 - FeatureWindow::kFollowRate) * quadReshaped();
  if (image) {
    for (int e = 0; e < 2; ++e) {
      if (frames_ <= options_.neutralFrames) {
        eyes_[e].learn(*image, regions[RegionId::Face]);
        if (frames_ == options_.neutralFrames) eyes_[e].finishLearning();
      } else {
        looks_[e] = eyes_[e].look(*image, regions[RegionId::Face], followRate);
      }
    }
    if (frames_ <= options_.neutralFrames) {
      patches_.learn(*image, regions[RegionId::Face]);
      lipPicture_.learn(*image, regions[RegionId::Face]);
      if (frames_ == options_.neutralFrames) patches_.finishLearning(), lipPicture_.finishLearning();
    } else {
      lipLook_ = lipPicture_.look(*image, regions[RegionId::Face]);
    }
  }
  const Measures now = measureFrame(regions, image, landmarks);
  if (frames_ <= options_.neutralFrames) {
    for (int r = 0; r < kRegionCount; ++r)
      for (int q = 0; q < kQuantityCount; ++q) sumSquares_[r][q] += velocity_[r][q] * velocity_[r][q];
    for (auto field : kFields) {
      baselineSum_.*field += now.*field;
      baselineSquares_.*field += now.*field * now.*field;
    }
    if (frames_ == options_.neutralFrames) {
      fromLips_ = lipsInNeutral_ == options_.neutralFrames;
      fromLandmarks_ = landmarksInNeutral_ == options_.neutralFrames;
      const double n = options_.neutralFrames;
      for (int r = 0; r < kRegionCount; ++r)
        for (int q = 0; q < kQuantityCount; ++q)
          theta_[r][q] = std::max(3.0 * std::sqrt(sumSquares_[r][q] / n), kThresholdFloor[q]);
      for (auto field : kFields) {
        const double mean = baselineSum_.*field / n;
        baseline_.*field = mean;
        deadZone_.*field = 3.0 * std::sqrt(std::max(0.0, baselineSquares_.*field / n - mean * mean));
      }
    }
    std::fill(intensities_.begin(), intensities_.end(), 0.0);
    return;
  }

  // Each measure from the person's neutral, less its dead zone.
  history_.push_back(now);
  if (image) similarities_.push_back({looks_[0].similarity, looks_[1].similarity});
  while (history_.size() > framesOf(options_.neutralSeconds)) history_.pop_front();
  while (similarities_.size() > framesOf(options_.neutralSeconds)) similarities_.pop_front();
  // Above this, each eye looks as usual: once a frame, for patternGone's readers.
  if (image)
    for (int e = 0; e < 2; ++e)
      restSimilarity_[e] = usualSimilarity(e) - std::max(0.02, 3.0 * eyes_[e].similaritySpread());
  Measures d;
  for (auto field : kFields) {
    // The eyes' tracked height drifts faster than the rest (the lids' texture is
    // faint, and a blink scrambles it): its neutral follows a shorter stretch.
    const double seconds = field == &Measures::eyeOpen ? options_.eyeNeutralSeconds : options_.neutralSeconds;
    const double v = now.*field - runningNeutral(field, seconds), zone = deadZone_.*field;
    d.*field = v > zone ? v - zone : v < -zone ? v + zone : 0.0;
  }
  readIntensities(now, d, image, landmarks);
}

std::array<std::string_view, kQuantityCount> ActionUnitEstimator::labels(RegionId id) const {
  std::array<std::string_view, kQuantityCount> out{};
  if (!calibrated()) return out;
  const int r = static_cast<int>(id);
  for (int q = 0; q < kQuantityCount; ++q) out[q] = actionLabel(static_cast<Quantity>(q), velocity_[r][q], theta_[r][q]);
  return out;
}

std::array<double, kQuantityCount> ActionUnitEstimator::quantities(RegionId id) const {
  return velocity_[static_cast<int>(id)];
}

double ActionUnitEstimator::threshold(RegionId id, Quantity q) const {
  return theta_[static_cast<int>(id)][static_cast<int>(q)];
}

double ActionUnitEstimator::intensity(std::string_view au) const {
  const auto& names = actionUnitNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == au) return intensities_[i];
  throw Error("unknown action unit " + std::string(au));
}

}  // namespace facsimile::motion
