#include "support/region_sequence.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "io/mat_convert.h"

namespace facsimile::testing {

using namespace motion;

namespace {

// The displacement field of one step on frame t's grid, and its value anywhere
// (the nearest pixel's region weights, models evaluated exactly).
struct StepField {
  int width, height;
  std::vector<int8_t> owner;  // feature region per pixel, -1 for none (hard edges)
  // With a falloff: per feature, its weight per pixel (1 inside, fading outside).
  std::array<std::vector<float>, kRegionCount> weight;
  std::array<Point, kRegionCount> centres;
  const RegionStep* step;

  Flow2 at(double x, double y) const {
    Flow2 d = modelFlow(ModelKind::Planar, step->face, x - centres[0].x, y - centres[0].y);
    const int px = std::clamp(static_cast<int>(std::lround(x)), 0, width - 1);
    const int py = std::clamp(static_cast<int>(std::lround(y)), 0, height - 1);
    const size_t i = static_cast<size_t>(py) * width + px;
    for (int r = 1; r < kRegionCount; ++r) {
      const double w = weight[r].empty() ? (owner[i] == r ? 1.0 : 0.0) : weight[r][i];
      if (w <= 0.0) continue;
      const Flow2 own = modelFlow(modelFor(kRegions[r]), step->own[r], x - centres[r].x, y - centres[r].y);
      d.u += w * own.u;
      d.v += w * own.v;
    }
    return d;
  }
};

}  // namespace

RegionSequence makeRegionSequence(const ImageF& base, const FaceRegions& initial, const std::vector<RegionStep>& steps,
                                  double falloff) {
  const int w = base.width, h = base.height;
  RegionSequence seq;
  seq.frames.push_back(base);
  seq.truth.push_back(initial);
  // Where each pixel of the current frame comes from in the base image.
  cv::Mat mapX(h, w, CV_32F), mapY(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) mapX.at<float>(y, x) = static_cast<float>(x), mapY.at<float>(y, x) = static_cast<float>(y);

  // Where each pixel of frame 0 is in the current frame.
  std::vector<Point> position(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) position[static_cast<size_t>(y) * w + x] = {double(x), double(y)};

  for (const RegionStep& step : steps) {
    const FaceRegions& regions = seq.truth.back();
    StepField field{w, h, std::vector<int8_t>(static_cast<size_t>(w) * h, -1), {}, {}, &step};
    for (RegionId id : kRegions) {
      const RegionPixels pixels = rasterize(regions[id], w, h);
      const int r = static_cast<int>(id);
      field.centres[r] = pixels.centre;
      if (id == RegionId::Face) continue;
      for (const Pixel& p : pixels.pixels) field.owner[static_cast<size_t>(p.y) * w + p.x] = static_cast<int8_t>(r);
      if (falloff > 0.0) {
        // Skin is elastic: the feature's motion fades out over `falloff` px around it.
        cv::Mat outside(h, w, CV_8U, cv::Scalar(1)), distance;
        for (const Pixel& p : pixels.pixels) outside.at<uint8_t>(p.y, p.x) = 0;
        cv::distanceTransform(outside, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        auto& weight = field.weight[r];
        weight.resize(static_cast<size_t>(w) * h);
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const double t = std::clamp(1.0 - distance.at<float>(y, x) / falloff, 0.0, 1.0);
            weight[static_cast<size_t>(y) * w + x] = static_cast<float>(t * t * (3.0 - 2.0 * t));
          }
      }
    }
    ImageF flow(w, h, 2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Flow2 d = field.at(x, y);
        flow.at(x, y, 0) = static_cast<float>(d.u);
        flow.at(x, y, 1) = static_cast<float>(d.v);
      }
    seq.flows.push_back(flow);
    ImageF fromFirst(w, h, 2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        Point& p = position[static_cast<size_t>(y) * w + x];
        const Flow2 d = field.at(p.x, p.y);
        p.x += d.u;
        p.y += d.v;
        fromFirst.at(x, y, 0) = static_cast<float>(p.x - x);
        fromFirst.at(x, y, 1) = static_cast<float>(p.y - y);
      }
    seq.fromFirst.push_back(fromFirst);

    // A region's points move with the face and with the region's own motion, even
    // those that fall outside its pixels (its outline's corners).
    FaceRegions next = regions;
    for (RegionId id : kRegions) {
      const int r = static_cast<int>(id);
      for (Point& p : next[id]) {
        Flow2 d = modelFlow(ModelKind::Planar, step.face, p.x - field.centres[0].x, p.y - field.centres[0].y);
        if (id != RegionId::Face) {
          const Flow2 own = modelFlow(modelFor(id), step.own[r], p.x - field.centres[r].x, p.y - field.centres[r].y);
          d.u += own.u;
          d.v += own.v;
        }
        p.x += d.u;
        p.y += d.v;
      }
    }
    seq.truth.push_back(next);

    // Frame t+1 at y shows frame t at the x with x + d(x) = y (fixed point), so the
    // base image at map_t(x): one resampling of the base per frame, no blur piling up.
    cv::Mat backX(h, w, CV_32F), backY(h, w, CV_32F);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double sx = x, sy = y;
        for (int i = 0; i < 12; ++i) {
          const Flow2 d = field.at(sx, sy);
          sx = x - d.u;
          sy = y - d.v;
        }
        backX.at<float>(y, x) = static_cast<float>(sx);
        backY.at<float>(y, x) = static_cast<float>(sy);
      }
    cv::Mat nextX, nextY;
    cv::remap(mapX, nextX, backX, backY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(mapY, nextY, backX, backY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    mapX = nextX;
    mapY = nextY;
    cv::Mat frame;
    cv::remap(io::toMatF(base), frame, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    seq.frames.push_back(io::fromMatF(frame));
  }
  return seq;
}

FaceRegions megamindRegions() {
  FaceRegions r;
  r[RegionId::Face] = {{100, 100}, {255, 100}, {250, 290}, {105, 290}};
  r[RegionId::EyeRight] = {{122, 163}, {172, 163}, {172, 188}, {122, 188}};
  r[RegionId::EyeLeft] = {{183, 163}, {238, 163}, {238, 188}, {183, 188}};
  r[RegionId::BrowRight] = {{120, 146}, {145, 140}, {172, 144}, {172, 156}, {145, 152}, {120, 158}};
  r[RegionId::BrowLeft] = {{183, 144}, {210, 139}, {240, 145}, {240, 157}, {210, 151}, {183, 156}};
  r[RegionId::Mouth] = {{145, 228}, {170, 222}, {198, 228}, {198, 240}, {172, 252}, {145, 240}};
  return r;
}

std::vector<RegionStep> heldExpression(int neutral, int active, int hold, void (*expression)(RegionStep&)) {
  std::vector<RegionStep> steps(neutral + active + hold);
  for (int t = 0; t < static_cast<int>(steps.size()); ++t) {
    steps[t].face.a = {0.2, 0.0, -0.001, -0.1, 0.001, 0.0};
    if (t >= neutral && t < neutral + active) expression(steps[t]);
  }
  return steps;
}

std::vector<RegionStep> expressionScript(int steps) {
  std::vector<RegionStep> script(steps);
  for (int t = 0; t < steps; ++t) {
    RegionStep& s = script[t];
    const double phase = 2.0 * M_PI * t / steps;
    // Head: drift, a slow nod and turn (rotation ~0.15°/frame), a touch of depth.
    const double rot = 0.0026 * std::sin(phase);
    s.face.a = {0.30 * std::cos(phase), 0.001 * std::sin(2 * phase), -rot, -0.15 + 0.2 * std::sin(phase), rot,
                0.001 * std::sin(2 * phase)};
    s.face.p0 = 2e-6 * std::cos(phase);
    s.face.p1 = -1e-6 * std::sin(phase);
    auto window = [&](int from, int to) { return t >= from && t < to ? 1.0 : 0.0; };
    // Brows up (frames 5-20) and back down (30-45), stretching slightly as they rise.
    const double brow = -0.15 * window(5, 20) + 0.15 * window(30, 45);
    for (RegionId id : {RegionId::BrowLeft, RegionId::BrowRight}) {
      MotionParams& b = s.own[static_cast<int>(id)];
      b.a[3] = brow;
      b.a[5] = -0.004 * brow / 0.15;
      b.c = 1e-4 * brow / 0.15;
    }
    // Eyes close (40-48) and open (50-58): vertical compression, then back.
    const double lid = -0.03 * window(40, 48) + 0.03 * window(50, 58);
    for (RegionId id : {RegionId::EyeLeft, RegionId::EyeRight}) s.own[static_cast<int>(id)].a[5] = lid;
    // Mouth: smiles (10-25: corners up, wider), then opens (30-40) and closes (45-55).
    MotionParams& m = s.own[static_cast<int>(RegionId::Mouth)];
    m.a[1] = 0.004 * window(10, 25);
    m.c = -2.5e-4 * window(10, 25);
    m.a[5] = 0.012 * window(30, 40) - 0.012 * window(45, 55);
  }
  return script;
}

}  // namespace facsimile::testing
