// The generic face on disk: a Wavefront OBJ (v, vt, f) with a JSON sidecar naming
// its feature points, per-vertex parts and regions, the key rows the Action Units
// move, and the generator version (assets/face/generic_face.{obj,json}).
//
// OBJ texture coordinates follow the OBJ convention (v up, so Blender and other
// viewers show the texture the right way up); FaceMesh::uvs have v down, and the
// writer and the loader convert. Every face vertex carries its own texture
// coordinate, so faces are written "f a/a b/b c/c". Malformed files are refused with
// one line naming the file, the line or field, and what was expected.
#pragma once

#include <string>
#include <string_view>

#include "face/face_mesh.h"

namespace facsimile::face {

std::string faceObjText(const FaceMesh& mesh);
std::string faceSidecarText(const FaceMesh& mesh, int generatorVersion);

// Parses the two texts; `objName` and `jsonName` name them in errors (InputError).
FaceMesh parseFaceAsset(std::string_view objText, std::string_view jsonText, std::string_view objName,
                        std::string_view jsonName);
// Reads and parses the two files; InputError if one cannot be read or is malformed.
FaceMesh loadFaceAsset(const std::string& objPath, const std::string& jsonPath);

// The generator version a sidecar records; InputError if it has none.
int sidecarGeneratorVersion(std::string_view jsonText, std::string_view jsonName);

}  // namespace facsimile::face
