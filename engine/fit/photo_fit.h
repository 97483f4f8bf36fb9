// Fitting the generic face to a frontal photo (paper §3.1, DESIGN §4): a 3D affine
// transform sets the face's size and position, then the 39 fitting points are placed
// exactly on the photo's and every other vertex follows by interpolation. The photo
// becomes the texture: each vertex's texture coordinate is where it lands in it.
//
// The steps (photo_fit.cpp):
//  1. Least-squares 2D affine A from the generic's 39 points (x, y in face units, y
//     up) to the photo's (pixels, y down): six parameters, so the face's width and
//     height scale separately and the y flip is part of A. Depth is scaled by A's mean
//     scale sqrt|det|, so the face keeps its proportions front to back.
//  2. The photo's points taken back through A⁻¹ are the targets in the generic's own
//     frame; their differences from the generic points are interpolated over the
//     whole mesh by a thin-plate spline centred on the generic points
//     (fit/thin_plate_spline.h). The generic frame (rather than the photo's) keeps
//     the spline's geometry the mesh's own, whatever the photo's size.
//  3. Before that, targets that would fold the face are refused or repaired: an
//     upper lid below its lower one is moved to their mean height (touching, not
//     crossed); the inner lips keep at least the generic's resting opening (see
//     repairOrder); a mirrored markup (left and right swapped) or a face too small
//     to fit is refused.
//  4. The personalised mesh goes back to face units through the inverse of the best
//     similarity (scale, roll, shift, y flip) of A, not A itself: the renderer's
//     camera frames it as it frames the generic face, and the person's own width to
//     height ratio stays in the shape.
#pragma once

#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/image_rgba.h"
#include "face/face_mesh.h"
#include "fit/landmark_map.h"

namespace facsimile::fit {

// x' = m[0] x + m[1] y + m[2],  y' = m[3] x + m[4] y + m[5]
struct Affine2 {
  double m[6] = {1, 0, 0, 0, 1, 0};
  [[nodiscard]] glm::dvec2 apply(glm::dvec2 p) const { return {m[0] * p.x + m[1] * p.y + m[2], m[3] * p.x + m[4] * p.y + m[5]}; }
  [[nodiscard]] double det() const { return m[0] * m[4] - m[1] * m[3]; }
  [[nodiscard]] double meanScale() const;
  [[nodiscard]] Affine2 inverse() const;
};

// Least squares from `from[i]` to `to[i]`; `similarity` restricts it to scale, a
// rotation, a shift and (when `flip`) a y mirror. Error if the points are degenerate.
Affine2 fitAffine(const std::vector<glm::dvec2>& from, const std::vector<glm::dvec2>& to);
Affine2 fitSimilarity(const std::vector<glm::dvec2>& from, const std::vector<glm::dvec2>& to, bool flip);

struct PhotoFit {
  face::FaceMesh mesh;                    // the person's face, face units; uvs into the photo
  ImageRGBA texture;                      // the photo itself
  std::vector<glm::dvec2> imagePositions; // each vertex where it lands in the photo, pixels
  FittingPoints points{};                 // the 39 points fitted to (after repairs), pixels
  Affine2 affine;                         // step 1: face units -> pixels
  Affine2 similarity;                     // step 4: the camera the mesh is mapped back with
  int repairs = 0;                        // step 3: lid and lip pairs moved
};

// `generic` must carry the 39 fitting points first (face/feature_points.h); `points`
// are the photo's, in pixels. `photoName` names the photo in errors. InputError for a
// mirrored markup, a face under 8 px between the eyes, or points mostly off the photo.
PhotoFit fitToPhoto(const face::FaceMesh& generic, const FittingPoints& points, const ImageRGBA& photo,
                    const std::string& photoName = "photo");

// Where each of the generic's 12 contour points sits along its own contour, by arc
// length (for fittingPointsFromIbug, so the jaw is resampled the way the mesh is).
ContourFractions contourFractions(const face::FaceMesh& generic);

}  // namespace facsimile::fit
