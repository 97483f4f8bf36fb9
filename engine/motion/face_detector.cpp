#include "motion/face_detector.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/image_reduce.h"
#include "motion/anthropometric.h"
#include "motion/brow_finder.h"
#include "motion/lip_finder.h"

namespace facsimile::motion {

namespace {

// Where Debian's opencv-data puts the cascades.
constexpr const char* kCascades = "/usr/share/opencv4/haarcascades/";

void load(cv::CascadeClassifier& cascade, const char* file) {
  const std::string path = std::string(kCascades) + file;
  if (!cascade.load(path))
    throw InputError("--init auto: cannot load the cascade '" + path + "' (apt-get install opencv-data)");
}

cv::Rect largest(const std::vector<cv::Rect>& boxes) {
  return *std::max_element(boxes.begin(), boxes.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
}

void clampInto(FaceRegions& regions, int width, int height) {
  for (auto& outline : regions.outlines)
    for (Point& p : outline) {
      p.x = std::clamp(p.x, 0.0, width - 1.0);
      p.y = std::clamp(p.y, 0.0, height - 1.0);
    }
}

}  // namespace

FaceDetector::FaceDetector() {
  load(face_, "haarcascade_frontalface_default.xml");
  load(eye_, "haarcascade_eye.xml");
  load(mouth_, "haarcascade_smile.xml");
}

bool FaceDetector::detect(const cv::Mat& frame, Detection& out) {
  if (frame.rows <= kSearchHeight) return detectAtSize(frame, out);
  const double scale = static_cast<double>(kSearchHeight) / frame.rows;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(frame.cols * scale))), kSearchHeight);
  io::reduceImage(frame, reduced_, size, scratch_);
  if (!detectAtSize(reduced_, out)) return false;
  // Back to the frame's pixels (pixel centres: x = (x' + 0.5)/s - 0.5, per axis).
  const double sx = static_cast<double>(size.width) / frame.cols, sy = static_cast<double>(size.height) / frame.rows;
  for (auto& outline : out.regions.outlines)
    for (Point& p : outline) p = {(p.x + 0.5) / sx - 0.5, (p.y + 0.5) / sy - 0.5};
  out.face = cv::Rect(static_cast<int>(std::lround(out.face.x / sx)), static_cast<int>(std::lround(out.face.y / sy)),
                      static_cast<int>(std::lround(out.face.width / sx)),
                      static_cast<int>(std::lround(out.face.height / sy)));
  clampInto(out.regions, frame.cols, frame.rows);
  return true;
}

std::optional<std::pair<cv::Rect, cv::Rect>> FaceDetector::findEyes(const cv::Mat& gray, const cv::Rect& face,
                                                                     const cv::Rect& band) {
  std::vector<cv::Rect> eyes;
  const int minEye = std::max(8, face.width / 10);
  eye_.detectMultiScale(gray(band), eyes, 1.1, 3, 0, cv::Size(minEye, minEye), cv::Size(face.width / 2, face.width / 2));
  const double mid = face.x + face.width / 2.0;
  int left = -1, right = -1;  // the subject's left eye is on the image's right
  for (int i = 0; i < static_cast<int>(eyes.size()); ++i) {
    eyes[i] += band.tl();
    int& side = eyes[i].x + eyes[i].width / 2.0 > mid ? left : right;
    if (side < 0 || eyes[i].area() > eyes[side].area()) side = i;
  }
  if (left < 0 || right < 0) return {};
  return std::pair{eyes[left], eyes[right]};
}

