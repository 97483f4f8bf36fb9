#include "track/face_from_frame.h"

#include <string>

#include "face/action_units.h"
#include "face/generic_face.h"
#include "fit/landmark_map.h"
#include "fit/photo_fit.h"
#include "io/color_image.h"
#include "track/face_photo.h"
#include "track/fit_points_from_regions.h"

namespace facsimile::track {

fit::FaceAssets faceFromFrame(const cv::Mat& colour, const motion::FaceRegions& regions, int frame,
                              const motion::Landmarks* landmarks) {
  const std::string name = "frame " + std::to_string(frame);
  const face::FaceMesh& generic = face::genericFace();
  fit::FittingPoints points;
  if (landmarks) {
    fit::IbugPoints ibug;
    for (size_t i = 0; i < ibug.size(); ++i)
      ibug[i] = {static_cast<float>((*landmarks)[i].x), static_cast<float>((*landmarks)[i].y)};
    points = fit::fittingPointsFromIbug(ibug);
  } else {
    points = fittingPointsFromRegions(regions, generic);
  }
  const cv::Mat photo = facePhoto(colour, points);
  fit::PhotoFit fitted = fit::fitToPhoto(generic, points, io::fromMat(photo), name);
  fit::FaceAssets face;
  face.basis = face::buildAuBasis(fitted.mesh);
  face.mesh = std::move(fitted.mesh);
  face.texture = std::move(fitted.texture);
  face.description = "the generic face fitted to " + name +
                     (landmarks ? " (points from its 68 landmarks)" : " (points placed from its tracked regions)");
  return face;
}

}  // namespace facsimile::track
