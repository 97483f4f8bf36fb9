// Wall time per stage of `track`'s loop (TrackSummary::stages): a StageClock scope
// adds its duration to one counter of StageTimes. steady_clock, two reads a scope:
// far below a frame's cost.
#pragma once

#include <chrono>

namespace facsimile::track {

// Wall milliseconds spent in each stage of the loop, summed over the run (divide by
// frames for a per-frame figure). decode: reading frames; flow: both flows a frame;
// fit: the region tracking (the hierarchy's fits, re-anchoring, cut test); detect:
// the cascades' search for a face (--init auto); landmarks: the 68 points a tracked
// frame (--init auto, motion/face_landmarks.h); faceFit: the 3D face's one fit to the first tracked frame; au:
// Table 2 and the AUs; deform and render: the 3D face (render includes the
// readback); encode: the three video encoders; write: the CSVs, the overlay's
// drawing, side_by_side's composition, regions.json, aus.png, animation.glb.
struct StageTimes {
  double decode = 0, flow = 0, fit = 0, detect = 0, landmarks = 0, faceFit = 0, au = 0, deform = 0, render = 0,
         encode = 0, write = 0;
  [[nodiscard]] double total() const {
    return decode + flow + fit + detect + landmarks + faceFit + au + deform + render + encode + write;
  }
};

class StageClock {
 public:
  explicit StageClock(double& milliseconds) : total_(milliseconds), start_(std::chrono::steady_clock::now()) {}
  ~StageClock() { total_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(); }
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace facsimile::track
