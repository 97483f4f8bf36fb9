// An eye's state from its picture (motion/eye_appearance.h) on drawn eyes: an
// almond of sclera with a dark iris under a lash line, on noisy skin, which a lid
// closes down onto the lower lid. Open reads as at rest, shut as closed, wherever the
// head carries the eye; the window follows an eye that drifts from where the face
// carries it, and an open eye the face has left further behind is found there; through the AU estimator a closure is AU43, its first half second AU45 too, both
// eyes apart in AU45_L/AU45_R, and AU05 stays 0 while they are shut; one eye's closure
// counts only where the landmarks' eye narrows too, a blink of both without them.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>
#include <string>
#include <tuple>

#include "motion/action_units.h"
#include "motion/anthropometric.h"
#include "motion/eye_appearance.h"
#include "motion/face_landmarks.h"

using namespace facsimile;
using namespace facsimile::motion;

namespace {

constexpr int kSize = 200;

// The face box of the drawn face, and its regions by proportion.
const FaceBox kBox{40, 30, 120, 130};

struct EyeDrawing {
  double opening = 1.0;  // the upper lid's height over the lower's, 1 open, 0 shut
  double dy = 0.0;       // the eye drawn this far below where the face carries it
};

// Skin with a fixed pseudo-random texture, the two eyes drawn into it, everything
// moved by (shiftX, shiftY).
ImageF drawFace(EyeDrawing left, EyeDrawing right, double shiftX = 0.0, double shiftY = 0.0) {
  ImageF img(kSize, kSize, 1, 0.0f);
  const FaceRegions regions = anthropometricRegions(kBox);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      // Unsigned arithmetic: the products overflow, which for int is undefined.
      const uint32_t h = static_cast<uint32_t>(x - static_cast<int>(shiftX)) * 73856093u ^
                         static_cast<uint32_t>(y - static_cast<int>(shiftY)) * 19349663u;
      img.at(x, y) = 150.0f + static_cast<float>(h % 7) - 3.0f;
    }
  auto eye = [&](RegionId id, const EyeDrawing& d) {
    const auto& quad = regions[id];
    const double cx = 0.25 * (quad[0].x + quad[1].x + quad[2].x + quad[3].x) + shiftX;
    const double cy = 0.25 * (quad[0].y + quad[1].y + quad[2].y + quad[3].y) + shiftY + d.dy;
    const double halfWidth = 0.45 * (quad[1].x - quad[0].x), halfHeight = 0.35 * (quad[3].y - quad[0].y);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const double u = (x - cx) / halfWidth;
        if (std::abs(u) >= 1.0) continue;
        const double bulge = 1.0 - u * u;
        const double lower = cy + 0.6 * halfHeight * bulge;
        const double upper = lower - d.opening * 1.6 * halfHeight * bulge;
        const double lash = std::abs(y - upper);
        if (lash < 1.2) {
          img.at(x, y) = 40.0f;
        } else if (y > upper && y < lower) {
          const double iris = std::hypot(x - cx, y - (cy - 0.1 * halfHeight));
          img.at(x, y) = iris < 0.22 * halfWidth ? 20.0f : iris < 0.45 * halfWidth ? 70.0f : 225.0f;
        }
      }
  };
  eye(RegionId::EyeLeft, left);
  eye(RegionId::EyeRight, right);
  return img;
}

std::vector<Point> shifted(std::vector<Point> quad, double dx, double dy) {
  for (Point& p : quad) p.x += dx, p.y += dy;
  return quad;
}

EyeAppearance learnt(RegionId id, int frames = 10) {
  const FaceRegions regions = anthropometricRegions(kBox);
  EyeAppearance eye(regions[RegionId::Face], regions[id]);
  const ImageF open = drawFace({}, {});
  for (int i = 0; i < frames; ++i) eye.learn(open, regions[RegionId::Face]);
  eye.finishLearning();
  return eye;
}

}  // namespace

TEST(EyeAppearance, OpenReadsAsAtRestAndShutAsClosed) {
  EyeAppearance eye = learnt(RegionId::EyeLeft);
  const auto face = anthropometricRegions(kBox)[RegionId::Face];
  const EyeLook open = eye.look(drawFace({}, {}), face);
  EXPECT_GT(open.similarity, 0.99);
  EXPECT_NEAR(open.openness, 1.0, 0.051);
  const EyeLook shut = eye.look(drawFace({0.0}, {}), face);
  EXPECT_LT(shut.similarity, 0.6);
  EXPECT_LE(shut.openness, 0.75);
  const EyeLook half = eye.look(drawFace({0.5}, {}), face);
  EXPECT_GT(half.similarity, shut.similarity);
  EXPECT_LT(half.similarity, open.similarity);
}

