// Where a tracking run's frames go (track/track_run.h): each sink takes every
// frame as it is tracked and writes one kind of output — the CSVs, regions.json, a
// video, aus.png, animation.glb (track/sinks/) — so a program that links the tracker
// picks the outputs it wants, or adds its own.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "motion/action_units.h"
#include "motion/face_landmarks.h"
#include "motion/face_regions.h"
#include "motion/region_tracker.h"
#include "track/stage_times.h"

namespace facsimile::track {

// The input the sinks are made for, known once its first frame is read.
struct TrackStream {
  std::string input;  // the input's path, for titles and messages
  double fps = 25.0;
  cv::Size frameSize;  // the input's frames
  cv::Size faceSize;   // the 3D face's picture (TrackedFrame::face)
};

// One frame, as tracked: the pointers are null where the frame has no such thing.
struct TrackedFrame {
  int index = 0;                         // 1-based, as OpenFace numbers frames
  const cv::Mat* colour = nullptr;       // the input frame, 8-bit BGR
  const cv::Mat* face = nullptr;         // the 3D face driven by this frame (track/face_animator.h)
  const motion::FaceRegions* regions = nullptr;          // null: no tracked face
  const motion::RegionFits* velocities = nullptr;        // null also on a track's first frame (no motion yet)
  const motion::ActionUnitEstimator* actions = nullptr;  // null: no tracked face
  const motion::Landmarks* landmarks = nullptr;  // the face's 68 points (--init auto), input pixels
  // How well the face's planar model explains the flow: 1 at a perfect fit, 0 at
  // the residual at which the face counts as lost (and without a face); 1 on a
  // track's first frame, its regions just placed.
  double confidence = 0.0;
  // Which face the track is (aus.csv's face_id; track/face_identity.h).
  int faceId = 0;
  [[nodiscard]] bool success() const { return regions && actions; }
};

class TrackSink {
 public:
  virtual ~TrackSink() = default;
  // One frame, in order. `times` gets the wall time spent (its encode or write
  // stage). A write that fails throws InputError naming the file; the run then
  // finishes every sink and reports the frames before as complete, so a sink whose
  // write throws must keep its file at the frames before.
  virtual void write(const TrackedFrame& frame, StageTimes& times) = 0;
  // After the last frame (or a failure): closes and checks the sink's files,
  // InputError naming the first that failed. Called once, in the order the sinks
  // were given, each after the ones before it have finished.
  virtual void finish(StageTimes& times) = 0;
  // Before finish(), when the run stops part-way through the frame this sink was last
  // given (a later sink's write failed): takes that frame back out of its files if it
  // can, so that they end where the others do, and says whether it did. A sink that
  // cannot keeps it, and the run's message says so.
  virtual bool dropLastFrame() { return false; }
  // The files it writes, as paths.
  [[nodiscard]] virtual std::vector<std::string> files() const = 0;
  // What a user should know of them, a line each ("face.mp4 is MPEG-4 Part 2: ...").
  [[nodiscard]] virtual std::vector<std::string> notes() const { return {}; }
};

}  // namespace facsimile::track
