#include "fit/face_source.h"

#include "core/error.h"
#include "export/gltf_read.h"
#include "face/generic_face.h"
#include "face/skin_texture.h"
#include "fit/detect_points.h"
#include "fit/landmark_map.h"
#include "fit/photo_fit.h"
#include "fit/pts_file.h"
#include "io/color_image.h"

namespace facsimile::fit {

FaceAssets fitPhoto(const std::string& photo, const std::string& points) {
  const ImageRGBA image = io::loadColor(photo);
  const face::FaceMesh& generic = face::genericFace();
  FittingPoints fitting{};
  std::string source;
  if (!points.empty()) {
    fitting = fittingPointsFromIbug(readPts(points), contourFractions(generic));
    source = points;
  } else {
    const DetectedPoints detected = detectFittingPoints(image, generic, photo);
    fitting = detected.points;
    source = std::string("the cascades (eyes ") + (detected.eyesFound ? "found" : "from proportions") + ", mouth " +
             (detected.mouthFound ? "found" : "from proportions") + ")";
  }
  PhotoFit fitted = fitToPhoto(generic, fitting, image, photo);
  FaceAssets out;
  out.basis = face::buildAuBasis(fitted.mesh);
  out.mesh = std::move(fitted.mesh);
  out.texture = std::move(fitted.texture);
  out.description = "'" + photo + "' fitted to points from " + source;
  if (fitted.repairs) out.description += ", " + std::to_string(fitted.repairs) + " crossed lid or lip pair(s) moved apart";
  return out;
}

FaceAssets loadFace(const FaceSource& options) {
  if (!options.photo.empty()) return fitPhoto(options.photo, options.points);
  FaceAssets out;
  if (!options.face.empty()) {
    gltf::GlbFace glb = gltf::readGlb(options.face);
    for (gltf::MorphTarget& t : glb.targets) out.basis.targets.push_back({std::move(t.name), std::move(t.positions)});
    out.mesh = std::move(glb.mesh);
    face::prepareAuBasis(out.mesh, out.basis);  // the combination limits, once rather than per deform()
    // A .glb without a texture (not one of ours) still gets skin to show.
    out.texture = glb.texture.empty() ? face::generateSkinTexture(out.mesh) : std::move(glb.texture);
    out.description = "'" + options.face + "'";
    if (!glb.partsMissing.empty())
      out.description += " without its parts: " + glb.partsMissing + "; every vertex is skin (no lip or eye colours, no eyeballs)";
    return out;
  }
  out.mesh = face::genericFace();
  out.basis = face::genericAuBasis();
  out.texture = face::generateSkinTexture(out.mesh);
  out.description = "the generic face";
  return out;
}

}  // namespace facsimile::fit