TEST(EyeAppearance, AnUpperLidRaisedRisesAndTheWholeEyeMovedDoesNot) {
  const auto regions = anthropometricRegions(kBox);
  const double quadHeight = regions[RegionId::EyeLeft][3].y - regions[RegionId::EyeLeft][0].y;
  const auto lidRise = [&](EyeDrawing d) { return learnt(RegionId::EyeLeft).look(drawFace(d, {}), regions[RegionId::Face]).lidRise; };
  EXPECT_NEAR(lidRise({}), 0.0, 1e-9);
  // Opened 1.3 times as wide: the upper lid up by 0.3 x 1.6 of the drawing's
  // half-height (0.35 of the quad's height) at the eye's middle, a little less
  // towards the corners.
  const double raised = lidRise({1.3});
  std::printf("upper lid raised by %.3f quad heights: lidRise %.3f\n", 0.3 * 1.6 * 0.35, raised);
  EXPECT_GT(raised, 0.7 * 0.3 * 1.6 * 0.35);
  EXPECT_LT(raised, 1.1 * 0.3 * 1.6 * 0.35);
  // The whole eye 2 px (about 0.1 of the quad's height) lower than the face carries
  // it: both lids alike, no rise.
  EXPECT_NEAR(lidRise({1.0, 2.0}), 0.0, 0.1 / quadHeight);
  // Half shut: the upper lid down.
  EXPECT_LT(lidRise({0.5}), -0.1);
}

TEST(EyeAppearance, TheWindowMovesWithTheFace) {
  EyeAppearance eye = learnt(RegionId::EyeRight);
  const auto face = anthropometricRegions(kBox)[RegionId::Face];
  // The whole face 7.5 px right and 4.25 px down, its quad with it.
  const ImageF moved = drawFace({}, {}, 7.5, 4.25);
  const EyeLook look = eye.look(moved, shifted(face, 7.5, 4.25));
  EXPECT_GT(look.similarity, 0.9);  // sampled half a pixel off the drawing's grid
  EXPECT_NEAR(look.openness, 1.0, 0.051);
}

TEST(EyeAppearance, TheWindowFollowsAnEyeThatDrifts) {
  EyeAppearance eye = learnt(RegionId::EyeLeft);
  const auto face = anthropometricRegions(kBox)[RegionId::Face];
  // The eye 2 px lower than the face's corners say (a face quad sliding up).
  const ImageF drifted = drawFace({1.0, 2.0}, {});
  for (int i = 0; i < 20; ++i) eye.look(drifted, face);
  EXPECT_NEAR(eye.offset().y, 2.0, 0.5);
  EXPECT_NEAR(eye.offset().x, 0.0, 0.5);
  EXPECT_GT(eye.look(drifted, face).similarity, 0.95);
}

TEST(EyeAppearance, AnOpenEyeLeftBehindIsFoundFurtherOff) {
  // The eye 5 px lower than the face's corners say, all at once (a face quad that
  // mis-tracks a head turn): too far for the window's frame-to-frame search, within
  // its reach. It reads open, and the window does not jump there.
  EyeAppearance eye = learnt(RegionId::EyeLeft);
  const auto face = anthropometricRegions(kBox)[RegionId::Face];
  const EyeLook look = eye.look(drawFace({1.0, 5.0}, {}), face);
  EXPECT_GT(look.similarity, 0.95);
  EXPECT_NEAR(look.openness, 1.0, 0.051);
  EXPECT_LT(std::hypot(eye.offset().x, eye.offset().y), 1.0);
  // Shut there, it still reads shut.
  const EyeLook shut = eye.look(drawFace({0.0, 5.0}, {}), face);
  EXPECT_LT(shut.similarity, 0.6);
  EXPECT_LE(shut.openness, 0.75);
}

TEST(EyeAppearance, AShutEyeDoesNotPullTheWindow) {
  EyeAppearance eye = learnt(RegionId::EyeLeft);
  const auto face = anthropometricRegions(kBox)[RegionId::Face];
  const ImageF shut = drawFace({0.0}, {});
  for (int i = 0; i < 50; ++i) eye.look(shut, face);  // two seconds shut
  EXPECT_LT(std::hypot(eye.offset().x, eye.offset().y), 0.5);
}