bool FaceDetector::detectAtSize(const cv::Mat& frame, Detection& out) {
  cv::Mat gray;  // a copy: equalising must not touch the caller's frame
  if (frame.channels() == 4) cv::cvtColor(frame, gray, cv::COLOR_BGRA2GRAY);
  else if (frame.channels() == 3) cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
  else frame.copyTo(gray);
  cv::equalizeHist(gray, gray);
  std::vector<cv::Rect> faces;
  const int minFace = std::max(24, std::min(gray.cols, gray.rows) / 8);
  face_.detectMultiScale(gray, faces, 1.1, 6, 0, cv::Size(minFace, minFace));
  if (faces.empty()) return false;
  cv::Rect f = largest(faces);
  // Eyes in the upper half of the face box, one each side of its midline.
  auto eyes = findEyes(gray, f, cv::Rect(f.x, f.y + f.height / 5, f.width, f.height * 7 / 20));
  if (!eyes) {
    // None there, but a pair level with each other further down, to half a box under
    // it: the cascade has put the box on hair and forehead with the eyes at its chin
    // (Megamind.avi: a man's second track started a face too high). The box goes
    // down onto them, their middles where the upper band's would be.
    const cv::Rect lower(f.x, f.y + f.height * 11 / 20, f.width, std::min(f.height, gray.rows - (f.y + f.height * 11 / 20)));
    if (lower.height > 0)
      if (const auto low = findEyes(gray, f, lower); low && std::abs(low->first.y - low->second.y) < f.height / 10) {
        const double eyesY = 0.25 * (low->first.y * 2 + low->first.height + low->second.y * 2 + low->second.height);
        f.y = static_cast<int>(std::lround(eyesY - f.height * (0.2 + 0.35 / 2)));
        eyes = low;
      }
  }
  out = {};
  out.face = f;
  out.regions = anthropometricRegions({double(f.x), double(f.y), double(f.width), double(f.height)});
  if (eyes) {
    out.eyesFound = true;
    for (const auto& [id, browId, box] : {std::tuple{RegionId::EyeLeft, RegionId::BrowLeft, eyes->first},
                                          std::tuple{RegionId::EyeRight, RegionId::BrowRight, eyes->second}}) {
      // A cascade's eye box is square, lids to brow: the eye is its middle band.
      const double cx = box.x + box.width / 2.0, cy = box.y + box.height * 0.55;
      out.regions[id] = eyeQuad(cx, cy, box.width * 0.95, box.height * 0.45);
      out.regions[browId] = browOutline(cx, box.y + box.height * 0.12, box.width * 1.1, box.height * 0.28);
    }
  }
  // The brows on their dark bands over the eyes (brow_finder.h), wherever the eyes
  // were placed from.
  for (const auto& [browId, eyeId] : {std::pair{RegionId::BrowLeft, RegionId::EyeLeft}, std::pair{RegionId::BrowRight, RegionId::EyeRight}})
    if (const auto row = findBrowRow(gray, out.regions[browId], out.regions[eyeId], f.height))
      out.regions[browId] = browOnRow(out.regions[browId], *row);
  // The mouth on the line where the lips meet (lip_finder.h): its corners and the
  // lips' edges, not a cascade's box. Where no such line stands out, the smile
  // cascade in the lower third.
  if (const auto lips = findLips(frame, f)) {
    out.mouthFound = true;
    out.regions[RegionId::Mouth] = lipOutline(*lips);
  } else {
    const cv::Rect lower(f.x + f.width / 5, f.y + f.height * 13 / 20, f.width * 3 / 5,
                         std::min(f.height * 2 / 5, gray.rows - (f.y + f.height * 13 / 20)));
    if (lower.height > 8) {
      std::vector<cv::Rect> mouths;
      mouth_.detectMultiScale(gray(lower), mouths, 1.1, 8, 0, cv::Size(f.width / 5, f.width / 10));
      if (!mouths.empty()) {
        cv::Rect m = largest(mouths) + lower.tl();
        out.mouthFound = true;
        out.regions[RegionId::Mouth] =
            mouthOutline(m.x + m.width / 2.0, m.y + m.height / 2.0, m.width, m.height * 0.7);
      }
    }
  }
  clampInto(out.regions, gray.cols, gray.rows);
  return true;
}

}  // namespace facsimile::motion
