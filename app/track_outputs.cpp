#include "app/track_outputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <opencv2/imgproc.hpp>

#include "app/first_failure.h"
#include "app/frame_tracker.h"
#include "app/side_by_side.h"
#include "app/stage_clock.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "motion/regions_json.h"

namespace facsimile::app {

cv::Scalar regionColour(motion::RegionId id) {
  using motion::RegionId;
  if (id == RegionId::Face) return {60, 220, 60};
  if (id == RegionId::EyeLeft || id == RegionId::EyeRight) return {240, 160, 40};
  if (id == RegionId::BrowLeft || id == RegionId::BrowRight) return {40, 220, 240};
  return {60, 60, 240};
}

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

void writeAusHeader(std::ostream& out) {
  out << "frame, face_id, timestamp, confidence, success";
  for (const auto& au : motion::actionUnitNames()) out << ", " << au << "_r";
  for (const auto& au : motion::actionUnitNames()) out << ", " << au << "_c";
  out << "\n";
}

void writeAusRow(std::ostream& out, int frame, double fps, double confidence, bool success,
                 const std::vector<double>& intensities) {
  const size_t count = motion::actionUnitNames().size();
  if (intensities.size() != count) throw Error("writeAusRow: expected one intensity per AU column");
  char timestamp[32];
  std::snprintf(timestamp, sizeof timestamp, "%.3f", (frame - 1) / fps);
  out << frame << ", 0, " << timestamp << ", " << number(confidence) << ", " << (success ? 1 : 0);
  for (size_t i = 0; i < count; ++i) out << ", " << number(success ? intensities[i] : 0.0);
  for (size_t i = 0; i < count; ++i) out << ", " << (success && intensities[i] >= 1.0 ? 1 : 0);
  out << "\n";
}

AusTable readAusCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("'" + path + "': cannot be read");
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    size_t start = 0;
    for (;;) {
      const size_t comma = line.find(',', start);
      std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
      while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
      cells.push_back(cell);
      if (comma == std::string::npos) return cells;
      start = comma + 1;
    }
  };
  std::ostringstream expected;
  writeAusHeader(expected);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != expected.str())
    throw InputError("'" + path + "': not an aus.csv (its header differs from what track writes)");
  AusTable table;
  table.header = split(line);
  const auto& names = motion::actionUnitNames();
  for (const auto& au : names) table.intensities[au];
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != table.header.size())
      throw InputError("'" + path + "': row " + std::to_string(row) + " has " + std::to_string(cells.size()) +
                       " columns, the header " + std::to_string(table.header.size()));
    try {
      table.success.push_back(std::stoi(cells[4]) != 0);
      for (size_t i = 0; i < names.size(); ++i) table.intensities[names[i]].push_back(std::stod(cells[5 + i]));
    } catch (const std::logic_error&) {
      throw InputError("'" + path + "': row " + std::to_string(row) + " holds a cell that is not a number");
    }
  }
  return table;
}

TrackOutputs::TrackOutputs(const std::string& folder, double fps, cv::Size size, cv::Size faceSize)
    : folder_(folder), fps_(fps) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder, ec)) throw InputError("-o '" + folder + "': cannot create the folder");
  auto open = [&](std::ofstream& out, const char* name) {
    const std::string path = (fs::path(folder) / name).string();
    out.open(path, std::ios::trunc);
    if (!out) throw InputError("'" + path + "': cannot be written");
  };
  open(params_, "params.csv");
  open(actions_, "actions.csv");
  open(aus_, "aus.csv");
  params_ << "frame, region, a0, a1, a2, a3, a4, a5, p0, p1, c, horizontal, vertical, divergence, curl, deformation, "
             "curvature, fit_rmse\n";
  actions_ << "frame, region, horizontal, vertical, divergence, curl, deformation, curvature\n";
  writeAusHeader(aus_);
  commitRows();

  overlay_.emplace((fs::path(folder) / "overlay").string(), fps, size);
  face_.emplace((fs::path(folder) / "face").string(), fps, faceSize);
  sideBySide_.emplace((fs::path(folder) / "side_by_side").string(), fps, sideBySideSize(size, faceSize));
}

