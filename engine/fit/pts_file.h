// The iBUG 300-W landmark file (.pts), as dlib, OpenFace and the 300-W annotations
// write it:
//
//     version: 1
//     n_points: 68
//     {
//     x y            (68 lines, pixel coordinates, x right, y down)
//     }
//
// Coordinates are taken as 0-based pixel positions (dlib's and OpenFace's output;
// the 300-W annotations themselves are 1-based, half a pixel from irrelevant here).
#pragma once

#include <array>
#include <string>

#include <glm/vec2.hpp>

namespace facsimile::fit {

inline constexpr int kIbugPointCount = 68;
using IbugPoints = std::array<glm::vec2, kIbugPointCount>;

// Reads a 68-point .pts file. InputError "'<path>' line N: ..." for a missing or
// unreadable file, a wrong header, a point count other than 68 (found vs expected),
// a malformed or non-finite coordinate line, and missing braces.
IbugPoints readPts(const std::string& path);

// The same from the file's text (`name` is what errors call it).
IbugPoints parsePts(const std::string& text, const std::string& name);

}  // namespace facsimile::fit
