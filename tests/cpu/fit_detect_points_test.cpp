// The 39 points from the Haar cascades (fit/detect_points.h) on a real face —
// Megamind.avi from opencv-doc, the video the tracking tests use — and the refusal
// when there is no face.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "cpu/fit_test_face.h"
#include "fit/detect_points.h"
#include "fit/photo_fit.h"

namespace facsimile::fit {
namespace {

ImageRGBA megamindColour(int index) {
  cv::VideoCapture video(std::string(FACSIMILE_TEST_IMAGES) + "/Megamind.avi");
  if (!video.isOpened()) throw std::runtime_error("cannot open Megamind.avi: install opencv-doc (scripts/setup.sh)");
  video.set(cv::CAP_PROP_POS_FRAMES, index);
  cv::Mat bgr, rgba;
  if (!video.read(bgr)) throw std::runtime_error("cannot read Megamind.avi");
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  ImageRGBA image(rgba.cols, rgba.rows);
  for (int y = 0; y < rgba.rows; ++y) std::memcpy(image.at(0, y), rgba.ptr(y), rgba.cols * 4);
  return image;
}

glm::vec2 at(const FittingPoints& f, std::string_view name) { return f[fittingIndex(name)]; }

TEST(FitDetectPoints, PlacesTheGenericProportionsInTheDetectedFace) {
  const face::FaceMesh generic = testing::testFace();
  const ImageRGBA photo = megamindColour(10);  // the cascades find face, eyes and mouth here
  const DetectedPoints d = detectFittingPoints(photo, generic, "Megamind.avi");
  std::printf("face box %d,%d %dx%d, eyes %s, mouth %s\n", d.faceX, d.faceY, d.faceWidth, d.faceHeight,
              d.eyesFound ? "found" : "from proportions", d.mouthFound ? "found" : "from proportions");
  ASSERT_GT(d.faceWidth, 60);
  const float x0 = d.faceX - 0.25f * d.faceWidth, x1 = d.faceX + 1.25f * d.faceWidth;
  const float y0 = d.faceY - 0.25f * d.faceHeight, y1 = d.faceY + 1.3f * d.faceHeight;
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    EXPECT_GT(d.points[i].x, x0) << face::kFittingPoints[i];
    EXPECT_LT(d.points[i].x, x1) << face::kFittingPoints[i];
    EXPECT_GT(d.points[i].y, y0) << face::kFittingPoints[i];
    EXPECT_LT(d.points[i].y, y1) << face::kFittingPoints[i];
  }
  // The subject's right eye on the image's left; brows over eyes over nose over mouth.
  EXPECT_LT(at(d.points, "eye_right_outer").x, at(d.points, "eye_left_outer").x);
  EXPECT_LT(at(d.points, "brow_left_middle").y, at(d.points, "eye_left_top").y);
  EXPECT_LT(at(d.points, "eye_left_bottom").y, at(d.points, "nose_tip").y);
  EXPECT_LT(at(d.points, "nose_base").y, at(d.points, "upper_lip_outer").y);
  EXPECT_LT(at(d.points, "lower_lip_outer").y, at(d.points, "contour_06").y);
  // And they fit. The generic proportions alone would give an affine fit with no
  // residual; with an upper lid moved onto the photo's (the left one here, 1.9 px
  // up) the map is no longer exact, and at most the inner lips' gap, which the fit
  // keeps at the generic's, is set back.
  const PhotoFit fit = fitToPhoto(generic, d.points, photo, "Megamind.avi");
  EXPECT_LE(fit.repairs, 1);
}

TEST(FitDetectPoints, TheUpperLidsMoveOntoThePhotosEyes) {
  // Skin, and in each carried eye's place a dark band (lashes and iris) from 3 px
  // under the carried upper lid to the carried lower one: each upper lid moves down
  // onto the band's edge, the lower lids stay. A band far off, or none, moves nothing.
  FittingPoints points{};
  const auto place = [&](const std::string& eye, float x, float top, float bottom) {
    points[fittingIndex(eye + "_inner")] = {x - 12.0f, 0.5f * (top + bottom)};
    points[fittingIndex(eye + "_outer")] = {x + 12.0f, 0.5f * (top + bottom)};
    points[fittingIndex(eye + "_top")] = {x, top};
    points[fittingIndex(eye + "_bottom")] = {x, bottom};
  };
  place("eye_right", 60.0f, 50.0f, 60.0f);
  place("eye_left", 140.0f, 50.0f, 60.0f);
  const auto photo = [](int bandTop, int bandBottom) {
    ImageRGBA image(200, 120, 180, 150, 130);
    for (int y = bandTop; y < bandBottom; ++y)
      for (int x = 0; x < 200; ++x) {
        uint8_t* p = image.at(x, y);
        p[0] = 40, p[1] = 30, p[2] = 30;
      }
    return image;
  };
  FittingPoints fitted = points;
  fitUpperLids(photo(53, 60), fitted);
  for (const std::string eye : {"eye_right", "eye_left"}) {
    SCOPED_TRACE(eye);
    EXPECT_NEAR(at(fitted, eye + "_top").y, 53.0f, 0.6f);  // the edge lies between rows 52 and 53
    EXPECT_EQ(at(fitted, eye + "_bottom").y, 60.0f);
    EXPECT_EQ(at(fitted, eye + "_top").x, 60.0f + (eye == "eye_left" ? 80.0f : 0.0f));
  }
  for (const auto& [top, bottom] : {std::pair{5, 12}, std::pair{0, 0}}) {
    FittingPoints unmoved = points;
    fitUpperLids(photo(top, bottom), unmoved);
    EXPECT_EQ(at(unmoved, "eye_right_top").y, 50.0f) << "band " << top << "-" << bottom;
    EXPECT_EQ(at(unmoved, "eye_left_top").y, 50.0f) << "band " << top << "-" << bottom;
  }
}

TEST(FitDetectPoints, NoFaceIsAnInputError) {
  ImageRGBA flat(320, 240, 120, 110, 100);
  try {
    (void)detectFittingPoints(flat, testing::testFace(), "wall.png");
    ADD_FAILURE() << "found a face in a flat image";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "'wall.png': no face found; give its points with --points F.pts");
  }
}

}  // namespace
}  // namespace facsimile::fit
