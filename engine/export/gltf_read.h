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
};

// InputError "'<path>': ..." for a missing file, one tinygltf cannot parse, or one
// without the parts above.
GlbFace readGlb(const std::string& path);

}  // namespace facsimile::gltf
