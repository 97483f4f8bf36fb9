// Reading a face back from a .glb written by gltf_export.h (or any glTF 2.0 binary
// with one triangle mesh, POSITION and TEXCOORD_0, and a base-colour texture): the
// mesh, its texture, its morph targets by name, and the weight animation if any.
#pragma once

#include <string>
#include <vector>

#include "core/image_rgba.h"
#include "export/gltf_export.h"
#include "face/face_mesh.h"

namespace facsimile::gltf {

struct GlbFace {
  face::FaceMesh mesh;  // parts and features from the facsimile extras when present
  std::vector<glm::vec3> normals;
  ImageRGBA texture;    // empty when the file has none
  std::vector<MorphTarget> targets;
  std::vector<float> weights;
  WeightAnimation animation;  // no frames when the file has none
  // Why the face's parts (lips, eyes, teeth...) and feature points are not there (then
  // every vertex is skin), empty when they are: a glb not written by facsimile, or one
  // whose extras an editor could not keep.
  std::string partsMissing;
};

// InputError "'<path>': ..." for a missing file, one tinygltf cannot parse, or one
// whose mesh, indices or numbers are not a face's; a face without facsimile's
// extras is read all skin, `partsMissing` saying why.
GlbFace readGlb(const std::string& path);

// The same from the file's bytes; `name` is what errors call it.
GlbFace parseGlb(const std::string& bytes, const std::string& name);

}  // namespace facsimile::gltf
