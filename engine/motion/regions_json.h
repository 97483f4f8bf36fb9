// Region geometry as JSON: the `--regions` input of `facsimile track` and the
// per-frame `regions.json` it writes. One object, a key per region name, each an
// array of [x, y] points (pixels; four corners for the quads, an outline for the
// masks):  {"face": [[x, y], ...], "eye_left": [...], ..., "mouth": [...]}
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "motion/face_regions.h"

namespace facsimile::motion {

// Reads and validates (validateRegions) a regions file for a width×height video.
// Every error is an InputError naming the file and what is wrong with it.
FaceRegions readRegionsFile(const std::string& path, int width, int height);

// The same from the file's text; `source` is what errors call it.
FaceRegions parseRegions(std::string_view text, const std::string& source, int width, int height);
// Also takes `track`'s own regions.json ({"frames": [{"regions": ...}, ...]}): its
// first frame's regions.
FaceRegions regionsFromJson(const nlohmann::json& json, const std::string& source);
// The most points an outline of a regions file may have.
constexpr size_t kMostOutlinePoints = 1000;
nlohmann::json regionsToJson(const FaceRegions& regions);

}  // namespace facsimile::motion
