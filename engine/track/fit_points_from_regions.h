// The 39 fitting points of a video frame (paper §3.1) placed from the six tracked
// regions of that frame (paper §4.3), for fitting the generic face to the first
// tracked frame of `facsimile track` when no photo is given and the frame has no
// landmarks (regions given with --regions; with --init auto the face's 68
// landmarks give the points, fit/landmark_map.h).
//
// Why the regions and not the cascades (fit/detect_points.h) on the frame: the
// regions are what the tracker follows, so the textured 3D face and the overlay agree
// by construction; with --regions given (hand-marked, or the synthetic sequences'
// own) the cascades may find no face at all, or another one; with --init auto the
// regions already are the cascades' answer, and running them again would cost tens
// of milliseconds to say the same. The cascade path places 36 of the 39 points by
// the generic face's proportions from three anchors (eye and mouth centres); the
// regions give five — both eyes, both brows and the mouth — so the least-squares
// affine map from the generic face's matching centres to them fixes position, size,
// tilt and the vertical spacing of brows, eyes and mouth. The points are then the
// generic's 39 under that map: the person's own feature shapes are not read (the
// regions are padded boxes round them, not outlines of them).
#pragma once

#include "face/face_mesh.h"
#include "fit/landmark_map.h"
#include "motion/face_regions.h"

namespace facsimile::track {

// `generic` carries the 39 fitting points (face/feature_points.h). Error if the
// regions are degenerate (all anchors on one line).
fit::FittingPoints fittingPointsFromRegions(const motion::FaceRegions& regions, const face::FaceMesh& generic);

}  // namespace facsimile::track
