// aus.png (track/au_plot.h), drawn at the end from aus.csv as written, so that the
// plot shows exactly what the file holds: it must come after the CsvSink that writes
// that file.
#pragma once

#include <string>

#include "track/track_sink.h"

namespace facsimile::track {

class AuPlotSink final : public TrackSink {
 public:
  AuPlotSink(std::string ausCsv, std::string path, double fps, std::string title)
      : ausCsv_(std::move(ausCsv)), path_(std::move(path)), fps_(fps), title_(std::move(title)) {}
  void write(const TrackedFrame&, StageTimes&) override {}
  void finish(StageTimes& times) override;
  // It draws aus.csv as the run leaves it, at the end: the frame is aus.csv's to drop.
  bool dropLastFrame() override { return true; }
  [[nodiscard]] std::vector<std::string> files() const override { return {path_}; }

 private:
  std::string ausCsv_, path_;
  double fps_;
  std::string title_;
};

}  // namespace facsimile::track
