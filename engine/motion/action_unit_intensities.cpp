// From the measures, less the person's neutral, to AU intensities (action_units.h:
// Table 3, extended as FACS describes the movements).
#include "motion/action_units.h"

#include <algorithm>
#include <cmath>

#include "motion/non_negative_fit.h"

namespace facsimile::motion {

namespace {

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
// An eye whose landmarks' aspect ratio is this much of its neutral or more is open.
constexpr double kOpenAspect = 0.8;
constexpr double kWiderEvidence = 0.01;
// How far a lowered brow's drop (face heights) shrinks the eye quads under it.
constexpr double kBrowPress = 2.5;

// OpenFace's 0-5: 5 at `saturation`, linear below, 0 for values ≤ 0.
double scale05(double value, double saturation) { return 5.0 * std::clamp(value / saturation, 0.0, 1.0); }

// Where the brows' and the corners' AUs reach 5, in face heights — on both sides and
// on one alone alike: a brow raised by 0.04 (AU01's inner part, AU02's outer) or
// lowered by 0.03 (AU04); a corner lifted by 0.03 (AU12) or dropped by 0.02 (AU15).
constexpr double kBrowRaiseFull = 0.04, kBrowLowerFull = 0.03, kCornerLiftFull = 0.03, kCornerDropFull = 0.02;
// Where the lips' picture lets a corner's lift count fully: the end of their line
// risen by this much (face heights) against its middle.
constexpr double kLineEndFull = 0.015;
// An end of the line found again with its band's match below kLineEndLost is not
// found; at kLineEndFound or more it is.
constexpr double kLineEndLost = 0.85, kLineEndFound = 0.95;
// A full AU14 (the closed loop's 3D face): the mouth narrowed by kDimplerNarrowing of
// its width, the corners lifted by kDimplerLift face heights and the line's ends by
// kDimplerLineEnd; a pucker lifts its corners by kPuckerLift of its narrowing.
constexpr double kDimplerNarrowing = 0.045, kDimplerLift = 0.0083, kDimplerLineEnd = 0.007, kPuckerLift = 0.03;
// A pressor (AU24) narrows the outline by kPressorNarrowing of the red's thinning (its
// lips' thinned ends), by kPressorNarrowingMax of the mouth's width at most. A full
// tightener (AU23) narrows it by kTightenerNarrowing beyond that, thins the red by
// kTightenerThinning or more (kTightenerRedThinning at most) and presses the outline
// by kTightenerPressing.
constexpr double kPressorNarrowing = 0.3, kPressorNarrowingMax = 0.03;
constexpr double kTightenerNarrowing = 0.06, kTightenerThinning = 0.1, kTightenerRedThinning = 0.176,
                 kTightenerPressing = 0.17;

}  // namespace

void ActionUnitEstimator::readIntensities(const Measures& now, const Measures& d, const ImageF* image,
                                          const Landmarks* landmarks) {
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
  // The lips' red thinned on their picture (lip_appearance.h; each lip's border come
  // towards the line, in that lip's heights: parted lips move them apart), where the
  // picture still shows lips to find (their bands' match 0.5 or more: 0.72-0.99
  // through the closed loop's lip family, 0.42 at worst as AU26's jaw drops, none on
  // a mouth open on flat teeth). Lips rolled in over the teeth (AU28) leave a dark
  // band as wide as parted ones, or no valley, and a red thinned by a quarter of its
  // height or more, with the outline not opened, is lips together whatever the band
  // says (a photo-fitted face's AU28 read as parted from its third frame on, and as
  // nothing).
  constexpr double kLipsFound = 0.5;
  const bool lipsPictured = image && lipPicture_.learnt();
  const double redThinned = lipsPictured && lipLook_.match >= kLipsFound
                                ? std::max(0.0, 0.5 * (d.upperThin + d.lowerThin))
                                : 0.0;
  const double rolledIn = d.mouthHeight < 0.05 ? std::clamp((redThinned - 0.2) / 0.1, 0.0, 1.0) : 0.0;
  // Nor are lips parted that the outline sees pressed (by 0.05-0.08 of the mouth's
  // height) while the picture sees their red thinned (by 0.05-0.1): a tightener's
  // thinned lips darken the band round the line, which the finder read as a parting
  // (the closed loop's AU23 on the generic face: parted from two thirds of its ramp on,
  // and AU28 in its fourth frame).
  // With a real face's landmarks, only as far as their lips' red (51-62, 57-66, against
  // its running neutral) has thinned too, by a tenth: the outline's lips drift
  // together over a talk, and a webcam's lips are a few rows on the picture
  // (cap13_edit2: AU24 at 1 or more in 8% of its resting frames; without the
  // landmarks' say 20%).
  const bool byLandmarks = fromLandmarks_ && landmarks;
  const double neutralRed = byLandmarks ? runningNeutral(&Measures::lipsRedL, options_.neutralSeconds) : 0.0;
  const double redLeft = neutralRed > 0.0 ? -d.lipsRedL / neutralRed : 0.0;  // the landmarks' red thinned
  const double redConfirmed = byLandmarks ? std::clamp(redLeft / 0.1, 0.0, 1.0) : 1.0;
  const double thinnedShut = redConfirmed * std::clamp((-d.mouthHeight - 0.05) / 0.03, 0.0, 1.0) *
                             std::clamp((redThinned - 0.05) / 0.05, 0.0, 1.0);
  const double parted = (1.0 - std::max(rolledIn, thinnedShut)) * (!fromLips_           ? 1.0
                                           : image && !lipsNow_ ? 1.0
                                                               : std::clamp((gap - gapFloor) * mouthHeight_, 0.0, 1.0));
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
  // The chin less half of the lips' pressing together (the lower lip's middle rising
  // as the upper one's falls): the chin's window reaches up to the lower lip, whose
  // border a pressor or a tightener lifts (a photo-fitted face's AU24 read AU17 1.1).
  const double pressedTogether = std::max(0.0, std::min(d.lowerLipRise, -d.upperLipRise));
  const double chinUp = std::max(0.0, d.chinRise - 0.5 * pressedTogether), lowerLipUp = std::max(0.0, d.lowerLipRise);
  // The lower face's four measures — the wings, the upper lip (less what the lower
  // one explains), the chin, the lower lip — as a non-negative mix of AU09, AU10,
  // AU17 and the eyes themselves having moved: a lowered brow or a narrowed eye
  // changes the eyes' picture and draws their found places down, and everything
  // measured against them reads as risen alike (the closed loop's AU04+AU07: the
  // wings, the chin and both lips by 0.005 face heights, which read AU09 1.0). The
  // upper lip's measure is against the lower one's, which such a shift leaves as it
  // was. AU17 raises the chin by 0.0164 and pushes the lower lip up by 0.0087.
  const std::vector<double> lower =
      nonNegativeFit({wing, std::max(0.0, upperLip), chinUp, lowerLipUp},
                     {{0.0184, 0.0114, 0.0, 0.0}, {0.0107, 0.031, 0.0, 0.0}, {0.0, 0.0, 0.0164, 0.0087}, {0.01, 0.0, 0.01, 0.01}});
  const double nose09 = lower[0], lip10 = lower[1], chin17 = lower[2];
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
  const auto upTo = [&](double au, double landmarkMove, double full) {
    return byLandmarks ? std::min(au, scale05(landmarkMove, full)) : au;
  };
  const double au09 = upTo(5.0 * std::min(1.0, nose09), d.wingsUpL, 0.04),
               au10 = upTo(5.0 * std::min(1.0, lip10), d.lipToNoseL, 0.05);
  const double au06 = upTo(au06Patch, d.lidsUpL, 0.03);
  const double au17 = upTo(5.0 * std::min(1.0, chin17), d.chinUpL, 0.05);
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
  // brows' drop, on a photo-fitted face by more; with none of it taken off, AU04 read
  // AU43 0.9, on the photo-fitted face 1.3; with 1.7 of it 0.4 and 0.8; with
  // kBrowPress 0.15 and 0.6).
  // And less the quad's own growth in height over its width while the chin has
  // dropped: the jaw drags the quad's lower corners down, which leaves the eyes as they
  // were, and mapped back by it they read shut by as much (the closed loop's AU27 on a
  // photo-fitted face, its quad 6.5% taller: AU43 1.1 through its hold). Only with the
  // chin's drop: a head turned aside makes the quad taller over its width too, its
  // eyes as they were in height.
  const double jawStretch = patched ? std::clamp(jaw / 0.02, 0.0, 1.0) * std::max(0.0, lastStretch_ - 1.0) : 0.0;
  const double quadsShrunk = -eyeOpen - kBrowPress * std::max(0.0, browLower) - jawStretch;
  const double tracked = kClosureOnset + (kFullClosure - kClosureOnset) * scale05(quadsShrunk, 0.30) / 5.0;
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
  // (5, 2.4, 0), AU07 (1.9-3, 5, 0: 1.9 on the generic face, 3 on a photo-fitted one,
  // whose eye pictures narrow more with it) and the cheeks' push, AU06 (1-1.8, 2.5, 5:
  // 1 on the generic face, 1.8 on the photo-fitted one, whose upper lids are the
  // photo's narrower ones, fit/detect_points.h). The first is the closure, the second
  // AU07; the narrowing the others explain is no closure (a photo-fitted face's AU06
  // read AU43 1.2 from it, its AU04+AU07 1.6 with AU07's at 1.9, 0.9 at 3; its
  // AU06+AU12 1.3 with AU06's at 1, 0 at 1.8).
  static const std::vector<std::vector<double>> kEyeColumns = {{5.0, 2.4, 0.0}, {3.0, 5.0, 0.0}, {1.8, 2.5, 5.0}};
  const std::vector<double> eyeMix = nonNegativeFit({readClosure, scale05(d.lidRise, 0.0139), au06}, kEyeColumns);
  const double tightened = eyeMix[1];
  // The closure AU07 and AU06 explain, to take off what the pictures read.
  const double explained = kEyeColumns[1][0] * eyeMix[1] + kEyeColumns[2][0] * eyeMix[2];
  // Only as far as the eyes have narrowed: a lower lid's window that lags the eyes
  // through a jaw's drop (AU26: 0.004 face heights for a few frames) or a brow's
  // lowering is no AU07. Narrowed as both eyes' pictures say (their open pattern
  // going, 0.11 at a full AU07, half of it enough), or — without the landmarks — as
  // the eye quads say, less a lowered brow's press: a photo-fitted face's eyes change
  // their picture late (its AU07 read 0 until 3.8 of 5, r 0.87; with the quads 0.99).
  // With a real face's landmarks the quads, which a turning head shrinks, have no
  // say (Megamind: AU07 at 1 or more in 0.4% of its frames, 6.7% with them).
  const double quadsNarrowed =
      byLandmarks ? 0.0 : std::clamp(quadsShrunk / 0.03, 0.0, 1.0);
  const double narrowed =
      image ? std::max(quadsNarrowed, std::clamp(std::min(appearanceClosure(0), appearanceClosure(1)) / 0.025, 0.0, 1.0))
            : 1.0;
  // And only as far as it did in the frame before as well: a lid tightener holds, and
  // a blink's lids pass through its look in a frame on the way down and one on the way
  // up — the lower-lid patch leads the picture's closure (the closed loop's blink read
  // AU07 2.0 in those frames on a 120-px face, the AU43 sequence 1.15 in its first).
  const double au07Now = 5.0 * std::min(1.0, tightened) * narrowed;
  const double au07 = std::min(au07Now, au07Before_);
  au07Before_ = au07Now;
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
  // How far the upper lids have risen: on the picture, their margins (the closed
  // loop's AU05 raises them by 0.12 of the eye quads' height); without one, the eye
  // quads' tracked height (0.15 taller), which the lids' skin drags up with a raised
  // brow too (the closed loop's AU01 read AU05 2.6 from it, from the margins 0).
  // Not where a real face's landmarks are: a webcam's 12-px eyes are too coarse for
  // the margins (cap13_edit2: neither of its two widenings read AU05 1 from them,
  // both from the quads and the eyes' pattern; Megamind: AU05 at 1 or more in 3% of
  // its resting frames and one closed-eye frame, from the quads 0%).
  const double au05Lids = image && !byLandmarks ? scale05(d.upperLidRise, 0.12) : scale05(eyeOpen, 0.15);
  // The corners' lift counts only as far as the lips' picture sees the ends of their
  // line lifted too (lip_appearance.h: 0.019 face heights at a full AU12, each side
  // its own), while the lips are together: the outline, tracked through lips that
  // roll in (AU28) or tighten, lifted a corner of its own (the closed loop's AU28
  // read AU12_R 3.3). Parted lips change the line's picture; there the outline alone.
  // And only an end found again as the line's end (its band's match 0.95 or more: 0.96
  // or more through the closed loop's smiles): lips rolling in change the picture
  // there, and its best shift is no rise (the closed loop's AU28, its ends matched at
  // 0.77 as the lips rolled, read AU12_R 1.9 in that frame).
  const auto endFound = [](double match) {
    return std::clamp((match - kLineEndLost) / (kLineEndFound - kLineEndLost), 0.0, 1.0);
  };
  const auto lineAllows = [&](double lineEnd, double match) {
    return lipsPictured ? (1.0 - parted) * endFound(match) * scale05(lineEnd, kLineEndFull) + parted * 5.0 : 5.0;
  };
  // lipLook_'s ends are the image's left (the subject's right) then right.
  const double endsFound = std::min(lipLook_.endMatch[0], lipLook_.endMatch[1]);
  // AU14 dimpler: the corners drawn in — the mouth narrower — and tucked up a little
  // into their dimples, the lips as thick as they were. On the 3D face a full AU14
  // narrows the outline by 0.05 of its width and lifts its corners by 0.008 face
  // heights, and the ends of the lips' line rise on the picture by as much or more
  // (the line curls up into each corner; 0.008-0.026 on the side that shows it best).
  // A smile lifts the corners too but widens the mouth; a pucker narrows it three
  // times as far with the corners all but level (0.004 face heights at a full AU18:
  // 0.03 of its narrowing, which is taken off); a tightener or a suck narrows it with
  // the corners level. So: the corners' lift beyond a pucker's share of the narrowing,
  // as far as the mouth has narrowed and as far as an end of the line, found again,
  // has risen on the picture with the lips together — the outline lifts its corners
  // of its own through lips rolling in (the closed loop's AU28: 0.016 at a third of
  // its ramp), which the picture does not see.
  const double narrowing = std::max(0.0, -width);
  const double endRisen =
      lipsPictured ? (1.0 - parted) * std::max(endFound(lipLook_.endMatch[1]) * d.lineEndL,
                                               endFound(lipLook_.endMatch[0]) * d.lineEndR)
                   : 0.0;
  const double au14 = std::min({scale05(lift - kPuckerLift * narrowing, kDimplerLift - kPuckerLift * kDimplerNarrowing),
                                scale05(narrowing, kDimplerNarrowing), scale05(endRisen, kDimplerLineEnd)});
  // AU14's lift is no smile's: taken off the corners' before AU12 reads them (at a full
  // AU14 0.0083 face heights on both corners, each corner's own pull 0.0068 of it).
  const double au12 = std::min(scale05(lift - kDimplerLift * au14 / 5.0, kCornerLiftFull),
                               lineAllows(0.5 * (d.lineEndL + d.lineEndR), endsFound));
  // The lips' other movers narrow the mouth too, by a third of a pucker's narrowing
  // or less (the closed loop's AU14 and AU28: 5% of its width, AU18 15%; what AU23
  // and AU24 narrow it by is taken off below): narrowing counts as AU18 beyond that.
  constexpr double kPuckerOnset = 0.06, kSuckNarrowing = 0.05;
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
  // And the mouth's dark opening on the picture beyond 0.55 of the first outline's
  // height (lip_finder.h: 1.05 more at the closed loop's AU27, 0.45 at AU26's, 0.2 at
  // AU25's and AU10's): the outline, losing the stretched lips, and the chin's window,
  // losing the chin, both stop at AU26 on the photo-fitted face (its AU27 r 0.17 from
  // them). Where a real face's landmarks are, as far as their inner lips have parted
  // beyond 0.35 of the eyes' distance too: a talking mouth's inside shows dark.
  const double darkStretch = scale05(d.mouthDark - 0.55, 0.4);
  const double au27 = std::max({scale05(height - 0.40, 0.40), patched ? scale05(jaw - 0.085, 0.07) : 0.0,
                                byLandmarks ? std::min(darkStretch, scale05(d.mouthOpenL - 0.35, 0.3)) : darkStretch});
  // Pressed (AU24) or sucked in (AU28): both bring the lips' borders together, and
  // the outline reads them alike (its height 0.12 less at a full AU24, 0.2 at AU28 —
  // on a photo-fitted face, whose lips it loses as they roll in, 0.09 and 0.34), and
  // on the lips' picture (lip_appearance.h) the red thins with both (each lip by 0.11
  // of its height at a full AU24, 0.6 at AU28; 0.076 and 0.49), a lip rolling in
  // slowly at first. What tells them apart from the start is the skin: AU28 draws the
  // philtrum down after the upper lip (0.027 face heights at full on both faces,
  // nearly in proportion from its first frames), AU24 and AU23 hardly (0.0033 and
  // 0.004 with the red thinned by 0.11 and 0.18: 0.028 and 0.023 of the thinning, both
  // together 0.027; AU28 0.037 or more all along its ramp). So the red's thinning is
  // AU28's as far as the philtrum has come down by more than a pressing's share of it
  // (0.03; all of it by 0.036: AU28's first frames drew it by 0.037 and read AU24 1.1
  // with 0.039), AU28 itself the
  // philtrum's drop; and a red thinned beyond kRolledFrom, more than a pressor and a
  // tightener together thin it, is rolled in whatever the philtrum says.
  constexpr double kRolledFrom = 0.3, kRolledFull = 0.55, kPhiltrumFull = 0.027;
  constexpr double kPressingShare = 0.030, kSuckingShare = 0.036;
  const double thinning = (1.0 - parted) * redThinned;
  const double philtrumDrop = patched ? std::max(0.0, -d.philtrumRise) : 0.0;
  const double rolled = std::clamp((thinning - kRolledFrom) / 0.1, 0.0, 1.0);
  const double drawnShare = thinning > 0.0 ? philtrumDrop / thinning : 0.0;
  const double sucked =
      std::max(rolled, std::clamp((drawnShare - kPressingShare) / (kSuckingShare - kPressingShare), 0.0, 1.0));
  // Where a real face's landmarks are, AU28 only as far as their lips' red has
  // thinned too (by half of it at a full AU28): a talking mouth's lips close on
  // every m, b and p.
  const double au28Picture =
      std::max(sucked * scale05(philtrumDrop, kPhiltrumFull), rolled * scale05(thinning, kRolledFull));
  const double au28 = upTo(au28Picture, redLeft, 0.5);
  // AU23 lip tightener and AU24 lip pressor both thin the red, and the outline sees
  // both pressed alike (0.13-0.17 of its height at a full AU23, 0.09-0.12 at AU24);
  // what tells them apart is the width. The tightener draws the lips in as it thins
  // them (the closed loop's 3D face: the outline narrowed by 0.57-0.69 of the red's
  // thinning on the picture), the pressor squeezes them with the corners where they
  // were (0.3 of it, from the thinned lips' ends, and 0.03 of the mouth's width at most,
  // also with AU23: the pair narrows the mouth as AU23 alone). So AU23 is the narrowing
  // beyond a pressor's, as far as the red has thinned (a pucker narrows it more with
  // the red as thick, AU14 as far with the red as it was), while the narrowing is
  // 0.3 or more of the thinning (a red thinned five times further than the mouth
  // narrowed is rolled in, AU28's, whose suck then rules it out). Thinning here leaves
  // out a stretch's (AU20 thins the red on the picture by as much as it widens the
  // mouth) and an opening mouth's.
  const double opening = std::clamp(opened / 0.05, 0.0, 1.0);
  const double redThinner = std::max(0.0, redThinned - std::max(0.0, width)) * (1.0 - opening);
  const double pressorNarrowing = std::min(kPressorNarrowing * redThinner, kPressorNarrowingMax);
  const double drawnIn =
      redThinner > 0.01 ? std::clamp((narrowing / redThinner - kPressorNarrowing) / 0.1, 0.0, 1.0) : 0.0;
  const double lipsTightened =
      std::clamp(std::min((narrowing - pressorNarrowing) / kTightenerNarrowing, redThinner / kTightenerThinning), 0.0,
                 1.0) *
      drawnIn * (1.0 - sucked);
  // With a real face's landmarks, only as far as their lips' red has thinned too (by
  // a third at full).
  const double au23 = upTo(5.0 * lipsTightened, redLeft, 1.0 / 3.0);
  // AU24: pressed, less what a tightener presses — on the outline, or as far as the
  // picture's red has thinned beyond a tightener's (the outline loses lips thinned by
  // both: the generic face's AU23+AU24 sequence reads it pressed by 0.17 half-way and
  // 0.01 at its hold, the picture by 0.14 and 0.28).
  const double press = std::max(-height - kTightenerPressing * au23 / 5.0,
                                redConfirmed * redThinner - kTightenerRedThinning * au23 / 5.0);
  const double au24 = (1.0 - sucked) * scale05(press, 0.20);
  const double outlineDrop = scale05(d.mouthHeight - 0.10, 0.30);
  const double chinPush = 0.3 * std::max(0.0, d.chinRise);  // AU17 lifts the lower lip's middle above its corners
  intensities_ = {
      scale05(innerRaise, kBrowRaiseFull),       // AU01 inner brow raiser
      scale05(outerRaise, kBrowRaiseFull),       // AU02 outer brow raiser
      scale05(browLower, kBrowLowerFull),        // AU04 brow lowerer
      closing ? 0.0 : widened * au05Lids,        // AU05 upper lid raiser
      au06,                                      // AU06 cheek raiser
      au07,                                      // AU07 lid tightener
      au09,                                      // AU09 nose wrinkler
      au10,                                      // AU10 upper lip raiser
      au12,                                      // AU12 lip corner puller
      au14,                                      // AU14 dimpler
      scale05(-lift - chinPush, kCornerDropFull),  // AU15 lip corner depressor, less a chin raiser's push
      au17,                                      // AU17 chin raiser
      // AU18 lip pucker: narrower, lips not parted, beyond what a pressor and a
      // tightener narrow it (AU23+AU24 read AU18 2.2) and a lip suck narrows the
      // outline (the closed loop's AU28: by up to 10% as its lips roll in, which read
      // AU18 1.5)
      scale05(narrowing - pressorNarrowing - kTightenerNarrowing * au23 / 5.0 - kPuckerOnset -
                  kSuckNarrowing * au28 / 5.0,
              0.20 - kPuckerOnset) *
          (1.0 - au25 / 5.0),
      scale05(width, 0.25) * (1.0 - au12 / 5.0) * (1.0 - outlineDrop / 5.0),  // AU20 lip stretcher: wider, corners level, jaw up
      au23,                                      // AU23 lip tightener
      au24,                                      // AU24 lip pressor
      au25,                                      // AU25 lips part
      au26,                                      // AU26 jaw drop
      au27,                                      // AU27 mouth stretch
      au28,                                      // AU28 lip suck
      closure,                                   // AU43 eyes closed, whether or not it is a blink yet
      blink ? closure : 0.0,                     // AU45 blink
      std::max(0.0, closureScale(closures[0]) - explained),  // AU45_L the left eye's closure
      std::max(0.0, closureScale(closures[1]) - explained),  // AU45_R the right eye's
  };
  // One side's brow and mouth corner alone, on the scales of both's (a one-sided AU01
  // reads AU01_L 5 and AU01 2.5, their mean): AU01_L, AU01_R, AU02_L, ... AU15_R.
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(d.*kInnerRaise[e], kBrowRaiseFull));
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(d.*kOuterRaise[e], kBrowRaiseFull));
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(d.*kBrowLower[e], kBrowLowerFull));
  // A corner pulled up alone lifts the other by 0.22 of its own lift (the lips between
  // them rise with it: the closed loop's AU12_L read AU12_R 1.0): each side's own pull
  // is what is left of its lift once the other's share is out, and a smile on both
  // sides lifts each corner by its own pull and 0.22 of the other's.
  constexpr double kCornerShare = 0.22;
  for (int e = 0; e < 2; ++e) {
    const double shared = 1.0 - kCornerShare * kCornerShare;
    const double own = (d.*kCornerLift[e] - kCornerShare * d.*kCornerLift[1 - e]) / shared -
                       kDimplerLift * (1.0 - kCornerShare) / shared * au14 / 5.0;
    const double ownLift = scale05(own, kCornerLiftFull / (1.0 + kCornerShare));
    intensities_.push_back(std::min(ownLift, lineAllows(d.*kLineEnd[e], lipLook_.endMatch[1 - e])));
  }
  for (int e = 0; e < 2; ++e) intensities_.push_back(scale05(-(d.*kCornerLift[e]) - chinPush, kCornerDropFull));
}

}  // namespace facsimile::motion
