#include "motion/action_units.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "core/error.h"
#include "motion/affine_map.h"
#include "motion/lip_finder.h"
#include "motion/non_negative_fit.h"

namespace facsimile::motion {

namespace {

// What a frame-to-frame motion must exceed to be visible at all, per quantity:
// px/frame for translations, 1/frame for the deformations, 1/(px·frame) for c.
constexpr double kThresholdFloor[kQuantityCount] = {0.05, 0.05, 0.002, 0.002, 0.002, 2e-5};

// A shut eye against its open template, measured on a 400×300 webcam's 12-px eyes
// (cap13_edit2's two blinks): similarity ~0.3, the best template scale ~0.6.
constexpr double kShutSimilarity = 0.35, kShutScale = 0.6;
// The closure (0-1) at which AU45/AU43 begin, and at which they reach 5: a blink in
// 25-fps video is caught part-way as often as fully shut, and a gaze down lowers
// the upper lid by a little (cap13_edit2: 0.1-0.15 while looking down).
constexpr double kClosureOnset = 0.1, kFullClosure = 0.6;
double closureScale(double closure) {
  return 5.0 * std::clamp((closure - kClosureOnset) / (kFullClosure - kClosureOnset), 0.0, 1.0);
}
// An eye closing by more than this (where its AU45 reaches 1) turns AU05 off; AU05
// reaches its full value only where the eyes' pattern has gone from their usual one
// by at least kWiderEvidence (patternGone: the demo's surprise, AU05 0.8, reads 0.08).
constexpr double kNotClosing = 0.2;
// An eye's whole quad found where it matches its open picture this well is where the
// eye is (skin_patches.h's eye anchors).
constexpr double kAnchorSimilarity = 0.9;
// An eye whose landmarks' aspect ratio is this much of its neutral or more is open.
constexpr double kOpenAspect = 0.8;
constexpr double kWiderEvidence = 0.01;

// OpenFace's 0-5: 5 at `saturation`, linear below, 0 for values ≤ 0.
double scale05(double value, double saturation) { return 5.0 * std::clamp(value / saturation, 0.0, 1.0); }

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
                                                 "AU10", "AU12", "AU15", "AU17", "AU18", "AU20", "AU24",
                                                 "AU25", "AU26", "AU27", "AU43", "AU45", "AU45_L", "AU45_R",
                                                 "AU01_L", "AU01_R", "AU02_L", "AU02_R", "AU04_L", "AU04_R",
                                                 "AU12_L", "AU12_R", "AU15_L", "AU15_R"};
  return names;
}

ActionUnitEstimator::ActionUnitEstimator(const FaceRegions& initial, const ActionUnitOptions& options)
    : options_(options),
      initial_(initial),
      intensities_(actionUnitNames().size(), 0.0),
      eyes_{EyeAppearance(initial[RegionId::Face], initial[RegionId::EyeLeft]),
            EyeAppearance(initial[RegionId::Face], initial[RegionId::EyeRight])},
      patches_(initial) {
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

ActionUnitEstimator::EyesNow ActionUnitEstimator::eyesNow(const FaceRegions& regions) const {
  EyesNow out;
  out.centres = {eyes_[0].centre(regions[RegionId::Face]), eyes_[1].centre(regions[RegionId::Face])};
  const Point &l = out.centres[0], &r = out.centres[1];
  out.scale = std::max(1e-6, std::hypot(l.x - r.x, l.y - r.y)) / eyeDistance_;
  return out;
}

bool ActionUnitEstimator::inMouthMiddle(const Point& first) const {
  return std::abs(first.x - 0.5 * (firstMouth_.minX + firstMouth_.maxX)) <= firstMouth_.width() / 6.0;
}

bool ActionUnitEstimator::readLips(const ImageF& image, const FaceRegions& regions, double scale) {
  // The line looked for near the tracked outline's middle (between its lips'
  // middles), not anywhere in the lower face: with the mouth open on its teeth the
  // gap is no valley, and the strongest one was the lower lip's edge over the chin,
  // 20 rows under the line (cap13_edit2: the lips read as together in 106 of the 310
  // frames where the landmarks' are apart; 43 with the line looked for here and an
  // unfound one read as parted, below).
  double nearY = std::numeric_limits<double>::quiet_NaN();
  const auto& first = initial_[RegionId::Mouth];
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < first.size(); ++i)
    if (inMouthMiddle(first[i])) sum += regions[RegionId::Mouth][i].y, ++n;
  if (n > 0) nearY = sum / n;
  const auto lips = findLips(image, regions[RegionId::Face], nearY);
  if (!lips) return false;
  // Lengths in the start frame's pixels by the eyes' distance (EyesNow::scale), where
  // their windows are: the face's quad, which the jaw drags, shears and shrinks on a
  // talking face (cap13_edit2: by 9% against the eyes' distance).
  lipsGap_ = lips->darkRows / scale / mouthHeight_;
  lipsThick_ = lips->lipRows / scale / mouthHeight_;
  return true;
}

