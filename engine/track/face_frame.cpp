#include "track/face_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace facsimile::track {

namespace {

// The working image's pad that must stay clear: the flow's margin and the motion
// until a re-anchoring.
constexpr double kInnerPad = flow::kRoiMargin + motion::RegionTracker::kReanchorDistance;

}  // namespace

flow::Box regionsBox(const motion::FaceRegions& regions) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  flow::Box box{inf, inf, -inf, -inf};
  for (const auto& outline : regions.outlines)
    for (const motion::Point& p : outline) {
      box.minX = std::min(box.minX, p.x), box.minY = std::min(box.minY, p.y);
      box.maxX = std::max(box.maxX, p.x), box.maxY = std::max(box.maxY, p.y);
    }
  return box;
}

cv::Size faceFrameSize() {
  // A face quad is about 0.9 of its height wide; its box is taken as square.
  const int side = static_cast<int>(std::lround(kCanonicalFaceHeight + 2.0 * kFramePad));
  return {side, side};
}

FaceFrame FaceFrame::around(const motion::FaceRegions& regions, int width, int height) {
  FaceFrame f;
  f.size_ = faceFrameSize();
  f.inputWidth_ = width;
  f.inputHeight_ = height;
  const double faceHeight = std::max(motion::quadHeight(regions[motion::RegionId::Face]), 1.0);
  const double scale = kCanonicalFaceHeight / faceHeight;
  const int cropWidth = std::max(1, static_cast<int>(std::lround(f.size_.width / scale)));
  const int cropHeight = std::max(1, static_cast<int>(std::lround(f.size_.height / scale)));
  const flow::Box b = regionsBox(regions);
  const double cx = 0.5 * (b.minX + b.maxX) + 0.5, cy = 0.5 * (b.minY + b.maxY) + 0.5;  // pixel edges
  f.crop_ = {static_cast<int>(std::lround(cx - 0.5 * cropWidth)), static_cast<int>(std::lround(cy - 0.5 * cropHeight)),
             cropWidth, cropHeight};
  f.scaleX_ = static_cast<double>(f.size_.width) / cropWidth;
  f.scaleY_ = static_cast<double>(f.size_.height) / cropHeight;
  return f;
}

motion::Point FaceFrame::toFace(const motion::Point& p) const {
  return {(p.x - crop_.x + 0.5) * scaleX_ - 0.5, (p.y - crop_.y + 0.5) * scaleY_ - 0.5};
}

motion::Point FaceFrame::toInput(const motion::Point& p) const {
  return {(p.x + 0.5) / scaleX_ - 0.5 + crop_.x, (p.y + 0.5) / scaleY_ - 0.5 + crop_.y};
}

motion::FaceRegions FaceFrame::toFace(const motion::FaceRegions& regions) const {
  motion::FaceRegions out = regions;
  for (auto& outline : out.outlines)
    for (motion::Point& p : outline) p = toFace(p);
  return out;
}

motion::FaceRegions FaceFrame::toInput(const motion::FaceRegions& regions) const {
  motion::FaceRegions out = regions;
  for (auto& outline : out.outlines)
    for (motion::Point& p : outline) p = toInput(p);
  return out;
}

motion::RegionFits FaceFrame::toInput(const motion::RegionFits& fits) const {
  // In region-centred coordinates x_f = sx·x, y_f = sy·y and (u_f, v_f) = (sx·u, sy·v):
  //   u = a0/sx + a1·x + a2·(sy/sx)·y + p0·sx·x² + p1·sy·x·y
  //   v = a3/sy + a4·(sx/sy)·x + a5·y + p0·sx·x·y + p1·sy·y² + c·(sx²/sy)·x²
  const double sx = scaleX_, sy = scaleY_;
  motion::RegionFits out = fits;
  for (motion::FitResult& fit : out.fits) {
    motion::MotionParams& p = fit.params;
    p.a[0] /= sx;
    p.a[2] *= sy / sx;
    p.a[3] /= sy;
    p.a[4] *= sx / sy;
    p.p0 *= sx;
    p.p1 *= sy;
    p.c *= sx * sx / sy;
    fit.rmse /= std::sqrt(sx * sy);
  }
  for (motion::Point& c : out.centres) c = toInput(c);
  return out;
}

