// aus.csv's face_id (track/face_identity.h): a face found again where it was lost,
// soon and with no cut between, keeps its id; any other track is a new face.
#include "track/face_identity.h"

#include <gtest/gtest.h>

#include <vector>

namespace facsimile::track {
namespace {

// A face quad of width `w` whose top-left corner is at (x, y).
std::vector<motion::Point> quad(double x, double y, double w = 100.0) {
  return {{x, y}, {x + w, y}, {x + w, y + 1.2 * w}, {x, y + 1.2 * w}};
}

TEST(FaceIdentities, TheFirstTrackIsFaceZero) {
  FaceIdentities ids(30.0);
  EXPECT_EQ(ids.current(), -1);
  EXPECT_EQ(ids.startTrack(quad(50, 40), 2, false), 0);
  EXPECT_EQ(ids.current(), 0);
}

TEST(FaceIdentities, FoundAgainSoonWhereItWasLostKeepsItsId) {
  FaceIdentities ids(30.0);
  ids.startTrack(quad(50, 40), 1, false);
  for (int f = 2; f <= 20; ++f) ids.follow(quad(50 + f, 40), f);
  // Lost after frame 20, found again 25 frames (under a second) later, moved a little.
  EXPECT_EQ(ids.startTrack(quad(85, 50, 110), 45, false), 0);
}

TEST(FaceIdentities, ACutMakesANewFace) {
  FaceIdentities ids(30.0);
  ids.startTrack(quad(50, 40), 1, false);
  ids.follow(quad(50, 40), 10);
  EXPECT_EQ(ids.startTrack(quad(50, 40), 11, true), 1);
}

TEST(FaceIdentities, ALongLossMakesANewFace) {
  FaceIdentities ids(30.0);
  ids.startTrack(quad(50, 40), 1, false);
  ids.follow(quad(50, 40), 10);
  EXPECT_EQ(ids.startTrack(quad(50, 40), 10 + 31, false), 1);
  // and the one after it is the next.
  ids.follow(quad(50, 40), 50);
  EXPECT_EQ(ids.startTrack(quad(50, 40), 50 + 100, false), 2);
}

TEST(FaceIdentities, AFaceElsewhereOrOfAnotherSizeIsANewFace) {
  FaceIdentities ids(30.0);
  ids.startTrack(quad(50, 40), 1, false);
  EXPECT_EQ(ids.startTrack(quad(300, 40), 3, false), 1) << "three face widths aside";
  EXPECT_EQ(ids.startTrack(quad(300, 40, 40), 5, false), 2) << "less than half as wide";
  EXPECT_EQ(ids.startTrack(quad(300, 40, 42), 7, false), 2) << "the same again";
}

TEST(FaceIdentities, SamePlaceNeedsFourCorners) {
  EXPECT_FALSE(samePlace({}, quad(0, 0)));
  EXPECT_TRUE(samePlace(quad(0, 0), quad(10, 10)));
}

}  // namespace
}  // namespace facsimile::track
