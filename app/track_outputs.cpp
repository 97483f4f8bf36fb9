#include "app/track_outputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "motion/regions_json.h"

namespace facsimile::app {

double lostResidual(const motion::FitResult& face) {
  return 3.0 + 0.5 * std::hypot(face.params.a[0], face.params.a[3]);
}

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

TrackOutputs::TrackOutputs(const std::string& folder, double fps, cv::Size size) : folder_(folder), fps_(fps) {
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
  aus_ << "frame, face_id, timestamp, confidence, success";
  for (const auto& au : motion::actionUnitNames()) aus_ << ", " << au << "_r";
  for (const auto& au : motion::actionUnitNames()) aus_ << ", " << au << "_c";
  aus_ << "\n";
  check(params_, "params.csv");
  check(actions_, "actions.csv");
  check(aus_, "aus.csv");

  videoPath_ = (fs::path(folder) / "overlay.mp4").string();
  if (!video_.open(videoPath_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size)) {
    fs::remove(videoPath_, ec);
    videoPath_ = (fs::path(folder) / "overlay.avi").string();
    if (!video_.open(videoPath_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size))
      throw InputError("'" + videoPath_ + "': OpenCV can write neither an mp4 nor an avi video here");
  }
}

void TrackOutputs::check(std::ofstream& out, const std::string& name) {
  out.flush();
  if (!out) throw InputError("'" + (std::filesystem::path(folder_) / name).string() + "': could not be written");
}

void TrackOutputs::write(int frame, const cv::Mat& colour, const motion::FaceRegions* regions,
                         const motion::RegionFits* velocities, const motion::ActionUnitEstimator* actions) {
  using namespace motion;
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
  char timestamp[32];
  std::snprintf(timestamp, sizeof timestamp, "%.3f", (frame - 1) / fps_);
  aus_ << frame << ", 0, " << timestamp << ", " << number(confidence) << ", " << (success ? 1 : 0);
  const size_t count = actionUnitNames().size();
  for (size_t i = 0; i < count; ++i) aus_ << ", " << number(success ? actions->intensities()[i] : 0.0);
  for (size_t i = 0; i < count; ++i) aus_ << ", " << (success && actions->intensities()[i] >= 1.0 ? 1 : 0);
  aus_ << "\n";
  check(params_, "params.csv");
  check(actions_, "actions.csv");
  check(aus_, "aus.csv");

  frames_.push_back({{"frame", frame}, {"regions", success ? regionsToJson(*regions) : nlohmann::json()}});

  cv::Mat overlay = colour.clone();
  for (RegionId id : kRegions) {
    if (!success) break;
    std::vector<cv::Point> points;
    for (const Point& p : (*regions)[id]) points.emplace_back(cvRound(p.x), cvRound(p.y));
    const cv::Scalar colourOf = id == RegionId::Face                                   ? cv::Scalar(60, 220, 60)
                                : id == RegionId::EyeLeft || id == RegionId::EyeRight  ? cv::Scalar(240, 160, 40)
                                : id == RegionId::BrowLeft || id == RegionId::BrowRight ? cv::Scalar(40, 220, 240)
                                                                                       : cv::Scalar(60, 60, 240);
    cv::polylines(overlay, points, true, colourOf, 1, cv::LINE_AA);
  }
  cv::putText(overlay, std::to_string(frame), {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
  video_.write(overlay);
}

void TrackOutputs::finish() {
  if (finished_) return;
  finished_ = true;
  video_.release();
  const std::string text = nlohmann::json{{"frames", frames_}}.dump(1) + "\n";
  io::writeFileAtomically((std::filesystem::path(folder_) / "regions.json").string(), {text.data(), text.size()});
}

}  // namespace facsimile::app
