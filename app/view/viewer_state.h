// What the viewer's controls change, and the face they drive: playback, the
// overlays, the 3D face's view and mode, and its AU intensities — following the
// tracker, or set by hand with the sliders and the six expression presets
// (face/expressions.h). The sliders hold the face's own 0..1 scale; the tracker's
// OpenFace 0-5 intensities are divided by 5 (face::fromOpenFaceScale).
#pragma once

#include <string>
#include <vector>

#include "app/view/video_overlay.h"
#include "face/action_units.h"
#include "render/renderer.h"

namespace facsimile::app::view {

struct ViewerState {
  bool playing = true;
  bool step = false;     // one frame forward asked for
  bool restart = false;  // the input from its start, the tracking anew
  bool quit = false;
  OverlayOptions overlay;
  render::View face;      // camera and mode; the size is the face panel's
  render::Camera framed;  // the camera's starting framing (Reset view)
  bool follow = true;     // the face follows the tracked AUs
  std::vector<float> sliders = std::vector<float>(sliderNames().size(), 0.0f);  // by sliderNames()
  std::string preset;  // the expression last chosen ("" when none)
  // While following: the tracker's one-sided readings (AU12_L, AU12_R, ...) of the
  // AUs it reads on each side, which move the face in place of their sliders' AU
  // (the slider shows both sides' mean).
  face::AuIntensities sides;

  // The face's bilateral Action Units and the head movements, in face::auNames()
  // order: one slider each (the one-sided variants stay at 0).
  static const std::vector<std::string>& sliderNames();
  // The sliders as intensities (the zeros left out); while following, an AU read on
  // each side by its sides.
  [[nodiscard]] face::AuIntensities intensities() const;
  // Sets the sliders to a preset (the other AUs to 0) and stops following.
  void choosePreset(const std::string& name);
  // Sets the sliders from the tracker's intensities (0-5, motion::actionUnitNames()
  // order); the AUs it does not measure go to 0.
  void followTracked(const std::vector<double>& tracked);
};

}  // namespace facsimile::app::view
