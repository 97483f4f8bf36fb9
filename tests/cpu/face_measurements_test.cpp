// The basic measurements (face/measurements.h, DESIGN §4) on the neutral generic
// face: plausible sizes for a real face scaled to 2 units, left equal to right, and
// a refusal when the positions are not the mesh's.
#include <gtest/gtest.h>

#include "core/error.h"
#include "face/generic_face.h"
#include "face/measurements.h"

namespace facsimile::face {
namespace {

TEST(FaceMeasurements, NeutralFaceHasPlausibleSizes) {
  const FaceMesh& mesh = genericFace();
  const FaceMeasurements m = measure(mesh, mesh.positions);
  std::printf("neutral: EYE_HEIGHT %.4f EYE_LID %.4f BROW_HEIGHT %.4f SX %.4f SY %.4f SZ %.4f\n", m.left.eyeHeight,
              m.left.eyeLid, m.left.browHeight, m.sx, m.sy, m.sz);
  for (const EyeMeasurements& e : {m.left, m.right}) {
    EXPECT_NEAR(e.eyeHeight, 0.095f, 0.01f);  // ~9 mm opening
    EXPECT_GT(e.eyeLid, 0.03f);               // the lid above the eyeball's centre
    EXPECT_GT(e.browHeight, 0.15f);
    EXPECT_LT(e.browHeight, 0.3f);
  }
  EXPECT_NEAR(m.left.browHeight, m.right.browHeight, 1e-5f);
  EXPECT_NEAR(m.sx, 0.5f, 0.01f);                 // ~46 mm mouth
  EXPECT_GT(m.sy, 0.0f);                          // lips rest just apart
  EXPECT_LT(m.sy, 0.02f);
  EXPECT_NEAR(m.sxLeft, m.sxRight, 1e-5f);
  EXPECT_NEAR(m.sxLeft + m.sxRight, m.sx, 1e-5f);
  EXPECT_NEAR(m.syUpper + m.syLower, m.sy, 1e-5f);
  EXPECT_GT(m.sz, 0.0f);                          // the lips stand in front of the corners
}

TEST(FaceMeasurements, RefusesPositionsOfAnotherMesh) {
  const FaceMesh& mesh = genericFace();
  std::vector<glm::vec3> fewer(mesh.positions.begin(), mesh.positions.end() - 1);
  EXPECT_THROW(measure(mesh, fewer), Error);
}

}  // namespace
}  // namespace facsimile::face
