// The lips' picture in the AUs (motion/action_units.h): an outline that reads the
// lips parted while the picture shows them together reads no AU25 — what a mouth
// outline that keeps some of a word's opening does on a real face — and lips that
// part on the picture as in the outline read it; the mouth's width is measured
// as the corners' distance against the eyes' distance, so a face quad that shrinks
// under the features is no stretch and a rolled head no pucker.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>

#include "motion/action_units.h"
#include "motion/anthropometric.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

constexpr int kSize = 220;
const FaceBox kBox{45, 30, 130, 150};

// Skin with a fixed texture and the lips where anthropometric.h puts the mouth in
// kBox: a dark line between them, or a gap `gap` rows tall; each lip `lips` rows
// from the line; the skin under the lips (the chin) `jaw` rows lower, as a jaw's
// drop takes it (AU26 counts only as far as the chin has dropped).
ImageF drawFace(double gap, double lips = 8.0, int jaw = 0) {
  ImageF img(kSize, kSize, 1, 0.0f);
  const FaceRegions regions = anthropometricRegions(kBox);
  const double lipLine = regions[RegionId::Mouth][0].y;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const int from = y > lipLine + 9.0 ? y - jaw : y;
      const uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(from) * 19349663u;
      img.at(x, y) = 150.0f + static_cast<float>(h % 7) - 3.0f;
    }
  // The eyes: a dark iris in a bright eye, for their windows to follow.
  for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) {
    const auto& quad = regions[id];
    const double ex = 0.5 * (quad[0].x + quad[1].x), ey = 0.5 * (quad[0].y + quad[3].y);
    const double rx = 0.4 * (quad[1].x - quad[0].x), ry = 0.3 * (quad[3].y - quad[0].y);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const double u = (x - ex) / rx, v = (y - ey) / ry;
        if (u * u + v * v < 1.0) img.at(x, y) = std::hypot(x - ex, y - ey) < 0.45 * ry + 2.0 ? 25.0f : 225.0f;
      }
  }
  const auto& mouth = regions[RegionId::Mouth];
  const double left = mouth[0].x, right = mouth[4].x, line = mouth[0].y;
  for (int x = static_cast<int>(left); x <= static_cast<int>(right); ++x)
    for (int y = static_cast<int>(line) - 9; y <= static_cast<int>(line) + 9; ++y) {
      const double d = std::abs(y - line);
      float& p = img.at(x, y);
      if (d <= std::max(1.5, gap / 2.0)) p = gap > 0.0 ? 30.0f : 90.0f;  // the line or the gap
      else if (d < lips) p -= 25.0f;                                 // the lips
    }
  return img;
}

// The outline's lower lip lowered by `drop` px (the middle by all of it, the points
// beside it by most): what its flow says, whatever the picture shows.
FaceRegions lowered(double drop) {
  FaceRegions r = anthropometricRegions(kBox);
  auto& mouth = r[RegionId::Mouth];
  mouth[5].y += 0.85 * drop;
  mouth[6].y += drop;
  mouth[7].y += 0.85 * drop;
  return r;
}

// Per AU its value in every frame: 10 neutral frames, then `frames` more of
// `regions` over `image`.
std::map<std::string, std::vector<double>> estimate(const FaceRegions& regions, const ImageF& image, int frames = 20) {
  const FaceRegions start = anthropometricRegions(kBox);
  ActionUnitOptions options;
  options.neutralFrames = 10;
  ActionUnitEstimator estimator(start, options);
  const ImageF neutral = drawFace(0.0);
  for (int f = 0; f < 10; ++f) estimator.addFrame(RegionFits{}, start, &neutral);
  std::map<std::string, std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    estimator.addFrame(RegionFits{}, regions, &image);
    for (size_t i = 0; i < actionUnitNames().size(); ++i) out[actionUnitNames()[i]].push_back(estimator.intensities()[i]);
  }
  return out;
}

double last(const std::vector<double>& v) { return v.back(); }

}  // namespace

TEST(MouthPicture, AnOutlineReadingPartedLipsThePictureSeesTogetherReadsNoAU25) {
  const auto together = estimate(lowered(6.0), drawFace(0.0));
  EXPECT_LT(last(together.at("AU25")), 0.5);
  EXPECT_LT(last(together.at("AU26")), 0.5);
  // Without a picture, the outline alone says they parted.
  const FaceRegions start = anthropometricRegions(kBox);
  ActionUnitEstimator blind(start);
  for (int f = 0; f < 10; ++f) blind.addFrame(RegionFits{}, start);
  blind.addFrame(RegionFits{}, lowered(6.0));
  EXPECT_GE(blind.intensity("AU25"), 4.0);
}

