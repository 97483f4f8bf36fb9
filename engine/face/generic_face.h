// The generic face of paper §3.1 (DESIGN §4), built by our own code: a triangle mesh
// of about 500 vertices (the paper's has 469), denser at the eyes, brows and mouth, with lips that part
// (separate upper and lower margin rows over a recessed mouth interior) and eyelids
// that close (upper and lower margin rows over a recessed eyeball surface).
//
// Layout: structured rings round each eye and round the mouth, blended into a
// Delaunay triangulation of the rest of the skin (brows, forehead, nose, cheeks,
// chin and the outline). The result is deterministic: the same vertices, triangles
// and feature points on every run and machine, so assets/face/ can be rebuilt and
// compared byte for byte. Key rows (FaceMesh::rows) are what the Action Units move.
#pragma once

#include <glm/vec2.hpp>

#include <cstddef>

#include "face/face_mesh.h"

namespace facsimile::face {

// Bumped whenever the generator's output changes; recorded in the sidecar.
inline constexpr int kGenericFaceVersion = 2;

// The measurement points that follow the 39 fitting points in FaceMesh::features.
inline constexpr const char* kMeasurementPoints[] = {
    "eyeball_right_centre",  // centre of the right eyeball surface (EYE_LID, BROW_HEIGHT reference)
    "eyeball_left_centre",   //
    "forehead_top",          // hairline midpoint: with nose_bridge, the face's up axis
};

// Where on the neutral face's frontal picture vertex `v` of a generic face (its
// positions the neutral's) takes its colour: its uv mapped back to face units. Its
// own place, except under the lids, where the eyeball takes the colour from inside
// the opening (a fit texturing the face from a photo maps these points too).
glm::dvec2 texturePoint(const FaceMesh& generic, size_t v);

// Runs the generator (a few milliseconds): what `facsimile face generate` writes.
FaceMesh buildGenericFace();

// The committed assets/face/generic_face.{obj,json}, embedded at build time: what
// everything else uses (the renderer, the fit, the Action Units). A test keeps it
// equal to buildGenericFace().
const FaceMesh& genericFace();

}  // namespace facsimile::face
