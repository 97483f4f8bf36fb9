#include "track/sinks/csv_sink.h"

#include <cstdio>
#include <filesystem>
#include <utility>

#include "core/error.h"
#include "motion/aus_csv.h"

namespace facsimile::track {

namespace {

namespace fs = std::filesystem;

constexpr const char* kNames[3] = {"params.csv", "actions.csv", "aus.csv"};

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

CsvSink::CsvSink(const std::string& folder, double fps) : folder_(folder), fps_(fps) {
  auto open = [&](std::ofstream& out, const char* name) {
    const std::string path = (fs::path(folder) / name).string();
    out.open(path, std::ios::trunc);
    if (!out) throw InputError("'" + path + "': cannot be written");
  };
  open(params_, kNames[0]);
  open(actions_, kNames[1]);
  open(aus_, kNames[2]);
  params_ << "frame, region, a0, a1, a2, a3, a4, a5, p0, p1, c, horizontal, vertical, divergence, curl, deformation, "
             "curvature, fit_rmse\n";
  actions_ << "frame, region, horizontal, vertical, divergence, curl, deformation, curvature\n";
  motion::writeAusHeader(aus_);
  commitRows();
}

void CsvSink::commitRows() {
  std::ofstream* files[3] = {&params_, &actions_, &aus_};
  const char* failed = nullptr;
  std::array<std::streamoff, 3> ends{};
  for (size_t i = 0; i < 3; ++i) {
    std::ofstream& out = *files[i];
    out.flush();
    ends[i] = out ? static_cast<std::streamoff>(out.tellp()) : -1;
    if (ends[i] < 0 && !failed) failed = kNames[i];
  }
  if (failed) {
    cutBackTo(committed_);
    throw InputError("'" + (fs::path(folder_) / failed).string() + "': could not be written (is the disk full?)");
  }
  previous_ = committed_;
  committed_ = ends;
}

bool CsvSink::cutBackTo(const std::array<std::streamoff, 3>& ends) {
  // Closed first, so that nothing a stream still buffers lands after the cut;
  // truncating needs no room on the disk. Later rows go to closed streams, nowhere.
  for (std::ofstream* out : {&params_, &actions_, &aus_})
    if (out->is_open()) out->close();
  bool cut = true;
  for (size_t i = 0; i < 3; ++i) {
    std::error_code ec;
    fs::resize_file(fs::path(folder_) / kNames[i], static_cast<std::uintmax_t>(ends[i]), ec);
    cut = cut && !ec;
  }
  committed_ = ends;
  return cut;
}

bool CsvSink::dropLastFrame() { return cutBackTo(previous_); }

void CsvSink::write(const TrackedFrame& frame, StageTimes& times) {
  using namespace motion;
  StageClock clock(times.write);
  if (frame.success() && frame.velocities) {
    for (RegionId id : kRegions) {
      const FitResult& fit = (*frame.velocities)[id];
      const MotionParams& p = fit.params;
      const MotionInfo m = motionInfo(p);
      params_ << frame.index << ", " << regionName(id);
      for (double a : p.a) params_ << ", " << number(a);
      for (double v : {p.p0, p.p1, p.c, m.horizontal, m.vertical, m.divergence, m.curl, m.deformation, m.curvature,
                       fit.rmse})
        params_ << ", " << number(v);
      params_ << "\n";
      actions_ << frame.index << ", " << regionName(id);
      // params.csv's order: horizontal, vertical, divergence, curl, deformation, curvature.
      const auto labels = frame.actions->labels(id);
      for (Quantity q : {Quantity::Horizontal, Quantity::Vertical, Quantity::Divergence, Quantity::Curl,
                         Quantity::Deformation, Quantity::Curvature}) {
        const std::string_view label = labels[static_cast<int>(q)];
        actions_ << ", " << (label.empty() ? "none" : label);
      }
      actions_ << "\n";
    }
  }
  writeAusRow(aus_, frame.index, frame.faceId, fps_, frame.confidence, frame.success(),
              frame.success() ? readingsOf(actionUnitNames(), frame.actions->intensities()) : AuReadings{});
  commitRows();
}

void CsvSink::finish(StageTimes&) {
  for (std::ofstream* out : {&params_, &actions_, &aus_})
    if (out->is_open()) out->close();
}

std::vector<std::string> CsvSink::files() const {
  std::vector<std::string> paths;
  for (const char* name : kNames) paths.push_back((fs::path(folder_) / name).string());
  return paths;
}

}  // namespace facsimile::track
