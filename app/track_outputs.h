// The files `facsimile track` writes into its output folder, frame by frame, so that
// a run that stops part-way leaves every file complete up to the last frame done:
//   params.csv   per frame per region: the frame-to-frame model parameters, eq. 7-11's
//                quantities and the fit's RMS residual
//   actions.csv  per frame per region: Table 2's label for each quantity
//   aus.csv      OpenFace FeatureExtraction's layout (frame, face_id, timestamp,
//                confidence, success, AUxx_r..., AUxx_c...), separator ", "
//   regions.json every region's outline in every frame (written at the end, also
//                when a run stops on bad input)
//   overlay.mp4  the input with the regions drawn (overlay.avi where OpenCV has no
//                mp4 encoder, as for the other videos), playable once the run has ended
//   face.mp4     the textured 3D face driven by each frame's AUs and head pose
//                (app/face_animator.h), a square of the frame's height
//   side_by_side.mp4  input | overlay | 3D face, one row per frame (paper Fig. 12-14)
// (aus.png and animation.glb are written at the end by the pipeline,
// app/track_pipeline.h.) Frames are numbered from 1, as OpenFace numbers them.
//
// A write that fails stops the run naming the file: a CSV's row is checked as it is
// flushed (each file then holds complete rows only), a video when it is closed
// (app/video_file.h: OpenCV's writer reports nothing before).
#pragma once

#include <array>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "app/video_file.h"
#include "motion/action_units.h"
#include "motion/region_tracker.h"

namespace facsimile::app {

// The colour (BGR) a region is drawn in: overlay.mp4's and the viewer's overlay.
cv::Scalar regionColour(motion::RegionId id);

// aus.csv's layout, the one writer of it: `track` writes what it read, `synth` the
// truth it rendered (truth_aus.csv), so the two compare column for column.
void writeAusHeader(std::ostream& out);
// One row; `intensities` (0-5) in motion::actionUnitNames() order, written as 0 when
// !success. Presence (AUxx_c) is intensity >= 1.
void writeAusRow(std::ostream& out, int frame, double fps, double confidence, bool success,
                 const std::vector<double>& intensities);

// An aus.csv read back: per frame its success flag, per AU its intensity curve.
struct AusTable {
  std::vector<std::string> header;  // the column names, as written
  std::vector<bool> success;
  std::map<std::string, std::vector<double>> intensities;  // "AU01" → per frame
};
// InputError naming the file for a missing file, a header other than
// writeAusHeader's or a malformed row.
AusTable readAusCsv(const std::string& path);

class TrackOutputs {
 public:
  // Creates `folder` if needed and opens every file; InputError naming the file if
  // one cannot be written. `size` is the frames', `faceSize` the 3D face's picture.
  TrackOutputs(const std::string& folder, double fps, cv::Size size, cv::Size faceSize);

  // One frame (1-based). `regions` and `actions` are null where no face is tracked
  // (success 0); `velocities` is null on a track's first frame (no motion yet).
  // `face` is the 3D face's picture of this frame (8-bit BGR, faceSize).
  void write(int frame, const cv::Mat& colour, const motion::FaceRegions* regions,
             const motion::RegionFits* velocities, const motion::ActionUnitEstimator* actions, const cv::Mat& face);
  // Writes regions.json and closes (and checks) the videos; every step is tried, and
  // the first failure is thrown after them. Safe to call more than once.
  void finish();
  [[nodiscard]] const std::string& videoPath() const { return overlay_->path(); }
  [[nodiscard]] const std::string& facePath() const { return face_->path(); }
  [[nodiscard]] const std::string& sideBySidePath() const { return sideBySide_->path(); }
  // Wall time so far, milliseconds: in the video encoders, and in everything else
  // (the CSV rows, drawing, regions.json).
  [[nodiscard]] double encodeMs() const { return encodeMs_; }
  [[nodiscard]] double writeMs() const { return writeMs_; }

 private:
  // Flushes the three CSVs; if one fails, cuts all three back to the end of the
  // last frame that reached them all (complete rows, the same frames) and throws
  // InputError naming it. Otherwise their ends become that frame's.
  void commitRows();

  std::string folder_;
  double fps_;
  std::ofstream params_, actions_, aus_;
  std::array<std::streamoff, 3> committed_{};  // params, actions, aus: bytes of whole frames
  std::optional<VideoFile> overlay_, face_, sideBySide_;
  cv::Mat overlayFrame_, row_;
  nlohmann::json frames_ = nlohmann::json::array();
  double encodeMs_ = 0.0, writeMs_ = 0.0;
  bool finished_ = false;
};

}  // namespace facsimile::app