TEST(MouthPicture, LipsPartedOnThePictureAndTheOutlineReadAU25AndAU26) {
  // Without the chin's drop, the same opening is the lips' alone: AU25, no AU26.
  const auto lipsOnly = estimate(lowered(12.0), drawFace(10.0));
  EXPECT_GE(last(lipsOnly.at("AU25")), 4.0);
  EXPECT_LT(last(lipsOnly.at("AU26")), 0.5);
  const auto parted = estimate(lowered(12.0), drawFace(10.0, 8.0, 10));
  EXPECT_GE(last(parted.at("AU25")), 4.0);
  EXPECT_GE(last(parted.at("AU26")), 1.0);
}

TEST(MouthPicture, LipsPressedThinnerWhileTogetherReadAU24) {
  // The outline's lips thinner (the lower one raised), the picture's lips together
  // and thinner too.
  const auto pressed = estimate(lowered(-4.0), drawFace(0.0, 5.0));
  EXPECT_GE(last(pressed.at("AU24")), 2.0);
  EXPECT_LT(last(pressed.at("AU25")), 0.5);
  // The outline's alone, over lips the picture shows as thick as at rest: what an
  // outline whose lips drift together does over a talk. No press.
  const auto drifted = estimate(lowered(-4.0), drawFace(0.0));
  EXPECT_LT(last(drifted.at("AU24")), 0.5);
}

TEST(MouthPicture, AFaceQuadThatShrinksIsNoStretch) {
  // The face's quad 8% smaller about its centre, the face in the picture and its
  // features' outlines as they were (a quad the jaw drags). Measured against the
  // quad the mouth would read 8% wider; against the eyes, where their windows follow
  // them on the picture, it has not changed.
  FaceRegions shrunk = anthropometricRegions(kBox);
  const double cx = kBox.x + kBox.width / 2, cy = kBox.y + kBox.height / 2;
  for (Point& p : shrunk[RegionId::Face]) p = {cx + 0.92 * (p.x - cx), cy + 0.92 * (p.y - cy)};
  const auto aus = estimate(shrunk, drawFace(0.0), 40);
  EXPECT_LT(last(aus.at("AU20")), 0.5);
  EXPECT_LT(last(aus.at("AU18")), 0.5);
}

TEST(MouthPicture, AHeadRolledIsNoPucker) {
  // Every region turned 25° about the face's centre (a head rolled): the corners'
  // distance is as it was, though their horizontal span is 9% shorter.
  const FaceRegions start = anthropometricRegions(kBox);
  FaceRegions rolled = start;
  const double cx = kBox.x + kBox.width / 2, cy = kBox.y + kBox.height / 2, c = std::cos(0.436), s = std::sin(0.436);
  for (auto& outline : rolled.outlines)
    for (Point& p : outline) p = {cx + c * (p.x - cx) - s * (p.y - cy), cy + s * (p.x - cx) + c * (p.y - cy)};
  ActionUnitEstimator estimator(start);
  for (int f = 0; f < 10; ++f) estimator.addFrame(RegionFits{}, start);
  estimator.addFrame(RegionFits{}, rolled);
  EXPECT_LT(estimator.intensity("AU18"), 0.5);
  EXPECT_LT(estimator.intensity("AU20"), 0.5);
}

// Lips the picture does not find near the outline — open on their teeth (brighter
// than the lips: no valley between them), or wider than a valley's reach — are
// parted: the outline says how far. (Holding the last band the picture saw read a
// mouth open on its teeth as closed: cap13_edit2's AU25 missed 106 of the 310
// frames where the landmarks' lips are apart.)
TEST(MouthPicture, LipsThePictureCannotFindAreReadFromTheOutline) {
  ImageF open = drawFace(0.0, 8.0, 10);
  const FaceRegions start = anthropometricRegions(kBox);
  const auto& mouth = start[RegionId::Mouth];
  for (int x = static_cast<int>(mouth[0].x) - 2; x <= static_cast<int>(mouth[4].x) + 2; ++x)
    for (int y = static_cast<int>(mouth[0].y) - 10; y <= static_cast<int>(mouth[0].y) + 10; ++y)
      open.at(x, y) = 150.0f;  // no line, no lips: the teeth's brightness, flat
  const auto read = estimate(lowered(12.0), open);
  EXPECT_GE(last(read.at("AU25")), 4.0);
  EXPECT_GE(last(read.at("AU26")), 1.0);
  EXPECT_LT(last(read.at("AU24")), 0.5);
}