namespace {

// A brow's inner and outer parts, as a share of its length (measure()).
constexpr double kBrowPart = 0.35;

// The similarity (rotation, scale, shift) that takes two points onto two others:
// this frame's eye centres onto their first places.
class EyeLine {
 public:
  // `rigid`: a turn and a shift only, the eyes' midpoint onto theirs — for points far
  // from the eye line, whose place a change of the eyes' distance would scale.
  EyeLine(Point fromA, Point fromB, Point toA, Point toB, bool rigid = false) {
    const std::complex<double> pa(fromA.x, fromA.y), pb(fromB.x, fromB.y), qa(toA.x, toA.y), qb(toB.x, toB.y);
    scale_ = std::abs(pb - pa) > 1e-9 ? (qb - qa) / (pb - pa) : std::complex<double>(1.0, 0.0);
    if (rigid && std::abs(scale_) > 1e-12) scale_ /= std::abs(scale_);
    shift_ = rigid ? 0.5 * (qa + qb) - scale_ * 0.5 * (pa + pb) : qa - scale_ * pa;
  }
  Point operator()(const Point& p) const {
    const std::complex<double> q = scale_ * std::complex<double>(p.x, p.y) + shift_;
    return {q.real(), q.imag()};
  }

 private:
  std::complex<double> scale_, shift_;
};

}  // namespace

