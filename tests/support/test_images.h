// Real test images from Debian's opencv-doc package (scripts/setup.sh installs it).
// A missing file fails the test with the install hint; nothing is skipped.
#pragma once

#include <string>

#include "core/image.h"

namespace facsimile::testing {

// An image from opencv-doc's examples/data, as grey 0..255.
ImageF opencvImage(const std::string& name);
// Frame `index` of opencv-doc's Megamind.avi (720×528), as grey 0..255.
ImageF megamindFrame(int index);
// The 440×330 window (the paper's frame size) around Megamind's face in frame `index`.
ImageF megamindFace(int index);
ImageF crop(const ImageF& image, int x, int y, int width, int height);

}  // namespace facsimile::testing