namespace {

// The estimator over `frames` of still regions, the eyes drawn by `drawing(frame)`;
// per AU, its value in every frame.
template <typename Drawing>
std::map<std::string, std::vector<double>> estimate(int frames, Drawing drawing,
                                                    double (*taller)(int frame) = nullptr,
                                                    Landmarks (*landmarks)(int frame) = nullptr) {
  const FaceRegions start = anthropometricRegions(kBox);
  ActionUnitOptions options;
  options.neutralFrames = 10;
  options.fps = 25.0;
  ActionUnitEstimator estimator(start, options);
  std::map<std::string, std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    const auto [left, right] = drawing(f);
    const ImageF image = drawFace(left, right);
    // The eye quads' top edges raised by `taller(f)` of their height: what their flow
    // says, whether or not the lids moved.
    FaceRegions regions = start;
    if (taller)
      for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) {
        const double rise = taller(f) * (regions[id][3].y - regions[id][0].y);
        regions[id][0].y -= rise;
        regions[id][1].y -= rise;
      }
    Landmarks points{};
    if (landmarks) points = landmarks(f);
    estimator.addFrame(RegionFits{}, regions, &image, landmarks ? &points : nullptr);
    for (size_t i = 0; i < actionUnitNames().size(); ++i) out[actionUnitNames()[i]].push_back(estimator.intensities()[i]);
  }
  return out;
}

double peak(const std::vector<double>& v, int from = 0, int to = 1 << 30) {
  double best = 0.0;
  for (int i = from; i < static_cast<int>(v.size()) && i < to; ++i) best = std::max(best, v[i]);
  return best;
}

}  // namespace

// AU43 (eyes closed) is the closure whenever the eyes are shut; AU45 (a blink) only
// for a closure's first half second, which a blink's is.
TEST(EyeAppearance, ABlinkIsAU45AndALongClosureAU43) {
  // Frames 20-22 a blink, 40-99 shut (2.4 s), open otherwise.
  const auto aus = estimate(120, [](int f) {
    const bool shut = (f >= 20 && f <= 22) || (f >= 40 && f < 100);
    return std::pair{EyeDrawing{shut ? 0.0 : 1.0}, EyeDrawing{shut ? 0.0 : 1.0}};
  });
  EXPECT_GE(peak(aus.at("AU45"), 20, 23), 4.0);
  EXPECT_GE(peak(aus.at("AU43"), 20, 23), 4.0);  // shut, as a blink shuts them
  EXPECT_LT(peak(aus.at("AU45"), 11, 20), 0.5);  // open: nothing
  EXPECT_LT(peak(aus.at("AU45"), 24, 40), 0.5);
  EXPECT_GE(peak(aus.at("AU43"), 60, 100), 4.0);  // past half a second: closed, not a blink
  EXPECT_LT(peak(aus.at("AU45"), 60, 100), 0.5);
  EXPECT_LT(peak(aus.at("AU05")), 0.5);           // never "opened wider" while shut
  EXPECT_LT(peak(aus.at("AU45"), 101), 0.5);      // open again
  EXPECT_LT(peak(aus.at("AU43"), 101), 0.5);
}

TEST(EyeAppearance, EyesLeftBehindAreNoBlink) {
  // Frames 20-34 both eyes drawn 5 px under where the face carries them, open.
  const auto aus = estimate(40, [](int f) {
    const double dy = f >= 20 && f < 35 ? 5.0 : 0.0;
    return std::pair{EyeDrawing{1.0, dy}, EyeDrawing{1.0, dy}};
  });
  EXPECT_LT(peak(aus.at("AU45")), 0.5);
  EXPECT_LT(peak(aus.at("AU43")), 0.5);
}

namespace {

// Landmarks whose eyes have these aspect ratios (the subject's left, then right);
// the other points at the origin.
Landmarks eyesWithAspects(double left, double right) {
  Landmarks p{};
  for (const auto& [o, aspect, cx] : {std::tuple{42, left, 120.0}, std::tuple{36, right, 80.0}}) {
    const double cy = 70.0, h = 10.0 * aspect;  // corners 20 apart: the ratio is h / 10
    p[o] = {cx - 10.0, cy};
    p[o + 3] = {cx + 10.0, cy};
    p[o + 1] = {cx - 3.0, cy - h};
    p[o + 2] = {cx + 3.0, cy - h};
    p[o + 4] = {cx + 3.0, cy + h};
    p[o + 5] = {cx - 3.0, cy + h};
  }
  return p;
}

}  // namespace

