#include "app/track_pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/au_plot.h"
#include "app/face_animator.h"
#include "app/first_failure.h"
#include "app/frame_tracker.h"
#include "app/progress.h"
#include "app/stage_clock.h"
#include "app/synth_folder.h"
#include "app/track_outputs.h"
#include "core/error.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "io/frame_read_ahead.h"
#include "io/frame_source.h"
#include "motion/action_units.h"
#include "motion/regions_json.h"

namespace facsimile::app {

namespace {

// The 3D face's picture: a square of the frame's height, at most this (a 4K video's
// 2160-px face would cost more to render and encode than the tracking itself).
constexpr int kMaxFaceSize = 720;
constexpr int kStandInSkinSize = 256;

}  // namespace

TrackSummary trackSequence(const TrackSettings& c) {
  if (c.regions.empty() == c.init.empty()) throw InputError("track: give either --regions FILE or --init auto");
  if (!c.init.empty() && c.init != "auto") throw InputError("--init " + c.init + ": the only automatic mode is 'auto'");
  checkNeutralFrames(c.neutralFrames);
  if (c.maxFrames < 0 || c.maxFrames == 1) throw InputError("--frames: expected 2 or more (0: the whole input)");
  // Before any work: an output folder that cannot be written, a photo or face that
  // cannot be read or fitted.
  checkOutputFolder(c.output);
  const bool automatic = c.regions.empty();
  const flow::FlowParams& params = c.flow;
  const bool personalFace = !c.face.face.empty() || !c.face.photo.empty();
  FaceAssets faceAssets;
  if (personalFace) {
    faceAssets = loadFace(c.face);
  } else {
    // The stand-in until the first tracked frame's fit (app/face_animator.h): the
    // generic face with its skin at a quarter of loadFace's size — the full one
    // takes over a second to make, for frames that a --regions run never shows.
    faceAssets.mesh = face::genericFace();
    faceAssets.basis = face::genericAuBasis();
    faceAssets.texture = face::generateSkinTexture(faceAssets.mesh, kStandInSkinSize);
    faceAssets.description = "the generic face";
  }
  StageTimes times;

  io::FrameSource source(c.input);
  io::FrameReadAhead reader(source);  // decodes the next frame while this one is worked on
  cv::Mat colour, nextColour;
  ImageF current, next;
  {
    StageClock clock(times.decode);
    if (!reader.read(colour, current)) throw InputError("input '" + c.input + "': no frames");
    if (!reader.read(nextColour, next)) throw InputError("input '" + c.input + "': one frame only; tracking needs two or more");
  }
  try {
    flow::checkFramePair(current, next, params);
  } catch (const InputError& e) {
    throw InputError("input '" + c.input + "': " + e.what());
  }
  const int width = current.width, height = current.height;
  const double fps = c.fps > 0.0 ? c.fps : source.fps();
  FrameTrackerSettings trackerSettings;
  if (!automatic) trackerSettings.regions = motion::readRegionsFile(c.regions, width, height);
  trackerSettings.flow = params;
  trackerSettings.backend = c.backend;
  trackerSettings.neutralFrames = c.neutralFrames;
  trackerSettings.fps = fps;
  trackerSettings.flowContext = c.flowContext;
  FrameTracker tracker(trackerSettings, width, height, &times);
  // The 3D face's own device: the flow's (if any) is FlowRunner's to keep. Made
  // before the animator, so it outlives the animator's renderer.
  const std::unique_ptr<gpu::Context> renderContext = makeContext();
  const int faceSize = std::min(height, kMaxFaceSize) & ~1;  // even: what video encoders want
  FaceAnimator animator(*renderContext, std::move(faceAssets), personalFace, std::max(faceSize, 2), width);
  TrackOutputs outputs(c.output, fps, colour.size(), {std::max(faceSize, 2), std::max(faceSize, 2)});
  const std::filesystem::path folder(c.output);
  const std::string glbPath = (folder / "animation.glb").string();
  // aus.png from aus.csv as written: the plot shows exactly what the file holds.
  auto plotAus = [&] {
    writeAuPlot((folder / "aus.png").string(), readAusCsv((folder / "aus.csv").string()), fps,
                "AU intensities of " + c.input);
  };
  // Every file finished, each step tried whatever the others did (a video that
  // failed leaves the rest to be written); the first failure is thrown after them.
  auto finishFiles = [&] {
    FirstFailure failures;
    failures.attempt([&] { outputs.finish(); });
    StageClock clock(times.write);
    failures.attempt(plotAus);
    failures.attempt(
        [&] { animator.writeGlb(glbPath, fps, "track of " + std::filesystem::path(c.input).filename().string()); });
    failures.rethrow();
  };
  std::optional<Progress> progress;
  if (c.progress) {
    int total = source.frameCount();
    if (c.maxFrames > 0) total = total > 0 ? std::min(total, c.maxFrames) : c.maxFrames;
    progress.emplace(stderr, Progress::stderrIsTerminal(), total, "track");
  }
  // One frame into every file: the 3D face first (fitted on the first tracked frame
  // unless the user gave one; a track's first frame is its head pose's reference).
  auto emit = [&](int frame, const cv::Mat& image, const motion::FaceRegions* regions,
                  const motion::RegionFits* velocities, const motion::ActionUnitEstimator* actions) {
    const bool success = regions && actions;
    if (success && animator.waitingForFit()) {
      StageClock clock(times.faceFit);
      animator.fitToFrame(image, *regions, frame);
    }
    if (success && !velocities) animator.startTrack((*regions)[motion::RegionId::Face]);
    const cv::Mat& face = animator.frame(success ? &actions->intensities() : nullptr,
                                         success ? &(*regions)[motion::RegionId::Face] : nullptr);
    try {
      outputs.write(frame, image, regions, velocities, actions, face);
    } catch (...) {
      animator.dropLastKeyframe();  // the other files end at the frame before
      throw;
    }
  };
  const auto start = std::chrono::steady_clock::now();
  int frame = 1, withFace = 0;
  bool haveNext = true;  // `next` holds frame 2, read ahead to refuse a 1-frame input early
  try {
    // *thisGray is frame `frame`. The next frame is read before this one is
    // finished, so that on a GPU its flows start while this one's regions are fitted
    // (FrameTracker::finish(upcoming)); on any device they run while this one's files
    // are written. An error reading frame k, or one in its size, is thrown only once
    // frame k-1 is written, so the files are complete up to k-1. The tracker holds on
    // to the frame begun until finish(), so the two frames' images stay where they
    // are and trade roles.
    cv::Mat *thisColour = &colour, *nextColourSlot = &nextColour;
    ImageF *thisGray = &current, *nextGray = &next;
    tracker.begin(*thisColour, *thisGray);
    for (;;) {
      bool more = frame != c.maxFrames;
      std::exception_ptr nextFailure;
      try {
        if (more && !haveNext) {
          StageClock clock(times.decode);
          more = reader.read(*nextColourSlot, *nextGray);
        }
      } catch (...) {
        nextFailure = std::current_exception();
        more = false;
      }
      haveNext = false;
      tracker.finish(more ? nextGray : nullptr);
      if (const auto& found = tracker.detection()) {
        if (progress) progress->clear();
        std::printf("frame %d: face %dx%d at (%d, %d), eyes %s, mouth %s\n", frame, found->face.width,
                    found->face.height, found->face.x, found->face.y,
                    found->eyesFound ? "detected" : "placed by proportion",
                    found->mouthFound ? "detected" : "placed by proportion");
      }
      try {
        if (more) tracker.begin(*nextColourSlot, *nextGray);
      } catch (...) {
        nextFailure = std::current_exception();
        more = false;
      }
      emit(frame, *thisColour, tracker.regions(), tracker.velocities(), tracker.actions());
      if (tracker.tracked()) ++withFace;
      if (progress)
        progress->update(frame, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      if (nextFailure) {
        ++frame;
        std::rethrow_exception(nextFailure);
      }
      if (!more) break;
      ++frame;
      std::swap(thisColour, nextColourSlot);
      std::swap(thisGray, nextGray);
    }
  } catch (const std::exception& e) {
    if (progress)
      progress->finish(frame - 1, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    try {
      finishFiles();  // the frames before the failure, in every file
    } catch (const std::exception&) {
      // The failure that stopped the run is the one to report.
    }
    throw InputError("track stopped at frame " + std::to_string(frame) + " of '" + c.input + "' (" + e.what() +
                     "); the files in '" + c.output + "' hold frames 1-" + std::to_string(frame - 1));
  }
  finishFiles();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) progress->finish(frame, seconds);
  TrackSummary summary;
  summary.frames = frame;
  summary.withFace = withFace;
  summary.tracks = tracker.tracks();
  summary.reanchors = tracker.reanchors();
  summary.withdrawn = tracker.withdrawn();
  summary.seconds = seconds;
  summary.videoPath = outputs.videoPath();
  summary.facePath = outputs.facePath();
  summary.sideBySidePath = outputs.sideBySidePath();
  summary.glbPath = glbPath;
  summary.faceDescription = animator.description();
  summary.stages = times;
  summary.stages.deform = animator.deformMs();
  summary.stages.render = animator.renderMs();
  summary.stages.encode = outputs.encodeMs();
  summary.stages.write += outputs.writeMs();
  return summary;
}

}  // namespace facsimile::app
