// The Action Units the face performs (FACS, Ekman & Friesen 1978; DESIGN §4's table):
// for each, which key vertices of the generic face move and by how much at unit
// intensity. Paper §3.2: "the AUs move the key feature points; the remaining
// vertices are interpolated" — face/action_units.cpp does the interpolation.
//
// Key vertices are the generic face's named rows (face/generic_face.h): lid margins
// and folds, brows and the forehead rows above them, lip rows, nose, cheek and chin
// points, the outline, eyeballs and mouth interior. A key no rule moves stays put.
// Displacements are in face units (1 unit ≈ 92 mm), sized to what FACS describes
// at its strongest ("E") intensity.
#pragma once

#include <glm/vec3.hpp>

#include <string_view>
#include <vector>

#include "face/face_mesh.h"

namespace facsimile::face {

enum class Laterality {
  Bilateral,      // one target, "AU25"
  AlsoOneSided,   // "AU12", "AU12_L", "AU12_R"
  OneSidedOnly,   // "AU46_L", "AU46_R" (a wink is one eye by definition)
};

struct AuDefinition {
  std::string_view code;  // "AU12"
  std::string_view name;  // "lip corner puller"
  Laterality laterality;
};

// The deformation AUs, in code order (head movements 51-56 are rotations, see
// face/action_units.h).
const std::vector<AuDefinition>& auDefinitions();

struct KeyDisplacements {
  std::vector<glm::dvec3> delta;  // per vertex; zero where not a key
  std::vector<bool> pinned;       // the key vertices
};

// Key displacements of `code` at unit intensity on a mesh carrying the generic
// face's rows. side: 0 both sides, +1 the subject's left only, -1 the right only
// (vertices on the midline move half, see sideShare). Throws Error for an unknown code.
KeyDisplacements auKeys(const FaceMesh& mesh, std::string_view code, int side);

// Whether `code`'s rule moves the skin round the lips (the generic face's
// mouth_skin rows: AU14's dimples, AU23's and AU28's skin drawn after the lips): for
// these AUs that ring is a key, for the others it is interpolated
// between the lips and the cheeks (face/action_units.cpp keeps a fill for each set).
bool movesPerioralSkin(std::string_view code);

// The side of each vertex: +1 the subject's left, -1 the right, 0 the midline
// (|x| <= 1e-6). Decided on the generic face's x, not the mesh's: a face fitted to a
// photo (fit/photo_fit.h) keeps the generic's vertices in the same order, but its
// midline need not lie on x = 0, and a lip or nose vertex there must still split
// between an AU's _L and _R targets as it does on the generic face. A mesh with
// another vertex count is split on its own x. The one midline test used by the key
// displacements (auKeys) and by the one-sided harmonic fills (action_units.cpp).
std::vector<int> vertexSides(const FaceMesh& mesh);
// How much of an AU on `side` (+1 left only, -1 right only, 0 both) a vertex on
// `vertexSide` carries: all on its own side or for a bilateral AU, none on the
// other side, half on the midline.
double sideShare(int vertexSide, int side);

}  // namespace facsimile::face
