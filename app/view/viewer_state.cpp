#include "app/view/viewer_state.h"

#include <algorithm>

#include "face/expressions.h"
#include "motion/action_units.h"

namespace facsimile::app::view {

const std::vector<std::string>& ViewerState::sliderNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const std::string& name : face::auNames())
      if (name.find('_') == std::string::npos) out.push_back(name);
    return out;
  }();
  return names;
}

face::AuIntensities ViewerState::intensities() const {
  face::AuIntensities out;
  const auto& names = sliderNames();
  const auto bySides = [&](const std::string& au) { return follow && sides.contains(au + "_L"); };
  for (size_t i = 0; i < names.size(); ++i)
    if (sliders[i] > 0.0f && !bySides(names[i])) out[names[i]] = sliders[i];
  if (follow)
    for (const auto& [au, value] : sides)
      if (value > 0.0f) out[au] = value;
  return out;
}

void ViewerState::choosePreset(const std::string& name) {
  const face::AuIntensities preset = face::expression(name);
  const auto& names = sliderNames();
  for (size_t i = 0; i < names.size(); ++i) {
    const auto found = preset.find(names[i]);
    sliders[i] = found == preset.end() ? 0.0f : found->second;
  }
  this->preset = name;
  follow = false;
}

void ViewerState::followTracked(const std::vector<double>& tracked) {
  const auto& names = sliderNames();
  const auto& measured = motion::actionUnitNames();
  std::fill(sliders.begin(), sliders.end(), 0.0f);
  sides.clear();
  const auto& targets = face::auNames();
  for (size_t m = 0; m < measured.size() && m < tracked.size(); ++m) {
    // + 0: a -0 from the tracker would read "-0.00" on the slider.
    const float value = face::fromOpenFaceScale(static_cast<float>(std::clamp(tracked[m], 0.0, 5.0))) + 0.0f;
    const auto at = std::find(names.begin(), names.end(), measured[m]);
    if (at != names.end()) sliders[at - names.begin()] = value;
    // A side of an AU read on each side, which the face has one-sided targets for.
    const std::string& au = measured[m];
    if (au.size() == 6 && au[4] == '_' && motion::readOnEachSide(au.substr(0, 4)) &&
        std::find(targets.begin(), targets.end(), au) != targets.end())
      sides[au] = value;
  }
  preset.clear();
}

}  // namespace facsimile::app::view
