#include "fit/photo_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "face/feature_points.h"
#include "face/generic_face.h"
#include "fit/thin_plate_spline.h"

namespace facsimile::fit {

namespace {

constexpr int kCount = face::kFittingPointCount;
// Below this many pixels between the eyes' centres there is no face to take a
// texture from (the cascades' smallest face is ~24 px wide, its eyes ~10 px apart).
constexpr double kMinEyeDistance = 8.0;

glm::dvec2 xy(const glm::vec3& p) { return {p.x, p.y}; }

// The generic's 39 fitting points, checked to be the first features in order.
std::vector<glm::dvec2> genericPoints(const face::FaceMesh& generic) {
  if (generic.features.size() < static_cast<size_t>(kCount))
    throw Error("fit: the face mesh has " + std::to_string(generic.features.size()) + " feature points, expected the 39 fitting points first");
  std::vector<glm::dvec2> points(kCount);
  for (int i = 0; i < kCount; ++i) {
    const face::FeaturePoint& f = generic.features[i];
    if (f.name != face::kFittingPoints[i])
      throw Error("fit: feature " + std::to_string(i) + " of the face mesh is '" + f.name + "', expected '" +
                  std::string(face::kFittingPoints[i]) + "'");
    if (f.vertex >= generic.vertexCount()) throw Error("fit: feature '" + f.name + "' names a vertex the mesh does not have");
    points[i] = xy(generic.positions[f.vertex]);
  }
  return points;
}

glm::dvec2 eyeCentre(const std::vector<glm::dvec2>& p, std::string_view side) {
  const std::string s(side);
  return 0.25 * (p[fittingIndex("eye_" + s + "_inner")] + p[fittingIndex("eye_" + s + "_outer")] +
                 p[fittingIndex("eye_" + s + "_top")] + p[fittingIndex("eye_" + s + "_bottom")]);
}

// Step 3: an upper partner below its lower one (y up) would fold the lid or lip.
// Lids may close to touching (an eye shut in the photo). The inner lips keep at
// least the generic's resting opening: they are control points a hair's breadth
// apart, so with less the spline's gradient between them is steep enough to cross
// the lip rows beside them (measured: 11 crossed vertex pairs in 101 noisy fits).
int repairOrder(std::vector<glm::dvec2>& targets, const std::vector<glm::dvec2>& model) {
  int repairs = 0;
  for (const auto& [upper, lower, keep] : {std::tuple{"eye_right_top", "eye_right_bottom", false},
                                           std::tuple{"eye_left_top", "eye_left_bottom", false},
                                           std::tuple{"upper_lip_inner", "lower_lip_inner", true}}) {
    const int ui = fittingIndex(upper), li = fittingIndex(lower);
    const double gap = keep ? std::max(0.0, model[ui].y - model[li].y) : 0.0;
    glm::dvec2& u = targets[ui];
    glm::dvec2& l = targets[li];
    if (u.y - l.y < 0.999 * gap) {  // not for the rounding of a fit that keeps the generic's own gap
      const double mid = 0.5 * (u.y + l.y);
      u.y = mid + 0.5 * gap;
      l.y = mid - 0.5 * gap;
      ++repairs;
    }
  }
  return repairs;
}

}  // namespace

double Affine2::meanScale() const { return std::sqrt(std::abs(det())); }

Affine2 Affine2::inverse() const {
  const double d = det();
  if (d == 0.0 || !std::isfinite(d)) throw Error("fit: the affine map is singular");
  Affine2 r;
  r.m[0] = m[4] / d;
  r.m[1] = -m[1] / d;
  r.m[3] = -m[3] / d;
  r.m[4] = m[0] / d;
  r.m[2] = -(r.m[0] * m[2] + r.m[1] * m[5]);
  r.m[5] = -(r.m[3] * m[2] + r.m[4] * m[5]);
  return r;
}

Affine2 fitAffine(const std::vector<glm::dvec2>& from, const std::vector<glm::dvec2>& to) {
  const int n = static_cast<int>(from.size());
  if (n < 3 || to.size() != from.size()) throw Error("fit: an affine map needs three or more point pairs");
  Eigen::MatrixXd a(n, 3);
  Eigen::MatrixXd b(n, 2);
  for (int i = 0; i < n; ++i) {
    a.row(i) << from[i].x, from[i].y, 1.0;
    b.row(i) << to[i].x, to[i].y;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 3) throw Error("fit: the points lie on one line, no affine map fits them");
  const Eigen::MatrixXd x = qr.solve(b);
  Affine2 r;
  for (int k = 0; k < 3; ++k) r.m[k] = x(k, 0), r.m[3 + k] = x(k, 1);
  return r;
}

Affine2 fitSimilarity(const std::vector<glm::dvec2>& from, const std::vector<glm::dvec2>& to, bool flip) {
  // With y mirrored first, x' = a x - b y + tx, y' = b x + a y + ty is linear in a, b, tx, ty.
  const int n = static_cast<int>(from.size());
  if (n < 2 || to.size() != from.size()) throw Error("fit: a similarity needs two or more point pairs");
  Eigen::MatrixXd a(2 * n, 4);
  Eigen::VectorXd b(2 * n);
  for (int i = 0; i < n; ++i) {
    const double x = from[i].x, y = flip ? -from[i].y : from[i].y;
    a.row(2 * i) << x, -y, 1.0, 0.0;
    a.row(2 * i + 1) << y, x, 0.0, 1.0;
    b(2 * i) = to[i].x;
    b(2 * i + 1) = to[i].y;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 4) throw Error("fit: the points coincide, no similarity fits them");
  const Eigen::Vector4d s = qr.solve(b);
  Affine2 r;
  const double sy = flip ? -1.0 : 1.0;  // the mirror folded back into the y column
  r.m[0] = s(0), r.m[1] = -s(1) * sy, r.m[2] = s(2);
  r.m[3] = s(1), r.m[4] = s(0) * sy, r.m[5] = s(3);
  return r;
}

ContourFractions contourFractions(const face::FaceMesh& generic) {
  const std::vector<glm::dvec2> p = genericPoints(generic);
  ContourFractions f{};
  double total = 0.0;
  std::array<double, kContourPointCount> along{};
  for (int k = 1; k < kContourPointCount; ++k) along[k] = total += glm::length(p[k] - p[k - 1]);
  if (total <= 0.0) return evenContourFractions();
  for (int k = 0; k < kContourPointCount; ++k) f[k] = static_cast<float>(along[k] / total);
  return f;
}

PhotoFit fitToPhoto(const face::FaceMesh& generic, const FittingPoints& points, const ImageRGBA& photo,
                    const std::string& photoName) {
  if (photo.empty()) throw InputError("'" + photoName + "': the photo is empty");
  const std::vector<glm::dvec2> model = genericPoints(generic);
  std::vector<glm::dvec2> image(kCount);
  int outside = 0;
  for (int i = 0; i < kCount; ++i) {
    image[i] = {points[i].x, points[i].y};
    if (!std::isfinite(image[i].x) || !std::isfinite(image[i].y))
      throw InputError("'" + photoName + "': fitting point '" + std::string(face::kFittingPoints[i]) + "' is not finite");
    if (image[i].x < 0 || image[i].y < 0 || image[i].x >= photo.width || image[i].y >= photo.height) ++outside;
  }
  if (2 * outside > kCount)
    throw InputError("'" + photoName + "': " + std::to_string(outside) + " of the 39 points lie outside the " +
                     std::to_string(photo.width) + "x" + std::to_string(photo.height) + " photo (points for another image?)");
  const double eyes = glm::length(eyeCentre(image, "left") - eyeCentre(image, "right"));
  if (eyes < kMinEyeDistance)
    throw InputError("'" + photoName + "': the eyes are " + std::to_string(eyes) + " px apart; a face needs " +
                     std::to_string(kMinEyeDistance) + " or more to be fitted");

  PhotoFit fit;
  fit.affine = fitAffine(model, image);
  // Face y is up, image y down: a face seen the right way round has det < 0.
  if (fit.affine.det() >= 0.0)
    throw InputError("'" + photoName + "': the points are mirrored (the subject's left and right swapped; iBUG numbers the subject's right side, the image's left, first)");
  const Affine2 toModel = fit.affine.inverse();

  std::vector<glm::dvec2> targets(kCount), offsets(kCount);
  for (int i = 0; i < kCount; ++i) targets[i] = toModel.apply(image[i]);
  fit.repairs = repairOrder(targets, model);
  for (int i = 0; i < kCount; ++i) {
    offsets[i] = targets[i] - model[i];
    const glm::dvec2 placed = fit.affine.apply(targets[i]);
    fit.points[i] = {static_cast<float>(placed.x), static_cast<float>(placed.y)};
    image[i] = placed;
  }
  const ThinPlateSpline spline(model, offsets);

  const size_t n = generic.vertexCount();
  fit.imagePositions.resize(n);
  std::vector<glm::dvec2> moved(n);
  for (size_t v = 0; v < n; ++v) {
    const glm::dvec2 p = xy(generic.positions[v]);
    moved[v] = p + spline(p);
  }
  // The fitting points land exactly, not to the solve's rounding.
  for (int i = 0; i < kCount; ++i) moved[generic.features[i].vertex] = targets[i];

  fit.similarity = fitSimilarity(model, image, /*flip=*/true);
  const Affine2 back = fit.similarity.inverse();
  const double depth = fit.affine.meanScale() / fit.similarity.meanScale();
  fit.mesh = generic;
  const double w = photo.width, h = photo.height;
  for (size_t v = 0; v < n; ++v) {
    const glm::dvec2 q = fit.affine.apply(moved[v]);
    fit.imagePositions[v] = q;
    const glm::dvec2 f = back.apply(q);
    fit.mesh.positions[v] = {static_cast<float>(f.x), static_cast<float>(f.y), static_cast<float>(generic.positions[v].z * depth)};
    // Pixel centres sit at integer coordinates; a vertex off the photo takes its edge.
    // The eyeball under the lids takes its colour from inside the opening, as on the
    // generic face (face::texturePoint): the photo shows lids there.
    glm::dvec2 t = q;
    if (generic.parts[v] == face::Part::Eyeball) {
      const glm::dvec2 p = face::texturePoint(generic, v);
      t = fit.affine.apply(p + spline(p));
    }
    fit.mesh.uvs[v] = {static_cast<float>(std::clamp((t.x + 0.5) / w, 0.0, 1.0)),
                       static_cast<float>(std::clamp((t.y + 0.5) / h, 0.0, 1.0))};
  }
  fit.texture = photo;
  return fit;
}

}  // namespace facsimile::fit
