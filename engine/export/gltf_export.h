// A face as a glTF 2.0 binary (.glb): the mesh (POSITION, NORMAL, TEXCOORD_0,
// indices), its texture embedded as PNG in the binary chunk with a material using it
// as baseColorTexture, and one morph target per Action Unit basis (POSITION and
// NORMAL deltas at unit weight) named through the mesh's `extras.targetNames`, the
// convention Blender and three.js read to label their shape-key sliders.
//
// The face's parts and feature points ride along in the mesh's extras
// ("facsimile": {"parts": [...], "partNames": [...], "features": [[name, vertex]...]})
// so that gltf_read.h gives back the FaceMesh it was made from.
//
// An optional animation drives the weights over time ("weights" channel, linear),
// for expressions read from a video (issue 5), and optionally the head's pose with
// them: a "rotation" channel (linear, i.e. slerp) on a parent node "head" placed at
// the rotation's pivot, the mesh's node under it offset by -pivot, so that a viewer
// turns the face about the pivot as face::applyHeadPose does (glTF rotates a node
// about its own origin). Without rotations the file has the mesh's node alone.
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "core/image_rgba.h"
#include "face/face_mesh.h"

namespace facsimile::gltf {

struct MorphTarget {
  std::string name;                  // "AU12", "AU12_L", ...
  std::vector<glm::vec3> positions;  // per-vertex displacement at weight 1, face units
};

// Weights per frame, one value per target, sampled at `fps`; optionally a rotation
// per frame about `pivot` (face units), as many as there are weight frames.
struct WeightAnimation {
  std::string name = "expression";
  double fps = 30.0;
  std::vector<std::vector<float>> weightsPerFrame;
  std::vector<glm::quat> rotationsPerFrame;  // empty: no head node, no rotation channel
  glm::vec3 pivot{0.0f};
};

struct GlbOptions {
  std::string name = "face";
  std::vector<float> weights;         // the morph weights shown at rest; empty: all 0
  WeightAnimation animation;          // no frames: no animation
};

// The .glb's bytes. Error naming what is inconsistent (a target of the wrong size, a
// duplicate or empty target name, a weight count that does not match, indices out
// of range, non-finite values, an animation frame of the wrong width or fps <= 0,
// rotations not one per weight frame, a rotation that is zero or not finite).
std::string encodeGlb(const face::FaceMesh& mesh, const ImageRGBA& texture, const std::vector<MorphTarget>& targets,
                      const GlbOptions& options = {});

// encodeGlb written through the atomic writer (io/atomic_file.h): a failure leaves no
// file. InputError "'<path>': could not be written (...)" when the folder refuses.
void writeGlb(const std::string& path, const face::FaceMesh& mesh, const ImageRGBA& texture,
              const std::vector<MorphTarget>& targets, const GlbOptions& options = {});

}  // namespace facsimile::gltf
