#include "track/track_run.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "gpu/context.h"
#include "io/frame_read_ahead.h"
#include "io/frame_source.h"
#include "io/folder_lock.h"
#include "motion/regions_json.h"
#include "track/face_animator.h"
#include "track/frame_tracker.h"
#include "track/track_outputs.h"

namespace facsimile::track {

namespace {

// The 3D face's picture: a square of the frame's height, at most this (an HD video's
// 1080-px face would cost more to render and encode than the tracking itself, and
// side_by_side.mp4 shows it at kMaxPanelHeight).
constexpr int kMaxFaceSize = 480;
constexpr int kStandInSkinSize = 256;

void checkSettings(const TrackSettings& c) {
  if (c.regions.empty() == c.init.empty()) throw InputError("track: give either --regions FILE or --init auto");
  if (!c.init.empty() && c.init != "auto") throw InputError("--init " + c.init + ": the only automatic mode is 'auto'");
  checkNeutralFrames(c.neutralFrames);
  if (c.maxFrames < 0 || c.maxFrames == 1) throw InputError("--frames: expected 2 or more (0: the whole input)");
}

// The face shown from the first frame: the user's, or the stand-in until the first
// tracked frame's fit (track/face_animator.h): the generic face with its skin at a
// quarter of loadFace's size — the full one takes over a second to make, for frames
// that a --regions run never shows.
fit::FaceAssets firstFace(const fit::FaceSource& source) {
  if (!source.generic()) return fit::loadFace(source);
  fit::FaceAssets assets;
  assets.mesh = face::genericFace();
  assets.basis = face::genericAuBasis();
  assets.texture = face::generateSkinTexture(assets.mesh, kStandInSkinSize);
  assets.description = "the generic face";
  return assets;
}

// The face quad's fit against the residual at which the face counts as lost
// (TrackedFrame::confidence).
double confidenceOf(const motion::FaceRegions* regions, const motion::RegionFits* velocities,
                    const motion::ActionUnitEstimator* actions) {
  if (!regions || !actions) return 0.0;
  if (!velocities) return 1.0;
  const motion::FitResult& face = (*velocities)[motion::RegionId::Face];
  return std::clamp(1.0 - face.rmse / lostResidual(face), 0.0, 1.0);
}

// Files by their names alone, for messages that have named their folder: "aus.csv,
// params.csv".
std::string fileNames(const std::vector<std::string>& paths) {
  std::string names;
  for (const std::string& path : paths)
    names += (names.empty() ? "" : ", ") + std::filesystem::path(path).filename().string();
  return names;
}

// `outputs` names where the sinks write, for the message of a run that stops.
TrackSummary runTrack(const TrackSettings& c, const SinkFactory& makeSinks, TrackObserver* observer,
                      const std::string& outputs) {
  checkSettings(c);
  const bool automatic = c.regions.empty();
  const flow::FlowParams& params = c.flow;
  // Before any frame: a photo or face that cannot be read or fitted.
  fit::FaceAssets faceAssets = firstFace(c.face);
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
  trackerSettings.device = c.device;
  FrameTracker tracker(trackerSettings, width, height, &times);
  // The 3D face's own device: the flow's (if any) is FlowRunner's to keep. Made
  // before the animator, so it outlives the animator's renderer.
  gpu::ContextOptions contextOptions;
  contextOptions.device = c.device;
  const auto renderContext = std::make_unique<gpu::Context>(contextOptions);
  const int faceSize = std::max(std::min(height, kMaxFaceSize) & ~1, 2);  // even: what video encoders want
  FaceAnimator animator(*renderContext, std::move(faceAssets), !c.face.generic(), faceSize, width);
  TrackStream stream;
  stream.input = c.input;
  stream.fps = fps;
  stream.frameSize = colour.size();
  stream.faceSize = {faceSize, faceSize};
  const std::vector<std::unique_ptr<TrackSink>> sinks = makeSinks(stream, animator);
  // Every sink finished, each tried whatever the others did (a video that failed to
  // close leaves the rest to be written): the files that could not be finished, each
  // with why ("side_by_side.mp4 ('...': could not be closed (No space left on
  // device))"), empty when all were.
  auto finishSinks = [&] {
    std::string unfinished;
    for (const auto& sink : sinks) {
      try {
        sink->finish(times);
      } catch (const std::exception& e) {
        // The file the message names, by its name alone ("side_by_side.mp4 (could
        // not be written (...))"), or the sink's files.
        std::string entry = fileNames(sink->files()) + " (" + e.what() + ")";
        for (const std::string& file : sink->files())
          if (const std::string rest = withoutSubject(e.what(), file); rest != e.what())
            entry = fileNames({file}) + " (" + rest + ")";
        unfinished += (unfinished.empty() ? "" : ", ") + entry;
      }
    }
    return unfinished;
  };
  // A write that fails part-way through a frame leaves that frame in the sinks
  // before the one that failed: how many took it.
  size_t sinksWithLastFrame = 0;
  // One frame into every sink: the 3D face first (fitted on the first tracked frame
  // unless the user gave one; a track's first frame is its head pose's reference).
  auto emit = [&](int frame, const cv::Mat& image, const motion::FaceRegions* regions,
                  const motion::RegionFits* velocities, const motion::ActionUnitEstimator* actions,
                  const motion::Landmarks* landmarks) {
    const bool success = regions && actions;
    if (success && animator.waitingForFit()) {
      StageClock clock(times.faceFit);
      animator.fitToFrame(image, *regions, frame, landmarks);
    }
    if (success && !velocities) animator.startTrack((*regions)[motion::RegionId::Face]);
    const cv::Mat& face = animator.frame(success ? &actions->intensities() : nullptr,
                                         success ? &(*regions)[motion::RegionId::Face] : nullptr);
    TrackedFrame tracked;
    tracked.index = frame;
    tracked.colour = &image;
    tracked.face = &face;
    if (success) {
      tracked.regions = regions;
      tracked.velocities = velocities;
      tracked.actions = actions;
      tracked.landmarks = landmarks;
    }
    tracked.confidence = confidenceOf(regions, velocities, actions);
    tracked.faceId = std::max(0, tracker.faceId());
    sinksWithLastFrame = 0;
    try {
      for (const auto& sink : sinks) {
        sink->write(tracked, times);
        ++sinksWithLastFrame;
      }
    } catch (...) {
      animator.dropLastKeyframe();  // the other files end at the frame before
      throw;
    }
  };
  if (observer) {
    int total = source.frameCount();
    if (c.maxFrames > 0) total = total > 0 ? std::min(total, c.maxFrames) : c.maxFrames;
    observer->started(total);
  }
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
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
        if (more && observer)
          if (const std::string reason = observer->stopRequested(); !reason.empty())
            throw Error("interrupted by " + reason);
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
      if (observer && tracker.detection()) observer->detected(frame, *tracker.detection());
      try {
        if (more) tracker.begin(*nextColourSlot, *nextGray);
      } catch (...) {
        nextFailure = std::current_exception();
        more = false;
      }
      emit(frame, *thisColour, tracker.regions(), tracker.velocities(), tracker.actions(), tracker.landmarks());
      if (tracker.tracked()) ++withFace;
      if (observer) observer->written(frame, elapsed());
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
    if (observer) observer->ended(frame - 1, elapsed());
    // What each file holds: the frames before this one, and this one too in the
    // sinks before a write that failed within it, unless they can take it back.
    std::vector<std::string> keptLast;
    if (sinksWithLastFrame < sinks.size())
      for (size_t i = 0; i < sinksWithLastFrame; ++i)
        if (!sinks[i]->dropLastFrame())
          for (std::string& file : sinks[i]->files()) keptLast.push_back(std::move(file));
    const std::string extra =
        keptLast.empty() ? "" : " (" + fileNames(keptLast) + " frame " + std::to_string(frame) + " too)";
    const std::string unfinished = finishSinks();
    const std::string held = frame == 1 ? " hold no frame" : " hold frames 1-" + std::to_string(frame - 1);
    throw InputError("track stopped at frame " + std::to_string(frame) + " of '" + c.input + "' (" + e.what() +
                     "); " + outputs + held + extra +
                     (unfinished.empty() ? "" : ", except " + unfinished));
  }
  if (const std::string unfinished = finishSinks(); !unfinished.empty())
    throw InputError("track read all " + std::to_string(frame) + " frames of '" + c.input + "'; " + outputs +
                     " hold every frame, except " + unfinished);
  const double seconds = elapsed();
  if (observer) observer->ended(frame, seconds);
  TrackSummary summary;
  summary.frames = frame;
  summary.withFace = withFace;
  summary.tracks = tracker.tracks();
  summary.reanchors = tracker.reanchors();
  summary.reframes = tracker.reframes();
  summary.withdrawn = tracker.withdrawn();
  summary.seconds = seconds;
  for (const auto& sink : sinks)
    for (std::string& file : sink->files()) summary.files.push_back(std::move(file));
  for (const auto& sink : sinks)
    for (std::string& note : sink->notes()) summary.notes.push_back(std::move(note));
  summary.faceDescription = animator.description();
  summary.stages = times;
  summary.stages.deform = animator.deformMs();
  summary.stages.render = animator.renderMs();
  return summary;
}

}  // namespace

TrackSummary trackVideo(const TrackSettings& settings, const SinkFactory& sinks, TrackObserver* observer) {
  return runTrack(settings, sinks, observer, "its outputs");
}

TrackSummary trackToFolder(const TrackSettings& settings, const std::string& folder, TrackObserver* observer) {
  checkSettings(settings);
  const io::FolderLock lock(folder);  // before any work; one run at a time into it
  return runTrack(
      settings,
      [&](const TrackStream& stream, const FaceAnimator& animator) { return folderSinks(folder, stream, animator); },
      observer, "the files in '" + folder + "'");
}

}  // namespace facsimile::track
