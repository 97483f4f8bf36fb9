#include "motion/region_tracker.h"

#include <cstdint>
#include <vector>

#include "core/error.h"

namespace facsimile::motion {

RegionTracker::RegionTracker(const FaceRegions& initial, int width, int height, const FitOptions& fit)
    : width_(width), height_(height), options_(fit), current_(initial) {
  validateRegions(initial, width, height, "initial regions");
}

void RegionTracker::step(const ImageF& flow, const ImageF* covariance) {
  if (flow.width != width_ || flow.height != height_)
    throw Error("RegionTracker: flow is " + std::to_string(flow.width) + "x" + std::to_string(flow.height) +
                ", the regions' frames " + std::to_string(width_) + "x" + std::to_string(height_));
  auto fitOne = [&](RegionId id, const RegionPixels& pixels, const BaseMotion* base) {
    const int i = static_cast<int>(id);
    FitResult fit = fitRegion(flow, covariance, pixels, modelFor(id), fits_[i].params, options_, base);
    if (!fit.ok) fit.params = {};  // no usable flow: no motion of its own this frame
    fits_[i] = fit;
    centres_[i] = pixels.centre;
  };

  // The face first, over its quadrilateral less the features (whose expressions are
  // not head motion); its flow is then taken out of each feature's.
  std::array<RegionPixels, kRegionCount> pixels;
  for (RegionId id : kRegions) pixels[static_cast<int>(id)] = rasterize(current_[id], width_, height_);
  std::vector<uint8_t> feature(static_cast<size_t>(width_) * height_, 0);
  for (RegionId id : kRegions)
    if (id != RegionId::Face)
      for (const Pixel& p : pixels[static_cast<int>(id)].pixels) feature[static_cast<size_t>(p.y) * width_ + p.x] = 1;
  RegionPixels skin;
  for (const Pixel& p : pixels[0].pixels)
    if (!feature[static_cast<size_t>(p.y) * width_ + p.x]) skin.pixels.push_back(p);
  skin.centre = pixels[0].centre;  // the face's coordinates stay centred on the whole face
  fitOne(RegionId::Face, skin, nullptr);
  const BaseMotion face{ModelKind::Planar, fits_[0].params, centres_[0]};
  for (RegionId id : kRegions)
    if (id != RegionId::Face) fitOne(id, pixels[static_cast<int>(id)], &face);

  auto faceFlow = [&](const Point& p) { return modelFlow(ModelKind::Planar, face.params, p.x - face.centre.x, p.y - face.centre.y); };
  for (RegionId id : kRegions) {
    const int i = static_cast<int>(id);
    for (Point& p : current_[id]) {
      Flow2 f = faceFlow(p);
      if (id != RegionId::Face) {
        const Flow2 own = modelFlow(modelFor(id), fits_[i].params, p.x - centres_[i].x, p.y - centres_[i].y);
        f.u += own.u;
        f.v += own.v;
      }
      p.x += f.u;
      p.y += f.v;
    }
  }
  ++frames_;
}

}  // namespace facsimile::motion
