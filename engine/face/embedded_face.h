// The committed generic face's files, embedded in the library at build time by
// engine/face/EmbedFaceAsset.cmake (see generic_face.h's genericFace()).
#pragma once

#include <string_view>

namespace facsimile::face::embedded {

std::string_view genericFaceObj();   // assets/face/generic_face.obj
std::string_view genericFaceJson();  // assets/face/generic_face.json

}  // namespace facsimile::face::embedded
