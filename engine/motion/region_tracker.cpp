#include "motion/region_tracker.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/error.h"

namespace facsimile::motion {

FaceRegions RegionFits::moved(const FaceRegions& regions) const {
  FaceRegions out = regions;
  const FitResult& face = fits[0];
  for (RegionId id : kRegions) {
    const int i = static_cast<int>(id);
    for (Point& p : out[id]) {
      Flow2 f = modelFlow(ModelKind::Planar, face.params, p.x - centres[0].x, p.y - centres[0].y);
      if (id != RegionId::Face) {
        const Flow2 own = modelFlow(modelFor(id), fits[i].params, p.x - centres[i].x, p.y - centres[i].y);
        f.u += own.u;
        f.v += own.v;
      }
      p.x += f.u;
      p.y += f.v;
    }
  }
  return out;
}

RegionFits fitHierarchy(const ImageF& flow, const ImageF* covariance, const FaceRegions& regions, int width,
                        int height, const RegionFits& start, const TrackerOptions& options) {
  RegionFits out;
  auto fitOne = [&](RegionId id, const RegionPixels& pixels, const BaseMotion* base) {
    const int i = static_cast<int>(id);
    const FitOptions& fitOptions = id == RegionId::Face ? options.face : options.features;
    FitResult fit = fitRegion(flow, covariance, pixels, modelFor(id), start.fits[i].params, fitOptions, base);
    if (!fit.ok) fit.params = {};  // no usable flow: no motion of its own
    out.fits[i] = fit;
    out.centres[i] = pixels.centre;
  };
  // Scratch kept between calls (see fit.cpp: fresh memory costs page faults).
  thread_local std::array<RegionPixels, kRegionCount> pixels;
  thread_local std::vector<uint8_t> feature;
  thread_local RegionPixels skin;
  for (RegionId id : kRegions) rasterize(regions[id], width, height, pixels[static_cast<int>(id)]);
  // The face over its skin: its quadrilateral less every feature's pixels, on every
  // other row and column (a planar model needs far fewer than its ~20000 pixels, and
  // neighbouring flow vectors are not independent anyway: a quarter of the time).
  feature.assign(static_cast<size_t>(width) * height, 0);
  for (RegionId id : kRegions)
    if (id != RegionId::Face)
      for (const Pixel& p : pixels[static_cast<int>(id)].pixels) feature[static_cast<size_t>(p.y) * width + p.x] = 1;
  skin.pixels.clear();
  for (const Pixel& p : pixels[0].pixels)
    if (p.x % 2 == 0 && p.y % 2 == 0 && !feature[static_cast<size_t>(p.y) * width + p.x]) skin.pixels.push_back(p);
  skin.centre = pixels[0].centre;  // the face's coordinates stay centred on the whole face
  fitOne(RegionId::Face, skin, nullptr);
  const BaseMotion face{ModelKind::Planar, out.fits[0].params, out.centres[0]};
  for (RegionId id : kRegions)
    if (id != RegionId::Face) fitOne(id, pixels[static_cast<int>(id)], &face);
  return out;
}

RegionTracker::RegionTracker(const FaceRegions& initial, int width, int height, const TrackerOptions& options)
    : width_(width), height_(height), options_(options), initial_(initial), anchor_(initial), current_(initial) {
  validateRegions(initial, width, height, "initial regions");
}

void RegionTracker::checkSize(const ImageF& flow) const {
  if (flow.width != width_ || flow.height != height_)
    throw Error("RegionTracker: flow is " + std::to_string(flow.width) + "x" + std::to_string(flow.height) +
                ", the regions' frames " + std::to_string(width_) + "x" + std::to_string(height_));
}

void RegionTracker::step(const ImageF& flow, const ImageF* covariance) {
  checkSize(flow);
  velocities_ = fitHierarchy(flow, covariance, current_, width_, height_, velocities_, options_);
  current_ = velocities_.moved(current_);
  ++frames_;
}

void RegionTracker::step(const ImageF& flow, const ImageF* covariance, const ImageF& fromFirst,
                         const ImageF* fromFirstCovariance) {
  checkSize(flow);
  checkSize(fromFirst);
  velocities_ = fitHierarchy(flow, covariance, current_, width_, height_, velocities_, options_);
  accumulated_ = fitHierarchy(fromFirst, fromFirstCovariance, anchor_, width_, height_, accumulated_, options_);
  current_ = accumulated_.moved(anchor_);
  ++frames_;
}

bool RegionTracker::anchorStale() const {
  auto height = [](const std::vector<Point>& q) {
    return 0.5 * (std::hypot(q[0].x - q[3].x, q[0].y - q[3].y) + std::hypot(q[1].x - q[2].x, q[1].y - q[2].y));
  };
  for (RegionId eye : {RegionId::EyeLeft, RegionId::EyeRight})
    if (height(current_[eye]) < kOpenEye * height(initial_[eye])) return false;
  const FitResult& face = accumulated_[RegionId::Face];
  if (!face.ok) return frames_ > 0;
  return std::hypot(face.params.a[0], face.params.a[3]) > kReanchorDistance || face.rmse > kReanchorRmse;
}

void RegionTracker::reanchor() {
  anchor_ = current_;
  accumulated_ = {};
}

}  // namespace facsimile::motion