void TrackOutputs::commitRows() {
  namespace fs = std::filesystem;
  const std::array<std::pair<std::ofstream*, const char*>, 3> files{
      {{&params_, "params.csv"}, {&actions_, "actions.csv"}, {&aus_, "aus.csv"}}};
  const char* failed = nullptr;
  std::array<std::streamoff, 3> ends{};
  for (size_t i = 0; i < files.size(); ++i) {
    std::ofstream& out = *files[i].first;
    out.flush();
    ends[i] = out ? static_cast<std::streamoff>(out.tellp()) : -1;
    if (ends[i] < 0 && !failed) failed = files[i].second;
  }
  if (failed) {
    // Closed first, so that nothing a stream still buffers lands after the cut;
    // truncating needs no room on the disk. Later rows go to closed streams, nowhere.
    std::error_code ec;
    for (size_t i = 0; i < files.size(); ++i) files[i].first->close();
    for (size_t i = 0; i < files.size(); ++i)
      fs::resize_file(fs::path(folder_) / files[i].second, static_cast<std::uintmax_t>(committed_[i]), ec);
    throw InputError("'" + (fs::path(folder_) / failed).string() + "': could not be written (is the disk full?)");
  }
  committed_ = ends;
}

void TrackOutputs::write(int frame, const cv::Mat& colour, const motion::FaceRegions* regions,
                         const motion::RegionFits* velocities, const motion::ActionUnitEstimator* actions,
                         const cv::Mat& face) {
  using namespace motion;
  std::optional<StageClock> clock(std::in_place, writeMs_);
  const bool success = regions && actions;
  if (success && velocities) {
    for (RegionId id : kRegions) {
      const FitResult& fit = (*velocities)[id];
      const MotionParams& p = fit.params;
      const MotionInfo m = motionInfo(p);
      params_ << frame << ", " << regionName(id);
      for (double a : p.a) params_ << ", " << number(a);
      for (double v : {p.p0, p.p1, p.c, m.horizontal, m.vertical, m.divergence, m.curl, m.deformation, m.curvature,
                       fit.rmse})
        params_ << ", " << number(v);
      params_ << "\n";
      actions_ << frame << ", " << regionName(id);
      // params.csv's order: horizontal, vertical, divergence, curl, deformation, curvature.
      const auto labels = actions->labels(id);
      for (Quantity q : {Quantity::Horizontal, Quantity::Vertical, Quantity::Divergence, Quantity::Curl,
                         Quantity::Deformation, Quantity::Curvature}) {
        const std::string_view label = labels[static_cast<int>(q)];
        actions_ << ", " << (label.empty() ? "none" : label);
      }
      actions_ << "\n";
    }
  }
  // OpenFace's confidence is its landmark detector's; ours says how well the face's
  // planar model explains the flow: 1 at a perfect fit, 0 at the RMS residual at
  // which the face counts as lost. A track's first frame (its regions just placed,
  // no motion fitted yet) says 1.
  const double confidence =
      success && velocities
          ? std::clamp(1.0 - (*velocities)[RegionId::Face].rmse / lostResidual((*velocities)[RegionId::Face]), 0.0, 1.0)
      : success ? 1.0
                : 0.0;
  static const std::vector<double> none(actionUnitNames().size(), 0.0);
  writeAusRow(aus_, frame, fps_, confidence, success, success ? actions->intensities() : none);
  commitRows();

  frames_.push_back({{"frame", frame}, {"regions", success ? regionsToJson(*regions) : nlohmann::json()}});

  cv::Mat& overlay = overlayFrame_;
  colour.copyTo(overlay);
  for (RegionId id : kRegions) {
    if (!success) break;
    std::vector<cv::Point> points;
    for (const Point& p : (*regions)[id]) points.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::polylines(overlay, points, true, regionColour(id), 1, cv::LINE_AA);
  }
  cv::putText(overlay, std::to_string(frame), {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
  composeSideBySide(colour, overlay, face, row_);
  clock.reset();
  StageClock encoding(encodeMs_);
  overlay_->write(overlay);
  face_->write(face);
  sideBySide_->write(row_);
}

void TrackOutputs::finish() {
  if (finished_) return;
  finished_ = true;
  FirstFailure failures;
  for (std::optional<VideoFile>* video : {&overlay_, &face_, &sideBySide_})
    failures.attempt([&] {
      StageClock clock(encodeMs_);
      (*video)->close();
    });
  failures.attempt([&] {
    StageClock clock(writeMs_);
    const std::string text = nlohmann::json{{"frames", frames_}}.dump(1) + "\n";
    io::writeFileAtomically((std::filesystem::path(folder_) / "regions.json").string(), {text.data(), text.size()});
  });
  failures.rethrow();
}

}  // namespace facsimile::app
