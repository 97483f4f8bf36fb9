// The run of `facsimile track`, callable in-process: frames read from the input,
// each tracked by app/frame_tracker.h's loop (the six regions of paper §4.3-4.4,
// their motion, Table 2's actions and the AUs of §4.5), and written frame by frame
// into the output folder (app/track_outputs.h). `track` parses its
// command line into TrackSettings and calls it; `demo` calls it on each synthetic
// sequence.
//
// Beside them it drives the 3D face (app/face_animator.h): face.mp4,
// side_by_side.mp4 and, at the end, animation.glb and aus.png.
//
// Frames with a tracked face get success 1; a scene cut or a lost face starts a new
// search (--init auto) or, with given regions, re-anchors where they are. A failure
// part-way throws InputError and leaves the files complete up to the frame before
// (the videos closed and playable, the CSVs cut back to whole frames, aus.png and
// animation.glb over those frames).
#pragma once

#include <algorithm>
#include <string>

#include "app/face_source.h"
#include "app/flow_options.h"
#include "app/stage_clock.h"
#include "flow/params.h"

namespace facsimile::app {

struct TrackSettings {
  std::string input, output;
  std::string regions;  // regions.json of the first frame, or
  std::string init;     // "auto": the cascades find them
  flow::FlowParams flow;
  Backend backend = Backend::Gpu;
  int neutralFrames = 10;  // Table 2's thresholds and the AU baselines come from these
  int maxFrames = 0;       // 0: all
  double fps = 0.0;        // 0: the input's own (25 for image folders)
  // The 3D face: the user's (--face / --photo [--points]), or with none of them the
  // generic face fitted to the first tracked frame.
  FaceSourceOptions face;
  bool progress = false;   // a progress bar (or lines) on stderr while it works
  // The flows' device, for commands that track several inputs (FlowRunner): its
  // compiled kernels serve them all. Null: the track makes its own.
  gpu::Context* flowContext = nullptr;
};

struct TrackSummary {
  int frames = 0;    // frames read and written
  int withFace = 0;  // of them, with a tracked face
  int tracks = 0;    // stretches of tracking (a cut or a lost face ends one)
  int reanchors = 0; // times the tracker's anchor went stale and moved to a later frame
  int withdrawn = 0; // next frames' flows started ahead and then withdrawn (FrameTracker::withdrawn)
  double seconds = 0.0;
  std::string videoPath;  // the overlay video written
  std::string facePath, sideBySidePath, glbPath;  // the 3D face's videos and animation
  std::string faceDescription;  // where the 3D face came from, one line
  StageTimes stages;            // from the first frame read to the last file closed
  [[nodiscard]] double fps() const { return frames / std::max(seconds, 1e-9); }
};

// Refuses bad settings (InputError, one line) before any file is written.
TrackSummary trackSequence(const TrackSettings& settings);

}  // namespace facsimile::app
