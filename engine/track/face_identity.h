// Which face a track is: aus.csv's face_id (OpenFace's column), so that a user can
// tell the tracks of different people apart — a film's scenes, a second person
// sitting down after the first has left.
//
// A track's id is decided on its first frame, where its row is written: the face
// found again within kShortLossSeconds of where its last track lost it, with no
// scene cut between, is that face (a blink of the detector, a hand in front of it);
// any other track is a new face, one id more than the last. A person who comes back
// after a longer absence or across a cut gets a new id, as OpenFace's own face_id
// is its tracker's, not a person's: the local binary patterns of the face quad
// (OpenCV's LBPH), tried for telling the same person again, put one face 10 frames
// apart within its own track 38-119 apart (Megamind), different people 133-151.
#pragma once

#include <vector>

#include "motion/face_regions.h"

namespace facsimile::track {

// Found again within this long of where it was lost, the same face.
inline constexpr double kShortLossSeconds = 1.0;

class FaceIdentities {
 public:
  explicit FaceIdentities(double fps) : fps_(fps) {}
  // A track starts on frame `frame` (1-based) on the face quad `face` (TL, TR, BR,
  // BL, input pixels); `cutSince`: a scene cut since the last tracked frame.
  // Returns the track's id.
  int startTrack(const std::vector<motion::Point>& face, int frame, bool cutSince);
  // A tracked frame of the current track: where its face was last seen.
  void follow(const std::vector<motion::Point>& face, int frame);
  // The current (or last) track's id; -1 before any.
  [[nodiscard]] int current() const { return current_; }

 private:
  double fps_;
  int current_ = -1, next_ = 0, lastFrame_ = -1;
  std::vector<motion::Point> lastFace_;
};

// Whether face quad `now` is where `before` was: its width within 0.67-1.5 times,
// its centre within half a width.
bool samePlace(const std::vector<motion::Point>& before, const std::vector<motion::Point>& now);

}  // namespace facsimile::track
