// The six basic expressions (paper Fig. 6, DESIGN §4) as Action Unit presets, the
// EMFACS-style prototypes: happiness 6+12, sadness 1+4+15, surprise 1+2+5+26,
// fear 1+2+4+5+7+20+26, anger 4+5+7+23, disgust 9+15+16. Intensities are ours
// (0..1), chosen so each reads clearly on the generic face.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "face/action_units.h"

namespace facsimile::face {

// The preset's intensities; InputError naming the known ones for an unknown name.
AuIntensities expression(std::string_view name);
const std::vector<std::string>& expressionNames();

}  // namespace facsimile::face
