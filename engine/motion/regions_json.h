// Region geometry as JSON: the `--regions` input of `facsimile track` and the
// per-frame `regions.json` it writes. One object, a key per region name, each an
// array of [x, y] points (pixels; four corners for the quads, an outline for the
// masks):  {"face": [[x, y], ...], "eye_left": [...], ..., "mouth": [...]}
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "motion/face_regions.h"

namespace facsimile::motion {

// Reads and validates (validateRegions) a regions file for a width×height video.
// Every error is an InputError naming the file and what is wrong with it.
FaceRegions readRegionsFile(const std::string& path, int width, int height);
FaceRegions regionsFromJson(const nlohmann::json& json, const std::string& source);
nlohmann::json regionsToJson(const FaceRegions& regions);

}  // namespace facsimile::motion
