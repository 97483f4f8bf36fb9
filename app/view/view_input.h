// What the viewer plays: a video file, an image folder or pattern (io::FrameSource),
// a live camera (cv::VideoCapture), or — with no input at all — a synthetic sequence
// rendered on the spot (engine/synth: the textured face driven by a scripted AU
// timeline, as `facsimile synth` writes it), so the viewer shows tracking with
// nothing from outside. Frames come one at a time, forwards only.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "core/image.h"
#include "motion/face_regions.h"

namespace facsimile::gpu {
class Context;
}
namespace facsimile::synth {
class Sequence;
}

namespace facsimile::fit {
struct FaceAssets;
}

namespace facsimile::app::view {

class ViewInput {
 public:
  virtual ~ViewInput() = default;
  // The next frame in colour (8-bit BGR) and grey (0..255 floats); false at the end.
  virtual bool read(cv::Mat& colour, ImageF& gray) = 0;
  [[nodiscard]] virtual double fps() const = 0;
  // Frames in all when known, else -1 (a camera, a container that does not say).
  [[nodiscard]] virtual int frameCount() const = 0;
  [[nodiscard]] virtual int width() const = 0;
  [[nodiscard]] virtual int height() const = 0;
  // One line: what is playing.
  [[nodiscard]] virtual std::string description() const = 0;
  // The six regions on the first frame where the input knows them (the synthetic
  // sequence does, by construction); otherwise the viewer finds the face itself.
  [[nodiscard]] virtual std::optional<motion::FaceRegions> knownRegions() const { return std::nullopt; }
  // A camera: frames come at its own pace and cannot be played again.
  [[nodiscard]] virtual bool live() const { return false; }
};

// A file, folder or pattern; InputError as io::FrameSource says, or for no frames.
std::unique_ptr<ViewInput> openVideo(const std::string& path);
// Camera `index`; InputError "--camera N: ..." on one line when there is none (the
// OpenCV backends' own warnings are kept off the terminal).
std::unique_ptr<ViewInput> openCamera(int index);
// The scripted sequence rendered with `face` at the paper's 440x330. `context` and
// `face` must outlive it.
std::unique_ptr<ViewInput> openSynthetic(const gpu::Context& context, const fit::FaceAssets& face, const synth::Sequence& sequence);

}  // namespace facsimile::app::view
