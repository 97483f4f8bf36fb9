// Motion → Action Units on synthetic sequences with exact flow (the real face image
// of tests/support/region_sequence.h, the head moving throughout): a brow raise
// drives AU1 and AU2 and not AU4, an eye closure AU45 then AU43, a smile AU12; and
// Table 2's labels name the motions.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "motion/action_units.h"
#include "support/region_sequence.h"
#include "support/test_images.h"

using namespace facsimile;
using namespace facsimile::motion;
using facsimile::testing::RegionStep;

namespace {

constexpr int kNeutral = 10;

std::vector<RegionStep> script(int active, int hold, void (*expression)(RegionStep&)) {
  return facsimile::testing::heldExpression(kNeutral, active, hold, expression);
}

struct Outcome {
  std::map<std::string, double> peak;  // per AU, over the sequence
  std::map<std::string, int> labelled; // "region quantity label" -> frames
};

Outcome run(const std::vector<RegionStep>& steps) {
  const ImageF face = facsimile::testing::megamindFace(30);
  const auto seq = facsimile::testing::makeRegionSequence(face, facsimile::testing::megamindRegions(), steps);
  RegionTracker tracker(seq.truth[0], face.width, face.height);
  ActionUnitOptions options;
  options.neutralFrames = kNeutral;
  ActionUnitEstimator estimator(seq.truth[0], options);
  Outcome out;
  for (size_t t = 0; t < steps.size(); ++t) {
    tracker.step(seq.flows[t], nullptr, seq.fromFirst[t], nullptr);
    estimator.addFrame(tracker.velocities(), tracker.regions());
    for (size_t i = 0; i < actionUnitNames().size(); ++i)
      out.peak[actionUnitNames()[i]] = std::max(out.peak[actionUnitNames()[i]], estimator.intensities()[i]);
    for (RegionId id : kRegions) {
      const auto labels = estimator.labels(id);
      for (int q = 0; q < kQuantityCount; ++q)
        if (!labels[q].empty())
          ++out.labelled[std::string(regionName(id)) + " " + std::string(quantityName(Quantity(q))) + " " +
                         std::string(labels[q])];
    }
  }
  for (const auto& [au, value] : out.peak)
    if (value > 0.0) std::printf("  %s peak %.2f\n", au.c_str(), value);
  return out;
}

double peakOf(const Outcome& o, const char* au) { return o.peak.at(au); }

}  // namespace

TEST(ActionUnits, BrowRaiseDrivesAU1AndAU2NotAU4) {
  const Outcome o = run(script(15, 10, [](RegionStep& s) {
    for (RegionId id : {RegionId::BrowLeft, RegionId::BrowRight}) s.own[static_cast<int>(id)].a[3] = -0.25;
  }));
  EXPECT_GE(peakOf(o, "AU01"), 1.0);
  EXPECT_GE(peakOf(o, "AU02"), 1.0);
  EXPECT_LT(peakOf(o, "AU04"), 0.5);
  EXPECT_LT(peakOf(o, "AU12"), 0.5);
  EXPECT_LT(peakOf(o, "AU43"), 0.5);
  EXPECT_GE(o.labelled.count("brow_left vertical moves up"), 1u);
  EXPECT_EQ(o.labelled.count("brow_left vertical moves down"), 0u);
}

TEST(ActionUnits, EyeClosureDrivesAU45ThenAU43) {
  // The lids come down over 8 frames and stay down for a second (25 fps).
  const Outcome o = run(script(8, 25, [](RegionStep& s) {
    for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) s.own[static_cast<int>(id)].a[5] = -0.05;
  }));
  EXPECT_GE(peakOf(o, "AU45"), 1.0);  // the closure's first half second
  EXPECT_GE(peakOf(o, "AU43"), 1.0);  // then eyes closed
  EXPECT_LT(peakOf(o, "AU01"), 0.5);
  EXPECT_LT(peakOf(o, "AU12"), 0.5);
  EXPECT_GE(o.labelled.count("eye_left deformation stretches horizontally"), 1u);  // a1 - a5 > 0: squashed
}

TEST(ActionUnits, SmileDrivesAU12) {
  const Outcome o = run(script(15, 10, [](RegionStep& s) {
    MotionParams& m = s.own[static_cast<int>(RegionId::Mouth)];
    m.c = -3e-4;  // corners up
    m.a[1] = 0.004;  // and a little wider
  }));
  EXPECT_GE(peakOf(o, "AU12"), 1.0);
  EXPECT_EQ(peakOf(o, "AU15"), 0.0);
  EXPECT_LT(peakOf(o, "AU01"), 0.5);
  EXPECT_LT(peakOf(o, "AU43"), 0.5);
  EXPECT_GE(o.labelled.count("mouth curvature bends up"), 1u);
}