ActionUnitEstimator::Measures ActionUnitEstimator::measure(const FaceRegions& regions, const EyesNow& eyes) const {
  // The head's motion out: every point mapped back by the face's corners.
  const AffineMap back = fitAffineMap(regions[RegionId::Face], initial_[RegionId::Face]);
  auto neutral = [&](RegionId id) {
    std::vector<Point> points;
    for (const Point& p : regions[id]) points.push_back(back(p));
    return points;
  };
  Measures m;
  double midline = 0.0;
  for (const Point& p : initial_[RegionId::Face]) midline += p.x / 4.0;
  // The brows against the eyes, where their pictures are (EyeAppearance's windows,
  // which follow the eyes where the face's corners carry them imperfectly): mapped
  // back by the similarity that takes this frame's eye windows onto their first
  // places, so a brow's rise is its height over the eye line — not over a face quad
  // that slides on the face (cap13_edit2: ~0.09 inter-ocular distances down over
  // 30 s, read as brows raised) and that the jaw shears and stretches on a talking
  // face (the landmarks' inner brow height has r 0.60 with the brows' inner parts
  // mapped back by the quad less their eyes' offsets, 0.84 by the eye line; AU01's
  // r 0.66 → 0.77, AU02's 0.82 → 0.86). On a head turned far aside the eyes' distance
  // shrinks and the similarity enlarges the brows' heights with it (Megamind: AU04
  // at 1 or more in 20% of its resting frames, 7% by the quad).
  const EyeLine toStart(eyes.centres[0], eyes.centres[1], eyes_[0].centreAtStart(), eyes_[1].centreAtStart());
  for (RegionId id : {RegionId::BrowLeft, RegionId::BrowRight}) {
    const auto& first = initial_[id];
    std::vector<Point> now;
    for (const Point& p : regions[id]) now.push_back(toStart(p));
    // The inner and the outer part: the points within kBrowPart of the brow's length
    // of its end nearer to and farther from the midline — not the single end point,
    // which on a real brow's faint end wanders with the flow (cap13_edit2: the
    // landmarks' inner brow height has r 0.63 with the tracked brow's inner point,
    // 0.89 with its inner part; the outer 0.57 and 0.74).
    double nearest = std::abs(first[0].x - midline), farthest = nearest;
    for (const Point& p : first) {
      nearest = std::min(nearest, std::abs(p.x - midline));
      farthest = std::max(farthest, std::abs(p.x - midline));
    }
    const double reach = kBrowPart * (farthest - nearest);
    double rise = 0.0, innerRise = 0.0, outerRise = 0.0;
    int inners = 0, outers = 0;
    for (size_t i = 0; i < first.size(); ++i) {
      const double dy = now[i].y - first[i].y, away = std::abs(first[i].x - midline);
      if (away <= nearest + reach) innerRise += dy, ++inners;
      if (away >= farthest - reach) outerRise += dy, ++outers;
      rise += dy / static_cast<double>(first.size());
    }
    // Each brow alone (the one-sided columns), and both (their mean).
    const int side = id == RegionId::BrowLeft ? 0 : 1;
    m.*kInnerRaise[side] = -innerRise / std::max(1, inners) / faceHeight_;
    m.*kOuterRaise[side] = -outerRise / std::max(1, outers) / faceHeight_;
    m.*kBrowLower[side] = rise / faceHeight_;
    m.innerRaise += m.*kInnerRaise[side] / 2.0;
    m.outerRaise += m.*kOuterRaise[side] / 2.0;
    m.browLower += m.*kBrowLower[side] / 2.0;
  }
  for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight})
    m.eyeOpen += (quadHeight(neutral(id)) / std::max(1e-9, quadHeight(initial_[id])) - 1.0) / 2.0;

  // Mouth: its corners (the points within 2 px of the outline's left and right ends)
  // against its middle (the points in the middle third of its width).
  const auto& first = initial_[RegionId::Mouth];
  const auto now = neutral(RegionId::Mouth);
  const double left = firstMouth_.minX, right = firstMouth_.maxX, top = firstMouth_.minY, bottom = firstMouth_.maxY;
  // The corners where they are in this frame, for the width (below).
  Point nowL{}, nowR{};
  double cornerRise = 0.0, middleRise = 0.0;
  double upperRise = 0.0, lowerRise = 0.0;
  int corners = 0, middles = 0, lefts = 0, rights = 0, uppers = 0, lowers = 0;
  // Each corner's rise alone, the subject's left (the picture's right) first.
  std::array<double, 2> sideRise{};
  double nowTop = now[0].y, nowBottom = now[0].y;
  for (size_t i = 0; i < first.size(); ++i) {
    const double dy = now[i].y - first[i].y;
    if (first[i].x <= left + 2.0 || first[i].x >= right - 2.0) {
      cornerRise += dy, ++corners;
      const Point& p = regions[RegionId::Mouth][i];
      if (first[i].x <= left + 2.0) nowL.x += p.x, nowL.y += p.y, ++lefts, sideRise[1] += dy;
      else nowR.x += p.x, nowR.y += p.y, ++rights, sideRise[0] += dy;
    } else if (inMouthMiddle(first[i])) {
      middleRise += dy, ++middles;
      if (first[i].y < 0.5 * (top + bottom)) upperRise += dy, ++uppers;
      else lowerRise += dy, ++lowers;
    }
    nowTop = std::min(nowTop, now[i].y), nowBottom = std::max(nowBottom, now[i].y);
  }
  if (corners > 0 && uppers > 0 && lowers > 0) {
    // The corners against each lip's middle: a smile (AU12) lifts them above both,
    // AU15 drops them below both; a jaw opening drops them below the upper lip but
    // leaves them above the lower one — an opening, not a corner movement (closed
    // loop of issue 5: measured against the middle's mean, the surprise's jaw drop
    // read as AU12 2.5). Only where both agree does the smaller lift count.
    const auto liftOf = [&](double corner) {
      const double againstUpper = -(corner - upperRise / uppers), againstLower = -(corner - lowerRise / lowers);
      const double lift = againstUpper * againstLower <= 0.0                  ? 0.0
                          : std::abs(againstUpper) < std::abs(againstLower) ? againstUpper
                                                                              : againstLower;
      return lift / faceHeight_;
    };
    m.cornerLift = liftOf(cornerRise / corners);
    if (rights > 0) m.cornerLiftL = liftOf(sideRise[0] / rights);
    if (lefts > 0) m.cornerLiftR = liftOf(sideRise[1] / lefts);
  } else if (corners > 0 && middles > 0) {
    // An outline with no lower-lip point in its middle third (one given by hand).
    const double middle = middleRise / middles;
    m.cornerLift = -(cornerRise / corners - middle) / faceHeight_;
    if (rights > 0) m.cornerLiftL = -(sideRise[0] / rights - middle) / faceHeight_;
    if (lefts > 0) m.cornerLiftR = -(sideRise[1] / lefts - middle) / faceHeight_;
  }
  // The width: the corners' distance in this frame's pixels against the eyes'
  // distance where their windows are, not against the face's quad, which the jaw
  // drags, shrinks and shears on a talking face (cap13_edit2: by 9% against the
  // eyes' distance; the width's r with the landmarks' 0.42 against the quad, 0.50).
  if (lefts > 0 && rights > 0 && right > left)
    m.mouthWidth = std::hypot(nowR.x / rights - nowL.x / lefts, nowR.y / rights - nowL.y / lefts) / eyes.scale / (right - left) - 1.0;
  // The opening: the lower lip's middle against the upper one's, as SY (DESIGN §4)
  // is L2 against L1. Not the outline's bounding height: a smile's rising corners
  // bend the outline and lift its top (closed loop of issue 5: AU25 1.4 in a smile).
  if (uppers > 0 && lowers > 0 && bottom > top)
    m.mouthHeight = (lowerRise / lowers - upperRise / uppers) / (bottom - top);
  else if (bottom > top)
    m.mouthHeight = (nowBottom - nowTop) / (bottom - top) - 1.0;
  return m;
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
  if (image) {
    for (int e = 0; e < 2; ++e) {
      if (frames_ <= options_.neutralFrames) {
        eyes_[e].learn(*image, regions[RegionId::Face]);
        if (frames_ == options_.neutralFrames) eyes_[e].finishLearning();
      } else {
        looks_[e] = eyes_[e].look(*image, regions[RegionId::Face]);
      }
    }
    if (frames_ <= options_.neutralFrames) {
      patches_.learn(*image, regions[RegionId::Face]);
      if (frames_ == options_.neutralFrames) patches_.finishLearning();
    }
  }
  // This frame's lengths against the start frame's, once the eye windows have
  // followed the eyes.
  const EyesNow eyes = eyesNow(regions);
  Measures now = measure(regions, eyes);
  // What the skin patches and the lips' middles are measured against: the eyes,
  // turned and shifted back onto their first places (not scaled: a point far under
  // the eye line would move with a change of the eyes' distance).
  EyeLine line(eyes.centres[0], eyes.centres[1], eyes_[0].centreAtStart(), eyes_[1].centreAtStart(), true);
  if (image && patches_.learnt()) {
    // Against the eyes, as the brows are (measure()): the face's quad, which the jaw
    // drags down as it drops, carried every patch up with it (the closed loop's AU26:
    // the cheeks 0.018 face heights, as much as AU06 raises them).
    const auto looks = patches_.look(*image, regions[RegionId::Face]);
    const AffineMap toNow = fitAffineMap(initial_[RegionId::Face], regions[RegionId::Face]);
    // The eyes where they are found this frame (their whole quads' picture, as at
    // rest), else where the face carries them (a closing eye's picture is not its
    // open one's).
    const auto anchor = [&](SkinPatch p) {
      const SkinPatches::Look& look = looks[static_cast<int>(p)];
      return patches_.found(p, look.similarity >= kAnchorSimilarity ? look : SkinPatches::Look{}, toNow);
    };
    const EyeLine toStart(anchor(SkinPatch::EyeLeft), anchor(SkinPatch::EyeRight),
                          patches_.centreAtStart(SkinPatch::EyeLeft), patches_.centreAtStart(SkinPatch::EyeRight), true);
    line = toStart;
    const auto rise = [&](SkinPatch p) {
      const Point at = toStart(patches_.found(p, looks[static_cast<int>(p)], toNow));
      return (patches_.centreAtStart(p).y - at.y) / faceHeight_;
    };
    now.cheekRise = 0.5 * (rise(SkinPatch::CheekLeft) + rise(SkinPatch::CheekRight));
    now.wingRise = 0.5 * (rise(SkinPatch::WingLeft) + rise(SkinPatch::WingRight));
    now.chinRise = rise(SkinPatch::Chin);
    now.lidRise = 0.5 * (rise(SkinPatch::LidLeft) + rise(SkinPatch::LidRight));
  }
  // Each lip's middle against the eyes, as the patches are: the face's quad, dragged
  // by the jaw, lifts them with it.
  {
    const auto& first = initial_[RegionId::Mouth];
    const double middle = 0.5 * (firstMouth_.minY + firstMouth_.maxY);
    double up = 0.0, low = 0.0;
    int ups = 0, lows = 0;
    for (size_t i = 0; i < first.size(); ++i) {
      if (!inMouthMiddle(first[i]) || first[i].x <= firstMouth_.minX + 2.0 || first[i].x >= firstMouth_.maxX - 2.0)
        continue;
      const double dy = line(regions[RegionId::Mouth][i]).y - first[i].y;
      if (first[i].y < middle) up += dy, ++ups;
      else low += dy, ++lows;
    }
    if (ups > 0) now.upperLipRise = -up / ups / faceHeight_;
    if (lows > 0) now.lowerLipRise = -low / lows / faceHeight_;
  }
  const bool lipsNow = image && readLips(*image, regions, eyes.scale);
  if (lipsNow && frames_ <= options_.neutralFrames) ++lipsInNeutral_;
  now.lipsGap = lipsGap_;
  now.lipsThick = lipsThick_;
  if (landmarks) {
    now.aspectLeft = eyeAspect(*landmarks, 0);
    now.aspectRight = eyeAspect(*landmarks, 1);
    {
      // iBUG 300-W: eyes 36-41 and 42-47 (corners 36/39, 42/45; lower lids 40, 41,
      // 46, 47), the nose's wings 31 and 35, its base 33, the upper lip's top 51, the
      // chin 8. Heights against the eye corners' mean height, in their distance.
      const Landmarks& q = *landmarks;
      const double eyesY = 0.25 * (q[36].y + q[39].y + q[42].y + q[45].y), span = std::max(1e-9, eyesDistance(q));
      now.lidsUpL = (eyesY - 0.25 * (q[40].y + q[41].y + q[46].y + q[47].y)) / span;
      now.wingsUpL = (eyesY - 0.5 * (q[31].y + q[35].y)) / span;
      now.lipToNoseL = -(q[51].y - q[33].y) / span;
      now.chinUpL = (eyesY - q[8].y) / span;
    }
    // The mouth's width from the landmarks' corners where there are landmarks: the
    // outline's corners, tracked by the flow where the lips fade into the cheeks,
    // wander (cap13_edit2: 0.2 IOD wider over the video than the landmarks'). Against
    // the width in the first frame with landmarks. Megamind: AU18 and AU20 at 1 or
    // more in 14% and 12% of their resting frames from the outline, 1% and 1% from
    // the landmarks; cap13_edit2: their r 0.07 / 0.32 -> 0.15 / 0.36.
    const double width = mouthOverEyes(*landmarks);
    const BrowHeights brows = browHeights(*landmarks);
    if (!firstLandmarks_)
      firstLandmarks_ = FirstLandmarks{brows, browHeightsBySide(*landmarks), eyesDistance(*landmarks), width};
    if (firstLandmarks_->mouth > 0.0) now.mouthWidth = width / firstLandmarks_->mouth - 1.0;
    // The brows from the landmarks' too, over their eye line: the outlines' heights
    // are the paper's flow through brows whose ends fade into the skin, and a
    // landmark's brow is found afresh each frame. cap13_edit2: AU01 r 0.77 -> 0.87,
    // AU02 0.86 -> 0.88, their false activity 5 / 6% -> 3 / 0%; Megamind: AU04 at 1 or
    // more in 20% of its resting frames -> 8%. In face heights of the first frame
    // with landmarks, against it.
    const double toFace = firstLandmarks_->eyes / faceHeight_;
    now.innerRaise = (brows.inner - firstLandmarks_->brows.inner) * toFace;
    now.outerRaise = (brows.outer - firstLandmarks_->brows.outer) * toFace;
    now.browLower = -(brows.whole - firstLandmarks_->brows.whole) * toFace;
    const auto sides = browHeightsBySide(*landmarks);
    for (int e = 0; e < 2; ++e) {
      now.*kInnerRaise[e] = (sides[e].inner - firstLandmarks_->sides[e].inner) * toFace;
      now.*kOuterRaise[e] = (sides[e].outer - firstLandmarks_->sides[e].outer) * toFace;
      now.*kBrowLower[e] = -(sides[e].whole - firstLandmarks_->sides[e].whole) * toFace;
    }
    if (frames_ <= options_.neutralFrames) ++landmarksInNeutral_;
  }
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
  const double innerRaise = d.innerRaise, outerRaise = d.outerRaise, browLower = d.browLower, eyeOpen = d.eyeOpen;
  // Whether the lips are parted, from their picture: the dark band between them
  // grows as they part (lip_finder.h, to a fraction of a row). Within two rows of its
  // neutral height (a tenth of a mouth's height at the working size) the lips are
  // together, and one row more parts them. How far they are parted is
  // the outline's to say — the band is the gap's shadow, and grows with a smile's
  // stretch as well — but not while the picture sees the lips together: on
  // cap13_edit2 the outline, tracked through each word, kept some of its opening
  // (AU25 at 1 or more in 60% of the frames where the landmarks' lips are together,
  // 1% with the picture's say; r with their gap 0.38 → 0.76).
  const double gapFloor = 2.0 / mouthHeight_;
  // A chin raiser (AU17) pushes the lower lip up and out, and the shadow under its
  // bulge widens the band with the lips still together (the closed loop's AU17: by
  // 19 times the chin's rise, as much as a parting of a third): that much of it is
  // no gap.
  constexpr double kChinShadow = 19.0;
  // Lips not found near the outline in a frame with a picture are parted: as wide
  // open as to leave no valley between them, or open on their teeth (holding the
  // last band they showed read those frames as together).
  const double gap = d.lipsGap - kChinShadow * std::max(0.0, d.chinRise);
  const double parted = !fromLips_           ? 1.0
                        : image && !lipsNow ? 1.0
                                            : std::clamp((gap - gapFloor) * mouthHeight_, 0.0, 1.0);
  const double lift = d.cornerLift, width = d.mouthWidth;
  // The skin the six regions do not cover (skin_patches.h), each against the eyes,
  // and what else moves it taken out. Sizes at full intensity on the 3D face (the
  // closed loop's AU sequences), in face heights:
  //  - the cheeks rise 0.022 with AU06; AU12 lifts them 0.48 of its corners' lift,
  //    AU09 and AU10 0.6 of the nose's wings' rise;
  //  - the nose's wings rise 0.018 with AU09, 0.011 with AU10 (and 0.1 of a dropping
  //    chin's fall with AU27's stretch, whose jaw pulls the face's skin); the upper lip's middle
  //    0.011 with AU09, 0.031 with AU10 — less what the lips' parting (0.3 of the
  //    lower lip's drop: AU25 lifts the upper lip too) and a chin pushing both lips
  //    up (AU17: the lower lip's rise) explain;
  //  - the chin rises 0.016 with AU17;
  //  - the lower lids rise 0.014 with AU07, 0.007 with AU06 (the cheeks push them:
  //    0.3 of the cheeks' rise) and with every closure (AU43: 0.0066, while the
  //    picture reads the eye closed, 5) — and an AU07 narrows the eye's picture to
  //    what a closure of 1.9 reads. So a lid raised as far as a closure raises it is a
  //    closure, and a closure read where the lower lid has risen alone is AU07's.
  const bool patched = image && patches_.learnt();
  const double wing = std::max(0.0, d.wingRise - 0.1 * std::max(0.0, -d.chinRise));
  const double cornersUp = std::max(0.0, d.cornerLift);
  const double au06Patch = scale05(d.cheekRise - 0.48 * cornersUp - 0.6 * wing, 0.022);
  const double upperLip =
      d.upperLipRise - 0.3 * std::max(0.0, -d.lowerLipRise) - std::max(0.0, d.lowerLipRise);
  const std::vector<double> nose = nonNegativeFit({wing, std::max(0.0, upperLip)}, {{0.0184, 0.0114}, {0.0107, 0.031}});
  const double nose09 = nose[0], lip10 = nose[1];
  // Where there are landmarks (a real face, `--init auto`), each of these counts only
  // as far as the landmarks' matching measure has moved the same way beyond its own
  // neutral's noise: a talking face moves its chin, lips and cheeks by more than its
  // neutral frames did, and the patches, matched on a real face's faint skin, read it
  // (cap13_edit2, a man talking, hardly any expression: AU09 at 1 or more in 48% of
  // its frames, AU17 43%, AU10 25%, AU06 15% from the patches alone).
  // At most what the landmarks' move reads on the same scale: the AU at its full
  // intensity moves them by about `full` eyes' distances (AU06's lower lids 0.03,
  // AU09's wings 0.04, AU10's upper lip 0.05, AU17's chin 0.05: a few millimetres
  // of a 63-mm eye span, as FACS describes them at E).
  const bool byLandmarks = fromLandmarks_ && landmarks;
  const auto upTo = [&](double au, double landmarkMove, double full) {
    return byLandmarks ? std::min(au, scale05(landmarkMove, full)) : au;
  };
  const double au09 = upTo(5.0 * std::min(1.0, nose09), d.wingsUpL, 0.04),
               au10 = upTo(5.0 * std::min(1.0, lip10), d.lipToNoseL, 0.05);
  const double au06 = upTo(au06Patch, d.lidsUpL, 0.03);
  // The chin against the nose's wings as well: a brow lowering (AU04) draws the eye
  // windows down with the lids' folds, and everything under them reads as risen
  // alike (0.003 face heights). And less half of the lips' pressing together (the
  // lower lip's middle rising as the upper one's falls): the chin's window reaches up
  // to the lower lip, whose border a pressor or a tightener lifts (a photo-fitted
  // face's AU24 read AU17 1.1 from it); a chin raiser lifts both lips.
  const double pressedTogether = std::max(0.0, std::min(d.lowerLipRise, -d.upperLipRise));
  const double au17 = upTo(scale05(d.chinRise - wing - 0.5 * pressedTogether, 0.015), d.chinUpL, 0.05);
  // The jaw's drop: the chin's fall (0.08 face heights with AU26, 0.16 with AU27).
  const double jaw = patched ? std::max(0.0, -d.chinRise) : 0.0;
  // Opened as far as the outline says and the picture allows; pressed thinner only
  // where the picture sees the lips together, and only as far as the picture's lips
  // are thinner too: their darkness round the line narrows as they roll in. The outline's lips drift
  // together over a talk (cap13_edit2: their middles 10-30% closer than in the
  // neutral frames, the landmarks' lips as thick as then), and AU24 read 1 or more
  // in 17% of the frames where the lips rest; as far as the picture agrees, 9%.
  const double opened = parted * std::max(0.0, d.mouthHeight);
  // Thinner as far as a stretch (AU20) has not flattened it: the lips' borders come
  // together as the corners pull aside (the closed loop's AU20 read AU24 1.5).
  const double thinned = std::min(0.0, d.mouthHeight + 1.15 * std::max(0.0, d.mouthWidth));
  const double pressed =
      fromLips_ ? std::max(thinned, std::min(0.0, d.lipsThick / std::max(1e-9, baseline_.lipsThick))) : thinned;
  const double height = opened > 0.0 ? opened : (1.0 - parted) * pressed;
  // Each eye's closure: the more closed of what its picture (eye_appearance.h) and
  // its tracked height say. Each misses what the other sees: on a real face the
  // flow cannot follow a lid (cap13_edit2: the quads never shrank through a blink),
  // while on a sharp render it follows a lid a quarter closed that the picture's
  // onset passes over (the demo's blink: AU45 r 0.96-0.97 from the picture alone,
  // 0.997 from both).
  std::array<double, 2> closures{};
  // The quads' shrinking less what a lowered brow presses them by (its upper lid's
  // fold comes down with it: the closed loop's AU04 shrank them by 0.052, 1.7 of its
  // brows' drop, and read AU43 0.9, on a photo-fitted face 1.3).
  const double tracked =
      kClosureOnset + (kFullClosure - kClosureOnset) * scale05(-eyeOpen - 1.7 * std::max(0.0, browLower), 0.30) / 5.0;
  for (int e = 0; e < 2; ++e) closures[e] = image ? std::max(appearanceClosure(e), tracked) : tracked;
  // A closure that one eye alone reads counts only where the landmarks' eye has
  // narrowed as well (its aspect ratio under kOpenAspect of its neutral). An eye's
  // picture changes for other reasons than its lids — a head turned from
  // three-quarter to frontal, glints moving on glasses, a window the face left
  // behind — and on a real face the landmarks' lids close with the lids: through
  // every closure of cap13_edit2 and Megamind their ratio falls to 0.3-0.6 of its
  // median, through Megamind's one-eyed false closures it stays above 0.7. Not
  // where both eyes read closed: a blink closes both, and the landmarks do not
  // follow the closed loop's rendered lids. This frame's ratio alone: a landmark's
  // lid jitters by a fifth of an open eye's ratio from a frame to the next (Megamind
  // 228-230: 0.56, 0.83, 0.49 of the neutral through a closure, whose middle frame
  // is then vetoed), but the narrowest of the last three frames, tried, confirmed
  // the one-eyed false closure at 37-38 again.
  const std::array<double, 2> read = closures;
  if (fromLandmarks_ && landmarks) {
    const std::array<double, 2> aspects{now.aspectLeft, now.aspectRight};
    const std::array<double, 2> neutrals{runningNeutral(&Measures::aspectLeft, options_.neutralSeconds),
                                         runningNeutral(&Measures::aspectRight, options_.neutralSeconds)};
    for (int e = 0; e < 2; ++e)
      if (read[e] > kNotClosing && read[1 - e] <= kNotClosing && neutrals[e] > 0.0 &&
          aspects[e] >= kOpenAspect * neutrals[e])
        closures[e] = 0.0;
  }
  const double readClosure = closureScale(0.5 * (closures[0] + closures[1]));
  // Three things narrow an eye's picture and raise its lower lid, in their own
  // proportions (closure read, lower lid, cheeks; 0-5 at full intensity): a closure
  // (5, 2.4, 0), AU07 (1.9, 5, 0) and the cheeks' push, AU06 (1, 2.5, 5). The first
  // is the closure, the second AU07; the narrowing the others explain is no closure
  // (a photo-fitted face's AU06 read AU43 1.2 from it).
  static const std::vector<std::vector<double>> kEyeColumns = {{5.0, 2.4, 0.0}, {1.88, 5.0, 0.0}, {1.0, 2.5, 5.0}};
  const std::vector<double> eyeMix = nonNegativeFit({readClosure, scale05(d.lidRise, 0.0139), au06}, kEyeColumns);
  const double tightened = eyeMix[1];
  // The closure AU07 and AU06 explain, to take off what the pictures read.
  const double explained = kEyeColumns[1][0] * eyeMix[1] + kEyeColumns[2][0] * eyeMix[2];
  // Only as far as both eyes' pictures have narrowed (their open pattern going, 0.11
  // at a full AU07): a lower lid's window that lags the eyes through a jaw's drop
  // (AU26: 0.004 face heights for a few frames) or a brow's lowering is no AU07.
  const double narrowed = image ? std::clamp(std::min(appearanceClosure(0), appearanceClosure(1)) / 0.05, 0.0, 1.0) : 1.0;
  const double au07 = 5.0 * std::min(1.0, tightened) * narrowed;
  const double closure = std::clamp(readClosure - explained, 0.0, 5.0);
  closedFrames_ = closure >= 1.0 ? closedFrames_ + 1 : 0;
  const bool blink = closedFrames_ <= static_cast<int>(std::lround(options_.blinkSeconds * options_.fps));
  // The lids raised only where the picture does not see them closing: a closing
  // lid hides the eye's texture, and its flow can read as an eye opened wider
  // (a two-second closure read AU05 4.7 from the eye quads alone). Either eye's
  // picture, before the landmarks have a say: an eye they veto as a closure is not
  // therefore opened wider.
  const bool closing = image && std::max(read[0], read[1]) > kNotClosing;
  // And only where the eyes look unlike their usual selves: a real face's eye quads
  // drift taller with the flow of the lids' and brows' skin (cap13_edit2: AU05 at 1
  // or more in half the frames while the landmarks' eyes stayed as they were), but
  // an eye opened wider shows more sclera, and its picture changes with it. Both
  // eyes' pictures: the lids raise together, and one eye's picture alone moves with a
  // look aside or a glint (cap13_edit2: AU05 at 1 or more in 16% of its resting
  // frames as far as their mean moved, 11% as far as both did; the demo's surprise
  // moves them alike).
  const double widened = image ? std::clamp(std::min(patternGone(0), patternGone(1)) / kWiderEvidence, 0.0, 1.0) : 1.0;
  const double au12 = scale05(lift, 0.03);
  // The lips' other movers narrow the mouth too, by a third of a pucker's narrowing
  // or less (the closed loop's AU14, AU24 and AU28: 5% of its width; AU23 7%, AU18
  // 15%): narrowing counts as AU18 beyond that.
  constexpr double kPuckerOnset = 0.06;
  // A jaw dropping (AU26) narrows the mouth as it opens; a pucker (AU18) narrows it
  // with the lips together. So narrowing counts as AU18 only as far as the lips have
  // not parted (AU25), as widening counts as AU20 only without AU12 (closed loop of
  // issue 5: surprise read AU18 1.3 from its jaw drop alone) and as far as the jaw
  // has not dropped: at an opening mouth's corners the lips' edges slope, and their
  // downward motion reads partly as outward (the aperture problem) — the demo's
  // surprise widened its tracked mouth by 10%, AU20 2.1, with the corners still.
  // That is the outline's own artefact, so it is the outline's own opening that
  // holds AU20 back, whatever the picture says of the lips.
  // AU26 is the jaw's: with the patches, only as far as the chin has dropped too (an
  // upper lip raised, AU10, opens the outline as far with the jaw still), and AU27
  // the outline's opening beyond AU26's or the chin's drop beyond AU26's, the more:
  // the outline, tracked through a mouth stretched wide open, opened less at AU27
  // than at AU26 on the 3D face (cap13_edit2: AU27's r 0.71 from the outline, 0.69
  // from the chin).
  const double au25 = scale05(height, 0.10);
  const double au26 = scale05(height - 0.10, 0.30) * (patched ? std::clamp(jaw / 0.01, 0.0, 1.0) : 1.0);
  const double au27 = std::max(scale05(height - 0.40, 0.40), patched ? scale05(jaw - 0.085, 0.07) : 0.0);
  const double outlineDrop = scale05(d.mouthHeight - 0.10, 0.30);
  const double chinPush = 0.3 * std::max(0.0, d.chinRise);  // AU17 lifts the lower lip's middle above its corners
  intensities_ = {
      scale05(innerRaise, 0.04),                 // AU01 inner brow raiser
      scale05(outerRaise, 0.04),                 // AU02 outer brow raiser
      scale05(browLower, 0.03),                  // AU04 brow lowerer
      closing ? 0.0 : widened * scale05(eyeOpen, 0.15),  // AU05 upper lid raiser
      au06,                                      // AU06 cheek raiser
      au07,                                      // AU07 lid tightener
      au09,                                      // AU09 nose wrinkler
      au10,                                      // AU10 upper lip raiser
      au12,                                      // AU12 lip corner puller
      scale05(-lift - chinPush, 0.02),           // AU15 lip corner depressor, less a chin raiser's push
      au17,                                      // AU17 chin raiser
      scale05(-width - kPuckerOnset, 0.20 - kPuckerOnset) * (1.0 - au25 / 5.0),  // AU18 lip pucker: narrower, lips not parted
      scale05(width, 0.25) * (1.0 - au12 / 5.0) * (1.0 - outlineDrop / 5.0),  // AU20 lip stretcher: wider, corners level, jaw up
      scale05(-height, 0.20),                    // AU24 lip pressor
      au25,                                      // AU25 lips part
      au26,                                      // AU26 jaw drop
      au27,                                      // AU27 mouth stretch
      closure,                                   // AU43 eyes closed, whether or not it is a blink yet
      blink ? closure : 0.0,                     // AU45 blink
      std::max(0.0, closureScale(closures[0]) - explained),  // AU45_L the left eye's closure
      std::max(0.0, closureScale(closures[1]) - explained),  // AU45_R the right eye's
  };
  // One side's brow and mouth corner alone, on the scales of both's (a one-sided AU01
  // reads AU01_L 5 and AU01 2.5, their mean): AU01_L, AU01_R, AU02_L, ... AU15_R.
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(d.*kInnerRaise[e], 0.04));
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(d.*kOuterRaise[e], 0.04));
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(d.*kBrowLower[e], 0.03));
  // A corner pulled up alone lifts the other by 0.22 of its own lift (the lips between
  // them rise with it: the closed loop's AU12_L read AU12_R 1.0): each side's own pull
  // is what is left of its lift once the other's share is out, and a smile on both
  // sides lifts each corner by its own pull and 0.22 of the other's.
  constexpr double kCornerShare = 0.22;
  for (int e = 0; e < 2; ++e) {
    const double own = (d.*kCornerLift[e] - kCornerShare * d.*kCornerLift[1 - e]) / (1.0 - kCornerShare * kCornerShare);
    intensities_.push_back(scale05(own, 0.03 / (1.0 + kCornerShare)));
  }
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(-(d.*kCornerLift[e]) - chinPush, 0.02));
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
