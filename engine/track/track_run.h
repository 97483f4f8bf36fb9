// A tracking run, callable in-process: frames read from the input, each tracked by
// track/frame_tracker.h's loop (the six regions of paper §4.3-4.4, their motion,
// Table 2's actions and the AUs of §4.5), the 3D face driven by what was read
// (track/face_animator.h), and every frame handed to the run's sinks
// (track/track_sink.h) — for `facsimile track`, the files of track/track_outputs.h.
// `track`, `demo` and `bench track` are callers of trackToFolder; another program
// gives its own sinks to trackVideo.
//
// Frames with a tracked face get success 1; a scene cut or a lost face starts a new
// search (automatic regions) or, with given regions, re-anchors where they are. A
// failure part-way throws InputError and leaves the sinks complete up to the frame
// before (the videos closed and playable, the CSVs cut back to whole frames, aus.png
// and animation.glb over those frames).
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fit/face_source.h"
#include "flow/flow_runner.h"
#include "flow/params.h"
#include "motion/face_detector.h"
#include "track/stage_times.h"
#include "track/track_sink.h"

namespace facsimile::gpu {
class Context;
}

namespace facsimile::track {

class FaceAnimator;

struct TrackSettings {
  std::string input;    // a video file, a printf-style image pattern or a folder of images
  std::string regions;  // regions.json of the first frame, or
  std::string init;     // "auto": the cascades find them
  flow::FlowParams flow;
  flow::Backend backend = flow::Backend::Gpu;
  int neutralFrames = 10;  // Table 2's thresholds and the AU baselines come from these
  int maxFrames = 0;       // 0: all
  double fps = 0.0;        // 0: the input's own (25 for image folders)
  // The 3D face: the user's, or with neither a face nor a photo the generic face
  // fitted to the first tracked frame.
  fit::FaceSource face;
  // The flows' device, for programs that track several inputs (flow::FlowRunner):
  // its compiled kernels serve them all. Null: the run makes its own, on `device`
  // (gpu::ContextOptions::device; empty: the default choice), as it does for the 3D face.
  gpu::Context* flowContext = nullptr;
  std::string device;
};

// What the run tells its caller as it goes (a progress bar, a log): every call on
// the run's thread, between frames.
class TrackObserver {
 public:
  virtual ~TrackObserver() = default;
  // Before the first frame is tracked: the frames the run expects (the input's
  // count, at most TrackSettings::maxFrames), <= 0 when the input does not say.
  virtual void started(int /*frames*/) {}
  // The cascades found a face on `frame` (automatic regions), before it is written.
  virtual void detected(int /*frame*/, const motion::Detection& /*found*/) {}
  // `frame` is written to every sink, `seconds` after the first frame was read.
  virtual void written(int /*frame*/, double /*seconds*/) {}
  // The run ends with `frames` written, on success or failure.
  virtual void ended(int /*frames*/, double /*seconds*/) {}
  // Asked before each next frame is read: a reason ("SIGINT") stops the run there as
  // an input that failed would, every file finished with the frames written so far
  // and the run's error naming the reason; empty goes on.
  [[nodiscard]] virtual std::string stopRequested() const { return {}; }
};

struct TrackSummary {
  int frames = 0;    // frames read and written
  int withFace = 0;  // of them, with a tracked face
  int tracks = 0;    // stretches of tracking (a cut or a lost face ends one)
  int reanchors = 0; // times the tracker's anchor went stale and moved to a later frame
  int reframes = 0;  // times the face's frame was placed again within a track (FrameTracker::reframes)
  int withdrawn = 0; // next frames' flows started ahead and then withdrawn (FrameTracker::withdrawn)
  double seconds = 0.0;
  std::vector<std::string> files;  // every sink's files, in the sinks' order
  std::vector<std::string> notes;  // what the sinks say of their files, a line each
  std::string faceDescription;     // where the 3D face came from, one line
  StageTimes stages;               // from the first frame read to the last file closed
  [[nodiscard]] double fps() const { return frames / std::max(seconds, 1e-9); }
};

// The sinks of a run, made once the input's first frame is read; `animator` drives
// the 3D face and outlives them.
using SinkFactory =
    std::function<std::vector<std::unique_ptr<TrackSink>>(const TrackStream& stream, const FaceAnimator& animator)>;

// Refuses bad settings (InputError, one line) before any sink is made.
TrackSummary trackVideo(const TrackSettings& settings, const SinkFactory& sinks, TrackObserver* observer = nullptr);

// trackVideo into `folder` (checked before any work): track/track_outputs.h's files.
TrackSummary trackToFolder(const TrackSettings& settings, const std::string& folder,
                           TrackObserver* observer = nullptr);

}  // namespace facsimile::track