TEST(ActionUnits, Table2Labels) {
  EXPECT_EQ(actionLabel(Quantity::Horizontal, 0.3, 0.1), "moves right");
  EXPECT_EQ(actionLabel(Quantity::Vertical, -0.3, 0.1), "moves up");
  EXPECT_EQ(actionLabel(Quantity::Divergence, 0.05, 0.1), "");
  EXPECT_EQ(actionLabel(Quantity::Curvature, -1e-3, 1e-4), "bends up");
  EXPECT_EQ(actionLabel(Quantity::Curl, 0.2, 0.1), "turns clockwise");
  EXPECT_EQ(actionLabel(Quantity::Deformation, -0.2, 0.1), "stretches vertically");
}

namespace {

// Ten neutral frames at 25 fps, as the tests below learn from.
ActionUnitOptions tenNeutralFrames() {
  ActionUnitOptions options;
  options.neutralFrames = 10;
  options.fps = 25.0;
  return options;
}

// The brows of `regions` raised by `rise` px (head still, the rest of the face too).
FaceRegions browsRaised(FaceRegions regions, double rise) {
  for (RegionId id : {RegionId::BrowLeft, RegionId::BrowRight})
    for (Point& p : regions[id]) p.y -= rise;
  return regions;
}

}  // namespace

// The person's neutral (ActionUnitOptions::neutralSeconds): brows that settle 6 px
// higher and stay there — a tracker's slide on the face, a face relaxing — read as
// raised at first and as at rest once they have held for most of the neutral's
// half minute, and a raise from there reads as AU01 again; a track shorter than
// the prior keeps the neutral frames' own.
TEST(ActionUnits, TheNeutralFollowsSlowChangesNotExpressions) {
  const FaceRegions start = facsimile::testing::megamindRegions();
  const ActionUnitOptions options = tenNeutralFrames();
  ActionUnitEstimator estimator(start, options);
  const RegionFits still{};
  for (int f = 0; f < 10; ++f) estimator.addFrame(still, start);
  estimator.addFrame(still, browsRaised(start, 6.0));
  EXPECT_GE(estimator.intensity("AU01"), 1.0) << "a new raise reads as one";
  for (int f = 0; f < 25 * 25; ++f) estimator.addFrame(still, browsRaised(start, 6.0));
  EXPECT_LT(estimator.intensity("AU01"), 0.5) << "25 s held: the brows' new rest";
  for (int f = 0; f < 25; ++f) estimator.addFrame(still, browsRaised(start, 12.0));
  EXPECT_GE(estimator.intensity("AU01"), 1.0) << "a raise from the new rest";

  // A short track (2 s, under priorSeconds): the raise held for its second half
  // reads as much at its end as at its start.
  ActionUnitEstimator brief(start, options);
  for (int f = 0; f < 10; ++f) brief.addFrame(still, start);
  double first = 0.0;
  for (int f = 0; f < 50; ++f) {
    brief.addFrame(still, browsRaised(start, f < 25 ? 0.0 : 6.0));
    if (f == 25) first = brief.intensity("AU01");
  }
  EXPECT_GE(first, 1.0);
  EXPECT_NEAR(brief.intensity("AU01"), first, 1e-9);
}

// The brows are measured on the eye line, not by the face quad: a quad stretched
// up and down about the eyes (a talking face's jaw and forehead drag it so; on
// cap13_edit2 it stretched and sheared every few words) is no movement of the
// brows, which stay where they are over the eyes. Mapped back by the quad, the
// brows' height over the eyes shrank with it and read as lowered (AU04).
TEST(ActionUnits, AStretchedFaceQuadIsNoBrowMovement) {
  const FaceRegions start = facsimile::testing::megamindRegions();
  const ActionUnitOptions options = tenNeutralFrames();
  ActionUnitEstimator estimator(start, options);
  const RegionFits still{};
  for (int f = 0; f < 10; ++f) estimator.addFrame(still, start);
  double eyes = 0.0;
  for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight})
    for (const Point& p : start[id]) eyes += p.y / 8.0;
  FaceRegions stretched = start;
  for (Point& p : stretched[RegionId::Face]) p.y = eyes + 1.15 * (p.y - eyes);
  for (int f = 0; f < 5; ++f) estimator.addFrame(still, stretched);
  EXPECT_LT(estimator.intensity("AU01"), 0.5);
  EXPECT_LT(estimator.intensity("AU02"), 0.5);
  EXPECT_LT(estimator.intensity("AU04"), 0.5);
  // And a raise over the eyes still reads through the stretched quad.
  for (int f = 0; f < 5; ++f) estimator.addFrame(still, browsRaised(stretched, 6.0));
  EXPECT_GE(estimator.intensity("AU01"), 1.0);
  EXPECT_GE(estimator.intensity("AU02"), 1.0);
}