TEST(EyeAppearance, OneEyesClosureCountsWhereTheLandmarksEyeNarrowsToo) {
  // The left eye's picture shut for frames 20-24, the right one open throughout.
  auto wink = [](int f) { return std::pair{EyeDrawing{f >= 20 && f <= 24 ? 0.0 : 1.0}, EyeDrawing{1.0}}; };
  EXPECT_NEAR(eyeAspect(eyesWithAspects(0.3, 0.2), 0), 0.3, 1e-9);
  EXPECT_NEAR(eyeAspect(eyesWithAspects(0.3, 0.2), 1), 0.2, 1e-9);
  // The landmarks' eyes open throughout (a picture changed by a turn or a glint):
  // no closure.
  const auto vetoed = estimate(40, wink, nullptr, [](int) { return eyesWithAspects(0.3, 0.3); });
  EXPECT_LT(peak(vetoed.at("AU45_L")), 0.5);
  EXPECT_LT(peak(vetoed.at("AU45")), 0.5);
  // The landmarks' left eye narrowed with it: the wink.
  const auto confirmed = estimate(40, wink, nullptr, [](int f) {
    return eyesWithAspects(f >= 20 && f <= 24 ? 0.12 : 0.3, 0.3);
  });
  EXPECT_GE(peak(confirmed.at("AU45_L"), 20, 25), 4.0);
  EXPECT_LT(peak(confirmed.at("AU45_R")), 0.5);
}

TEST(EyeAppearance, ABlinkOfBothEyesNeedsNoLandmarks) {
  // Both pictures shut for frames 20-22, the landmarks' eyes open (as on the closed
  // loop's renders, whose lids they do not follow): a blink all the same.
  const auto aus = estimate(
      40, [](int f) {
        const double opening = f >= 20 && f <= 22 ? 0.0 : 1.0;
        return std::pair{EyeDrawing{opening}, EyeDrawing{opening}};
      },
      nullptr, [](int) { return eyesWithAspects(0.3, 0.3); });
  EXPECT_GE(peak(aus.at("AU45"), 20, 23), 4.0);
}

TEST(EyeAppearance, AWinkIsOneEye) {
  // The subject's left eye shut for frames 20-24, the right one open throughout.
  const auto aus = estimate(40, [](int f) {
    return std::pair{EyeDrawing{f >= 20 && f <= 24 ? 0.0 : 1.0}, EyeDrawing{1.0}};
  });
  EXPECT_GE(peak(aus.at("AU45_L"), 20, 25), 4.0);
  EXPECT_LT(peak(aus.at("AU45_R")), 0.5);
}

TEST(EyeAppearance, AU05OnlyWhereThePictureSeesTheLidsRaised) {
  // Frames 20-59 the eye quads read 20% taller. With the drawn eyes as at rest (a
  // real face's quads drifting with its skin): no AU05. With the upper lids drawn
  // raised as well: AU05.
  auto taller = [](int f) { return f >= 20 && f < 60 ? 0.2 : 0.0; };
  const auto drift = estimate(80, [](int) { return std::pair{EyeDrawing{}, EyeDrawing{}}; }, taller);
  EXPECT_LT(peak(drift.at("AU05")), 0.5);
  const auto raised = estimate(
      80, [](int f) {
        const double opening = f >= 20 && f < 60 ? 1.3 : 1.0;
        return std::pair{EyeDrawing{opening}, EyeDrawing{opening}};
      },
      taller);
  EXPECT_GE(peak(raised.at("AU05"), 20, 60), 2.0);
  EXPECT_LT(peak(raised.at("AU45")), 0.5);  // wider is not closing
}

TEST(EyeAppearance, AU05NeedsBothEyesPicturesChanged) {
  // The quads 20% taller on both eyes, the picture of the left one only changed (its
  // lids drawn raised; a look aside, a glint): both eyes are widened or neither —
  // on cap13_edit2 one eye's picture alone moved in a third of AU05's false frames.
  auto taller = [](int f) { return f >= 20 && f < 60 ? 0.2 : 0.0; };
  const auto one = estimate(
      80, [](int f) { return std::pair{EyeDrawing{f >= 20 && f < 60 ? 1.3 : 1.0}, EyeDrawing{}}; }, taller);
  EXPECT_LT(peak(one.at("AU05")), 0.5);
}
