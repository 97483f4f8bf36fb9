#include "motion/region_tracker.h"

#include <algorithm>
#include <future>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/error.h"
#include "motion/affine_map.h"
#include "motion/anchor_match.h"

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
  anchoredStep(flow, covariance, fromFirst, fromFirstCovariance, nullptr, nullptr);
}

void RegionTracker::step(const ImageF& flow, const ImageF* covariance, const ImageF& fromFirst,
                         const ImageF* fromFirstCovariance, const ImageF& anchorFrame, const ImageF& current) {
  checkFrames(anchorFrame, current);
  anchoredStep(flow, covariance, fromFirst, fromFirstCovariance, &anchorFrame, &current);
}

void RegionTracker::anchoredStep(const ImageF& flow, const ImageF* covariance, const ImageF& fromFirst,
                                 const ImageF* fromFirstCovariance, const ImageF* anchorFrame,
                                 const ImageF* current) {
  checkSize(flow);
  checkSize(fromFirst);
  mismatch_ = std::numeric_limits<double>::quiet_NaN();  // this step's is checkAnchor()'s to give
  const RegionFits previous = accumulated_;
  RegionFits fromAnchor;
  double mismatch = std::numeric_limits<double>::quiet_NaN();
  // The two fits side by side, each followed by half of the photometric check, which
  // needs no fit: its median does not depend on which thread found which difference.
  thread_local RegionPixels face;
  thread_local std::vector<float> differences;  // this thread's half, then all
  std::vector<float>* workerDifferences = nullptr;
  if (anchorFrame) rasterize(anchor_[RegionId::Face], width_, height_, face);
  const std::span<const Pixel> facePixels =
      anchorFrame ? std::span<const Pixel>(face.pixels) : std::span<const Pixel>();
  const size_t half = facePixels.size() / 2;
  std::future<void> anchorFit = worker_->run([&] {
    fromAnchor = fitHierarchy(fromFirst, fromFirstCovariance, anchor_, width_, height_, previous, options_);
    if (anchorFrame) {
      thread_local std::vector<float> workerHalf;
      workerHalf.clear();
      appendAnchorDifferences(*anchorFrame, *current, fromFirst, facePixels.subspan(half), workerHalf);
      workerDifferences = &workerHalf;
    }
  });
  RegionFits velocities;
  try {
    velocities = fitHierarchy(flow, covariance, current_, width_, height_, velocities_, options_);
    if (anchorFrame) {
      differences.clear();
      appendAnchorDifferences(*anchorFrame, *current, fromFirst, facePixels.first(half), differences);
    }
  } catch (...) {
    anchorFit.wait();  // it reads this frame's flow and regions
    throw;
  }
  anchorFit.get();  // what it threw, if anything
  if (anchorFrame) {
    differences.insert(differences.end(), workerDifferences->begin(), workerDifferences->end());
    mismatch = medianDifference(differences);
  }
  velocities_ = std::move(velocities);
  accumulated_ = std::move(fromAnchor);
  mismatch_ = mismatch;
  // A feature whose motion since the anchor is no face's — stretched or sheared by
  // more than half, moved by more than half its own size, bent by more than its
  // height — is a bad fit (a lip corner lost in shadow, the jaw's flow taken in),
  // not an expression: it keeps its last plausible motion.
  for (RegionId id : kRegions) {
    if (id == RegionId::Face) continue;
    const int i = static_cast<int>(id);
    const Bounds bounds = boundsOf(anchor_[id]);
    const double halfWidth = 0.5 * bounds.width(), halfHeight = 0.5 * bounds.height();
    const MotionParams& p = accumulated_.fits[i].params;
    const bool plausible = std::abs(p.a[1]) <= 0.5 && std::abs(p.a[2]) <= 0.5 && std::abs(p.a[4]) <= 0.5 &&
                           std::abs(p.a[5]) <= 0.5 && std::abs(p.a[0]) <= halfWidth && std::abs(p.a[3]) <= 2.0 * halfHeight &&
                           std::abs(p.c) * halfWidth * halfWidth <= 2.0 * halfHeight;
    if (!plausible) {
      accumulated_.fits[i] = previous.fits[i];
      accumulated_.fits[i].ok = false;
      accumulated_.centres[i] = previous.centres[i];
    }
  }
  current_ = accumulated_.moved(anchor_);
  freshAnchor_ = false;
  ++frames_;
}

bool RegionTracker::drifted(RegionId id, std::vector<Point>* expected) const {
  const double faceHeight = quadHeight(initial_[RegionId::Face]);
  const AffineMap head = fitAffineMap(initial_[RegionId::Face], current_[RegionId::Face]);
  double worst = 0.0;
  std::vector<Point> where;
  for (size_t i = 0; i < initial_[id].size(); ++i) {
    where.push_back(head(initial_[id][i]));
    worst = std::max(worst, std::hypot(where[i].x - current_[id][i].x, where[i].y - current_[id][i].y));
  }
  if (expected) *expected = where;
  return worst > kFeatureDrift * faceHeight;
}

bool RegionTracker::anchorStale() const {
  if (freshAnchor_) return false;
  for (RegionId eye : {RegionId::EyeLeft, RegionId::EyeRight})
    if (quadHeight(current_[eye]) < kOpenEye * quadHeight(initial_[eye])) return false;
  for (RegionId id : kRegions)
    if (id != RegionId::Face && drifted(id)) return true;
  const FitResult& face = accumulated_[RegionId::Face];
  if (!face.ok) return true;  // no usable flow from the anchor
  return std::hypot(face.params.a[0], face.params.a[3]) > kReanchorDistance || mismatch_ > kStaleMismatch;
}

void RegionTracker::checkFrames(const ImageF& anchorFrame, const ImageF& current) const {
  if (anchorFrame.width != width_ || anchorFrame.height != height_ || current.width != width_ ||
      current.height != height_)
    throw Error("RegionTracker: anchor check frames are not " + std::to_string(width_) + "x" +
                std::to_string(height_));
}

void RegionTracker::checkAnchor(const ImageF& anchorFrame, const ImageF& current, const ImageF& fromFirst) {
  checkSize(fromFirst);
  checkFrames(anchorFrame, current);
  mismatch_ = motion::anchorMismatch(anchorFrame, current, fromFirst, anchor_[RegionId::Face]);
}

void RegionTracker::reanchor() {
  for (RegionId id : kRegions) {
    std::vector<Point> expected;
    if (id != RegionId::Face && drifted(id, &expected)) current_[id] = expected;
  }
  anchor_ = current_;
  accumulated_ = {};
  freshAnchor_ = true;
  mismatch_ = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace facsimile::motion