namespace {

// Landmarks of a level face: eyes 40 apart, the brows 20 over them (each 5 points,
// raised by `browRise`), the mouth's corners 30 apart under them, `widen` times that.
Landmarks levelFace(double widen = 1.0, double browRise = 0.0) {
  Landmarks p{};
  for (int i = 36; i < 42; ++i) p[i] = {80.0, 70.0};
  for (int i = 42; i < 48; ++i) p[i] = {120.0, 70.0};
  for (int i = 17; i < 27; ++i) p[i] = {i < 22 ? 64.0 + 8.0 * (i - 17) : 104.0 + 8.0 * (i - 22), 50.0 - browRise};
  p[48] = {100.0 - 15.0 * widen, 120.0};
  p[54] = {100.0 + 15.0 * widen, 120.0};
  return p;
}

}  // namespace

// With landmarks, the mouth's width is theirs (face_landmarks.h): their corners 20%
// further apart than in the first frame read as AU20 with the outline still, and an
// outline whose corners drift apart is no AU20 while the landmarks' stay.
TEST(ActionUnits, WithLandmarksTheMouthsWidthIsTheirs) {
  const FaceRegions start = facsimile::testing::megamindRegions();
  const ActionUnitOptions options = tenNeutralFrames();
  const RegionFits still{};
  ActionUnitEstimator estimator(start, options);
  const Landmarks rest = levelFace(), wide = levelFace(1.2);
  for (int f = 0; f < 10; ++f) estimator.addFrame(still, start, nullptr, &rest);
  estimator.addFrame(still, start, nullptr, &wide);
  EXPECT_GE(estimator.intensity("AU20"), 3.0);
  EXPECT_LT(estimator.intensity("AU18"), 0.5);

  // The outline's corners 10% further apart, the landmarks' where they were.
  FaceRegions drifted = start;
  const Bounds mouth = boundsOf(start[RegionId::Mouth]);
  const double middle = 0.5 * (mouth.minX + mouth.maxX);
  for (Point& p : drifted[RegionId::Mouth]) p.x = middle + 1.1 * (p.x - middle);
  ActionUnitEstimator held(start, options);
  for (int f = 0; f < 10; ++f) held.addFrame(still, start, nullptr, &rest);
  held.addFrame(still, drifted, nullptr, &rest);
  EXPECT_LT(held.intensity("AU20"), 0.5);
  ActionUnitEstimator alone(start, options);  // without landmarks the outline says
  for (int f = 0; f < 10; ++f) alone.addFrame(still, start);
  alone.addFrame(still, drifted);
  EXPECT_GE(alone.intensity("AU20"), 1.0);
}

// With landmarks, the brows' heights are theirs over their eye line: landmark brows
// raised by a tenth of the eyes' distance read as AU01 and AU02 with the outlines
// still, and outlines raised with the landmarks' brows still read nothing.
TEST(ActionUnits, WithLandmarksTheBrowsAreTheirs) {
  const FaceRegions start = facsimile::testing::megamindRegions();
  const ActionUnitOptions options = tenNeutralFrames();
  const RegionFits still{};
  const Landmarks rest = levelFace(), raised = levelFace(1.0, 4.0);
  ActionUnitEstimator estimator(start, options);
  for (int f = 0; f < 10; ++f) estimator.addFrame(still, start, nullptr, &rest);
  estimator.addFrame(still, start, nullptr, &raised);
  EXPECT_GE(estimator.intensity("AU01"), 1.0);
  EXPECT_GE(estimator.intensity("AU02"), 1.0);
  EXPECT_LT(estimator.intensity("AU04"), 0.5);
  ActionUnitEstimator held(start, options);
  for (int f = 0; f < 10; ++f) held.addFrame(still, start, nullptr, &rest);
  held.addFrame(still, browsRaised(start, 6.0), nullptr, &rest);
  EXPECT_LT(held.intensity("AU01"), 0.5);
  EXPECT_LT(held.intensity("AU02"), 0.5);
}
