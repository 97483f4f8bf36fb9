// The pictures of the generic face that the README shows: its 39 fitting points
// labelled (paper §3.1), and the six basic expressions (Fig. 6) in the three modes
// of Fig. 2-3. `facsimile face figures -o DIR` writes them; docs/ holds the result.
#pragma once

#include <string>

namespace facsimile::app {

// Writes DIR/fitting_points.png and DIR/expressions.png.
void writeFaceFigures(const std::string& folder);

}  // namespace facsimile::app
