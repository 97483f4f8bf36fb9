// genericFace(): the committed asset parsed once from the bytes embedded at build
// time, so nothing reads a path at run time and every user sees the same face.
#include "face/embedded_face.h"

#include "face/face_asset.h"
#include "face/generic_face.h"

namespace facsimile::face {

const FaceMesh& genericFace() {
  static const FaceMesh mesh = parseFaceAsset(embedded::genericFaceObj(), embedded::genericFaceJson(),
                                              "embedded generic_face.obj", "embedded generic_face.json");
  return mesh;
}

}  // namespace facsimile::face
