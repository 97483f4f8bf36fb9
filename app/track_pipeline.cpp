#include "app/track_pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/au_plot.h"
#include "app/face_animator.h"
#include "app/progress.h"
#include "app/stage_clock.h"
#include "app/synth_folder.h"
#include "app/track_outputs.h"
#include "core/error.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "flow/metrics.h"
#include "io/frame_source.h"
#include "motion/action_units.h"
#include "motion/face_detector.h"
#include "motion/region_tracker.h"
#include "motion/regions_json.h"

namespace facsimile::app {

namespace {

// A cut: consecutive frames whose mean absolute grey difference exceeds this (a
// head turning fast changes a 440×330 frame by ~10).
constexpr double kCutDifference = 30.0;

// The 3D face's picture: a square of the frame's height, at most this (a 4K video's
// 2160-px face would cost more to render and encode than the tracking itself).
constexpr int kMaxFaceSize = 720;
constexpr int kStandInSkinSize = 256;

// One stretch of frames with a tracked face, from the frame its regions belong to.
struct Track {
  ImageF first;  // the anchor frame
  motion::RegionTracker tracker;
  motion::ActionUnitEstimator actions;
  bool anchoredOnPrevious = false;  // re-anchored on the frame before this one
};

}  // namespace

TrackSummary trackSequence(const TrackSettings& c) {
  if (c.regions.empty() == c.init.empty()) throw InputError("track: give either --regions FILE or --init auto");
  if (!c.init.empty() && c.init != "auto") throw InputError("--init " + c.init + ": the only automatic mode is 'auto'");
  if (c.neutralFrames < 1 || c.neutralFrames > 1000) throw InputError("--neutral-frames: expected 1..1000");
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
  cv::Mat colour, nextColour;
  ImageF current, next;
  {
    StageClock clock(times.decode);
    if (!source.read(colour, current)) throw InputError("input '" + c.input + "': no frames");
    if (!source.read(nextColour, next)) throw InputError("input '" + c.input + "': one frame only; tracking needs two or more");
  }
  try {
    flow::checkFramePair(current, next, params);
  } catch (const InputError& e) {
    throw InputError("input '" + c.input + "': " + e.what());
  }
  const int width = current.width, height = current.height;
  std::optional<motion::FaceRegions> given;
  if (!automatic) given = motion::readRegionsFile(c.regions, width, height);
  std::optional<motion::FaceDetector> detector;
  if (automatic) detector.emplace();

  FlowRunner flow(c.backend, params);
  const double fps = c.fps > 0.0 ? c.fps : source.fps();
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
    std::optional<InputError> first;
    auto attempt = [&](auto&& step) {
      try {
        step();
      } catch (const InputError& e) {
        if (!first) first = e;
      } catch (const std::exception& e) {
        if (!first) first = InputError(e.what());
      }
    };
    attempt([&] { outputs.finish(); });
    StageClock clock(times.write);
    attempt(plotAus);
    attempt([&] { animator.writeGlb(glbPath, fps, "track of " + std::filesystem::path(c.input).filename().string()); });
    if (first) throw *first;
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
    outputs.write(frame, image, regions, velocities, actions, face);
  };
  motion::ActionUnitOptions auOptions;
  auOptions.neutralFrames = c.neutralFrames;
  auOptions.fps = fps;

  std::unique_ptr<Track> track;
  auto startTrack = [&](const motion::FaceRegions& regions, const ImageF& frame) {
    track = std::make_unique<Track>(Track{frame, motion::RegionTracker(regions, width, height),
                                          motion::ActionUnitEstimator(regions, auOptions)});
  };
  // Looks for a face in this frame (automatic mode); starts a track on it.
  int tracks = 0;
  auto search = [&](int frame, const cv::Mat& image, const ImageF& gray) {
    motion::Detection detection;
    if (!detector->detect(image, detection)) return false;
    try {
      motion::validateRegions(detection.regions, width, height, "--init auto");
    } catch (const InputError&) {
      return false;  // a face too small or cut by the border: keep looking
    }
    startTrack(detection.regions, gray);
    ++tracks;
    if (progress) progress->clear();
    std::printf("frame %d: face %dx%d at (%d, %d), eyes %s, mouth %s\n", frame, detection.face.width,
                detection.face.height, detection.face.x, detection.face.y,
                detection.eyesFound ? "detected" : "placed by proportion",
                detection.mouthFound ? "detected" : "placed by proportion");
    return true;
  };

  const auto start = std::chrono::steady_clock::now();
  int frame = 1, withFace = 0, reanchors = 0;
  flow::FlowField step, fromFirst;
  ImageF previous;
  bool haveNext = true;  // `next` holds frame 2, read ahead to refuse a 1-frame input early
  try {
    // `current` is frame `frame`. The frame after it is read only once this one is
    // written, so an error reading frame k leaves the files complete up to k-1.
    for (;;) {
      bool tracked = false;
      if (track) {
        bool cut = false;
        {
          StageClock clock(times.fit);
          cut = flow::compareImages(previous, current).meanAbs > kCutDifference;
        }
        if (!cut) {
          {
            StageClock clock(times.flow);
            flow.compute(previous, current, step);
            if (track->anchoredOnPrevious) fromFirst = step;  // the same pair
            else flow.compute(track->first, current, fromFirst);
          }
          track->anchoredOnPrevious = false;
          {
            StageClock clock(times.fit);
            track->tracker.step(step.flow, &step.covariance, fromFirst.flow, &fromFirst.covariance);
            track->tracker.checkAnchor(track->first, current, fromFirst.flow);
            if (track->tracker.anchorStale()) {
              track->tracker.reanchor();
              ++reanchors;
              track->first = current;
              track->anchoredOnPrevious = true;
            }
          }
          {
            StageClock clock(times.au);
            track->actions.addFrame(track->tracker.velocities(), track->tracker.regions());
          }
          const motion::FitResult& face = track->tracker.velocities()[motion::RegionId::Face];
          tracked = face.ok && face.rmse <= lostResidual(face);
        }
        if (tracked) {
          emit(frame, colour, &track->tracker.regions(), &track->tracker.velocities(), &track->actions);
        } else if (automatic) {
          track.reset();  // a cut or a lost face: look for one again, in this frame already
        } else {
          // Given regions have nothing to find them again with: this frame is not
          // tracked, and tracking goes on from where they are, anchored here.
          emit(frame, colour, nullptr, nullptr, nullptr);
          track->tracker.reanchor();
          track->first = current;
          track->anchoredOnPrevious = true;
        }
      }
      if (!track) {
        {
          StageClock clock(times.fit);
          if (automatic) search(frame, colour, current);
          else startTrack(*given, current), ++tracks;
        }
        tracked = track != nullptr;
        emit(frame, colour, track ? &track->tracker.regions() : nullptr, nullptr, track ? &track->actions : nullptr);
      }
      if (tracked) ++withFace;
      if (progress)
        progress->update(frame, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      if (frame == c.maxFrames) break;
      std::swap(previous, current);
      ++frame;
      if (haveNext) {
        std::swap(current, next);
        std::swap(colour, nextColour);
        haveNext = false;
      } else {
        StageClock clock(times.decode);
        if (!source.read(colour, current)) {
          --frame;
          break;
        }
      }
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
  summary.tracks = tracks;
  summary.reanchors = reanchors;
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