void FaceFrame::flowToInput(const ImageF& flow, ImageF& out) const {
  out = ImageF(inputWidth_, inputHeight_, 2, std::numeric_limits<float>::quiet_NaN());
  const cv::Rect inside = crop_ & cv::Rect(0, 0, inputWidth_, inputHeight_);
  for (int y = inside.y; y < inside.y + inside.height; ++y)
    for (int x = inside.x; x < inside.x + inside.width; ++x) {
      const motion::Point q = toFace(motion::Point{static_cast<double>(x), static_cast<double>(y)});
      const int fx = static_cast<int>(std::lround(q.x)), fy = static_cast<int>(std::lround(q.y));
      if (fx < 0 || fy < 0 || fx >= flow.width || fy >= flow.height) continue;
      out.at(x, y, 0) = static_cast<float>(flow.at(fx, fy, 0) / scaleX_);
      out.at(x, y, 1) = static_cast<float>(flow.at(fx, fy, 1) / scaleY_);
    }
}

void FaceFrame::resample(const ImageF& gray, ImageF& out, cv::Mat& scratch) const {
  if (out.width != size_.width || out.height != size_.height || out.channels != 1)
    out = ImageF(size_.width, size_.height, 1);
  const cv::Mat input(gray.height, gray.width, CV_32F, const_cast<float*>(gray.data.data()));
  cv::Mat target(out.height, out.width, CV_32F, out.data.data());
  const cv::Rect inside = crop_ & cv::Rect(0, 0, gray.width, gray.height);
  const double reduction = 1.0 / std::min(scaleX_, scaleY_);
  if (reduction > 1.0 && reduction < 2.0 && inside == crop_) {
    // A mild reduction of a crop inside the input: the area filter in one pass.
    cv::resize(input(crop_), target, size_, 0, 0, cv::INTER_AREA);
    return;
  }
  // Otherwise in two steps, neither of which copies the crop: an area reduction by
  // the whole factor k (each pixel the mean of k×k input pixels, centred at
  // k·i + (k-1)/2), then the bilinear rest (a reduction under 2, or an enlargement)
  // with the input's edge repeated past it.
  const int k = std::max(1, static_cast<int>(std::floor(reduction)));
  cv::Mat source = input;
  cv::Point2d origin(0.0, 0.0);  // where the source's pixel (0, 0) is centred, in input pixels
  double step = 1.0;            // input pixels per source pixel
  if (k > 1) {
    // The part of the input the frame covers (whole blocks of k), reduced.
    const cv::Rect blocks = inside.area() > 0 ? inside : cv::Rect(0, 0, gray.width, gray.height);
    const int x0 = blocks.x, y0 = blocks.y;
    const int w = std::max(1, blocks.width / k), h = std::max(1, blocks.height / k);
    const cv::Rect taken(x0, y0, std::min(w * k, gray.width - x0), std::min(h * k, gray.height - y0));
    cv::resize(input(taken), scratch, cv::Size(std::max(1, taken.width / k), std::max(1, taken.height / k)), 0, 0,
               cv::INTER_AREA);
    source = scratch;
    origin = {x0 + 0.5 * (k - 1), y0 + 0.5 * (k - 1)};
    step = k;
  }
  // Output pixel q samples the input at (q + 0.5)/scale - 0.5 + crop origin, i.e.
  // the source at that less `origin`, over `step`.
  const cv::Matx23d toSource((1.0 / scaleX_) / step, 0.0, ((0.5 / scaleX_) - 0.5 + crop_.x - origin.x) / step, 0.0,
                             (1.0 / scaleY_) / step, ((0.5 / scaleY_) - 0.5 + crop_.y - origin.y) / step);
  cv::warpAffine(source, target, toSource, size_, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
}

bool FaceFrame::holds(const motion::FaceRegions& regions) const {
  const flow::Box b = regionsBox(regions);
  if (!(b.minX >= kInnerPad && b.minY >= kInnerPad && b.maxX <= size_.width - 1 - kInnerPad &&
        b.maxY <= size_.height - 1 - kInnerPad))
    return false;
  const double height = motion::quadHeight(regions[motion::RegionId::Face]);
  return height <= kCanonicalFaceHeight * kScaleTolerance && height >= kCanonicalFaceHeight / kScaleTolerance;
}

}  // namespace facsimile::track
