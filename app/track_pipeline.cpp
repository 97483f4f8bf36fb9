#include "app/track_pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/au_plot.h"
#include "app/track_outputs.h"
#include "core/error.h"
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
  const bool automatic = c.regions.empty();
  const flow::FlowParams& params = c.flow;

  io::FrameSource source(c.input);
  cv::Mat colour, nextColour;
  ImageF current, next;
  if (!source.read(colour, current)) throw InputError("input '" + c.input + "': no frames");
  if (!source.read(nextColour, next)) throw InputError("input '" + c.input + "': one frame only; tracking needs two or more");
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
  TrackOutputs outputs(c.output, fps, colour.size());
  // aus.png from aus.csv as written: the plot shows exactly what the file holds.
  auto plotAus = [&] {
    const std::filesystem::path folder(c.output);
    writeAuPlot((folder / "aus.png").string(), readAusCsv((folder / "aus.csv").string()), fps,
                "AU intensities of " + c.input);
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
        const bool cut = flow::compareImages(previous, current).meanAbs > kCutDifference;
        if (!cut) {
          flow.compute(previous, current, step);
          if (track->anchoredOnPrevious) fromFirst = step;  // the same pair
          else flow.compute(track->first, current, fromFirst);
          track->anchoredOnPrevious = false;
          track->tracker.step(step.flow, &step.covariance, fromFirst.flow, &fromFirst.covariance);
          track->tracker.checkAnchor(track->first, current, fromFirst.flow);
          if (track->tracker.anchorStale()) {
            track->tracker.reanchor();
            ++reanchors;
            track->first = current;
            track->anchoredOnPrevious = true;
          }
          track->actions.addFrame(track->tracker.velocities(), track->tracker.regions());
          const motion::FitResult& face = track->tracker.velocities()[motion::RegionId::Face];
          tracked = face.ok && face.rmse <= lostResidual(face);
        }
        if (tracked) {
          outputs.write(frame, colour, &track->tracker.regions(), &track->tracker.velocities(), &track->actions);
        } else if (automatic) {
          track.reset();  // a cut or a lost face: look for one again, in this frame already
        } else {
          // Given regions have nothing to find them again with: this frame is not
          // tracked, and tracking goes on from where they are, anchored here.
          outputs.write(frame, colour, nullptr, nullptr, nullptr);
          track->tracker.reanchor();
          track->first = current;
          track->anchoredOnPrevious = true;
        }
      }
      if (!track) {
        if (automatic) search(frame, colour, current);
        else startTrack(*given, current), ++tracks;
        tracked = track != nullptr;
        outputs.write(frame, colour, track ? &track->tracker.regions() : nullptr, nullptr,
                      track ? &track->actions : nullptr);
      }
      if (tracked) ++withFace;
      if (frame == c.maxFrames) break;
      std::swap(previous, current);
      ++frame;
      if (haveNext) {
        std::swap(current, next);
        std::swap(colour, nextColour);
        haveNext = false;
      } else if (!source.read(colour, current)) {
        --frame;
        break;
      }
    }
  } catch (const std::exception& e) {
    outputs.finish();
    try {
      plotAus();  // the frames before the failure, like every other file
    } catch (const std::exception&) {
      // The failure that stopped the run is the one to report.
    }
    throw InputError("track stopped at frame " + std::to_string(frame) + " of '" + c.input + "' (" + e.what() +
                     "); the files in '" + c.output + "' hold frames 1-" + std::to_string(frame - 1));
  }
  outputs.finish();
  plotAus();
  TrackSummary summary;
  summary.frames = frame;
  summary.withFace = withFace;
  summary.tracks = tracks;
  summary.reanchors = reanchors;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.videoPath = outputs.videoPath();
  return summary;
}

}  // namespace facsimile::app
