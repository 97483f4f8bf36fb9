#include "app/face_source.h"

namespace facsimile::app {

void addFaceSourceOptions(CLI::App& command, fit::FaceSource& options, const std::string& defaultFace) {
  auto* face = command.add_option("--face", options.face, "a face written by 'facsimile fit' (.glb); default: " + defaultFace);
  auto* photo = command.add_option("--photo", options.photo, "a frontal photo to fit the generic face to");
  auto* points = command.add_option("--points", options.points, "the photo's 68 landmarks (.pts, iBUG 300-W); default: Haar cascades");
  points->needs(photo);
  face->excludes(photo);
}

}  // namespace facsimile::app
