#include "flow/synthetic.h"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/error.h"
#include "io/mat_convert.h"

namespace facsimile::flow {

Motion Motion::translation(double dx, double dy) { return affine(1, 0, 0, 1, dx, dy, 0, 0); }

Motion Motion::affine(double a11, double a12, double a21, double a22, double tx, double ty, double cx, double cy) {
  return planar(a11, a12, a21, a22, tx, ty, 0, 0, cx, cy);
}

Motion Motion::planar(double a11, double a12, double a21, double a22, double tx, double ty, double p0, double p1,
                      double cx, double cy) {
  // In centred coordinates c = x - (cx,cy): c' = (A c + t) / (1 + p·c); then uncentre.
  const cv::Matx33d toCentre(1, 0, -cx, 0, 1, -cy, 0, 0, 1);
  const cv::Matx33d fromCentre(1, 0, cx, 0, 1, cy, 0, 0, 1);
  const cv::Matx33d centred(a11, a12, tx, a21, a22, ty, p0, p1, 1);
  const cv::Matx33d m = fromCentre * centred * toCentre;
  Motion motion;
  for (int i = 0; i < 9; ++i) motion.h[i] = m.val[i] / m.val[8];
  return motion;
}

std::string Motion::describe() const {
  std::ostringstream s;
  s << "H=[" << h[0] << " " << h[1] << " " << h[2] << "; " << h[3] << " " << h[4] << " " << h[5] << "; " << h[6]
    << " " << h[7] << " " << h[8] << "]";
  return s.str();
}

WarpedPair warpPair(const ImageF& frame1, const Motion& motion) {
  if (frame1.channels != 1) throw Error("warpPair needs a grey image");
  const cv::Matx33d forward(motion.h.data());
  const cv::Matx33d inverse = forward.inv();
  const int w = frame1.width, h = frame1.height;
  cv::Mat mapX(h, w, CV_32F), mapY(h, w, CV_32F);
  ImageF truth(w, h, 2);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const cv::Vec3d back = inverse * cv::Vec3d(x, y, 1);
      mapX.at<float>(y, x) = static_cast<float>(back[0] / back[2]);
      mapY.at<float>(y, x) = static_cast<float>(back[1] / back[2]);
      const cv::Vec3d fwd = forward * cv::Vec3d(x, y, 1);
      truth.at(x, y, 0) = static_cast<float>(fwd[0] / fwd[2] - x);
      truth.at(x, y, 1) = static_cast<float>(fwd[1] / fwd[2] - y);
    }
  }
  cv::Mat warped;
  cv::remap(io::toMatF(frame1), warped, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return {frame1, io::fromMatF(warped), truth};
}

ImageF makeTexture(int width, int height, uint32_t seed) {
  if (width <= 0 || height <= 0) throw InputError("texture size must be positive");
  cv::RNG rng(seed);
  cv::Mat sum = cv::Mat::zeros(height, width, CV_32F);
  // Octaves of smooth noise, coarse ones stronger: texture at every scale the
  // pyramid looks at, like skin, hair and background in a real frame.
  for (int cell = 64; cell >= 2; cell /= 2) {
    cv::Mat coarse(height / cell + 2, width / cell + 2, CV_32F);
    rng.fill(coarse, cv::RNG::UNIFORM, -1.0, 1.0);
    cv::Mat up;
    cv::resize(coarse, up, cv::Size(coarse.cols * cell, coarse.rows * cell), 0, 0, cv::INTER_CUBIC);
    sum += up(cv::Rect(0, 0, width, height)) * (std::sqrt(static_cast<float>(cell)) * 0.25f);
  }
  // A few soft-edged ellipses: edges with long straight-ish contours (the aperture problem).
  cv::Mat shapes = cv::Mat::zeros(height, width, CV_32F);
  for (int i = 0; i < 6; ++i) {
    const cv::Point centre(rng.uniform(0, width), rng.uniform(0, height));
    const cv::Size axes(rng.uniform(width / 16 + 2, width / 4 + 3), rng.uniform(height / 16 + 2, height / 4 + 3));
    cv::ellipse(shapes, centre, axes, rng.uniform(0.0, 180.0), 0, 360, cv::Scalar(rng.uniform(-1.5, 1.5)), -1,
                cv::LINE_AA);
  }
  cv::GaussianBlur(shapes, shapes, cv::Size(0, 0), 1.5);
  sum += shapes;
  cv::normalize(sum, sum, 20.0, 235.0, cv::NORM_MINMAX);
  return io::fromMatF(sum);
}

}  // namespace facsimile::flow
