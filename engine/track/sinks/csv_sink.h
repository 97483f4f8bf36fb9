// params.csv, actions.csv and aus.csv, a row set per frame, flushed as each frame is
// written, so that a run that stops part-way leaves each file complete up to the last
// frame done:
//   params.csv   per frame per region: the frame-to-frame model parameters (paper
//                eq. 1-6), eq. 7-11's quantities and the fit's RMS residual
//   actions.csv  per frame per region: Table 2's label for each quantity
//   aus.csv      OpenFace FeatureExtraction's layout (motion/aus_csv.h)
// A row that cannot be flushed cuts all three back to the last frame that reached
// them all and throws InputError naming the file.
#pragma once

#include <array>
#include <fstream>
#include <string>

#include "track/track_sink.h"

namespace facsimile::track {

class CsvSink final : public TrackSink {
 public:
  // Opens (truncates) the three files in `folder`, which must exist; InputError
  // naming the file that cannot be written.
  CsvSink(const std::string& folder, double fps);
  void write(const TrackedFrame& frame, StageTimes& times) override;
  void finish(StageTimes& times) override;
  // Cuts the three files back to the frame before the last (nothing to write: a full
  // disk allows it).
  bool dropLastFrame() override;
  [[nodiscard]] std::vector<std::string> files() const override;

 private:
  // Flushes the three files; if one fails, cuts all three back to the end of the
  // last frame that reached them all and throws. Otherwise their ends become that frame's.
  void commitRows();
  // Closes the three files and cuts them to `ends` (bytes each); whether all three were.
  bool cutBackTo(const std::array<std::streamoff, 3>& ends);

  std::string folder_;
  double fps_;
  std::ofstream params_, actions_, aus_;
  std::array<std::streamoff, 3> committed_{};  // params, actions, aus: bytes of whole frames
  std::array<std::streamoff, 3> previous_{};   // the same before the last frame
};

}  // namespace facsimile::track
