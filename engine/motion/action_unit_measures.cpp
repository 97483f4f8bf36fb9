// What the estimator measures in a frame (action_units.h): the regions' shapes against
// their first ones, the skin patches and the lips on the picture, the landmarks' own
// measures — before the person's neutral is taken off.
#include "motion/action_units.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "motion/affine_map.h"
#include "motion/lip_finder.h"

namespace facsimile::motion {

namespace {

// An eye's whole quad found where it matches its open picture this well is where the
// eye is (skin_patches.h's eye anchors).
constexpr double kAnchorSimilarity = 0.9;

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

ActionUnitEstimator::Measures ActionUnitEstimator::measureFrame(const FaceRegions& regions, const ImageF* image,
                                                                const Landmarks* landmarks) {
  // This frame's lengths against the start frame's, once the eye windows have
  // followed the eyes.
  const EyesNow eyes = eyesNow(regions);
  Measures now = measure(regions, eyes);
  // What the skin patches and the lips' middles are measured against: the eyes,
  // turned and shifted back onto their first places (not scaled: a point far under
  // the eye line would move with a change of the eyes' distance).
  EyeLine line(eyes.centres[0], eyes.centres[1], eyes_[0].centreAtStart(), eyes_[1].centreAtStart(), true);
  // The upper lids' margins on the eyes' pictures (eye_appearance.h), both eyes':
  // the lids rise together.
  if (image) now.upperLidRise = 0.5 * (looks_[0].lidRise + looks_[1].lidRise);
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
    now.philtrumRise = rise(SkinPatch::Philtrum);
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
  lipsNow_ = image && readLips(*image, regions, eyes.scale);
  if (lipsNow_ && frames_ <= options_.neutralFrames) ++lipsInNeutral_;
  now.lipsGap = lipsGap_;
  now.lipsThick = lipsThick_;
  // The mouth's dark opening, the same units (a frame where its rows leave the image
  // keeps the last).
  if (image)
    if (const auto opening = darkOpening(*image, regions[RegionId::Mouth])) mouthDark_ = *opening / eyes.scale / mouthHeight_;
  now.mouthDark = mouthDark_;
  now.upperThin = lipLook_.upperThin;
  now.lowerThin = lipLook_.lowerThin;
  // The image's left is the subject's right.
  now.lineEndR = lipLook_.cornerRise[0] / faceHeight_;
  now.lineEndL = lipLook_.cornerRise[1] / faceHeight_;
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
      // The inner lips' gap (61-63 over 65-67).
      now.mouthOpenL = ((q[65].y + q[66].y + q[67].y) - (q[61].y + q[62].y + q[63].y)) / 3.0 / span;
      // The lips' red at their middle: the outer lips' 51 and 57 from the inner ones'
      // 62 and 66.
      now.lipsRedL = ((q[62].y - q[51].y) + (q[57].y - q[66].y)) / span;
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
  return now;
}

}  // namespace facsimile::motion
