#include "motion/regions_json.h"

#include <string>

#include "core/error.h"
#include "io/input_file.h"

namespace facsimile::motion {

FaceRegions regionsFromJson(const nlohmann::json& json, const std::string& source) {
  // `track`'s own regions.json: a frame per entry, each with its regions; its first
  // frame's are the regions to start from.
  if (json.is_object() && json.contains("frames")) {
    const auto& frames = json.at("frames");
    if (!frames.is_array() || frames.empty() || !frames[0].is_object() || !frames[0].contains("regions"))
      throw InputError(source + ": 'frames' must be track's list of frames, each with its 'regions'");
    return regionsFromJson(frames[0].at("regions"), source + " (its first frame)");
  }
  if (!json.is_object()) throw InputError(source + ": expected an object with a key per region");
  for (const auto& item : json.items()) {
    RegionId id;
    if (!parseRegionName(item.key(), id))
      throw InputError(source + ": unknown region '" + item.key() +
                       "' (known: face, eye_left, eye_right, brow_left, brow_right, mouth)");
  }
  FaceRegions regions;
  for (RegionId id : kRegions) {
    const std::string name(regionName(id));
    if (!json.contains(name)) throw InputError(source + ": region '" + name + "' is missing");
    const auto& points = json.at(name);
    if (!points.is_array()) throw InputError(source + ": region '" + name + "' must be an array of [x, y] points");
    // An outline is a few dozen points; a million of them tracked at 0.2 fps and
    // wrote 195 MB of regions.json in three frames.
    if (points.size() > kMostOutlinePoints)
      throw InputError(source + ": region '" + name + "' has " + std::to_string(points.size()) +
                       " points, more than the " + std::to_string(kMostOutlinePoints) + " an outline may have");
    for (size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        throw InputError(source + ": region '" + name + "' point " + std::to_string(i) + " is not [x, y]");
      regions[id].push_back({p[0].get<double>(), p[1].get<double>()});
    }
  }
  return regions;
}

FaceRegions parseRegions(std::string_view text, const std::string& source, int width, int height) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // A syntax error, or a number no double holds (1e999).
    throw InputError(source + ": malformed JSON (" + std::string(e.what()) + ")");
  }
  FaceRegions regions = regionsFromJson(json, source);
  validateRegions(regions, width, height, source);
  return regions;
}

FaceRegions readRegionsFile(const std::string& path, int width, int height) {
  std::string text;
  try {
    text = io::readInputFile(path, "a regions.json");
  } catch (const InputError& e) {
    throw InputError(std::string("--regions ") + e.what());
  }
  return parseRegions(text, "--regions '" + path + "'", width, height);
}

nlohmann::json regionsToJson(const FaceRegions& regions) {
  nlohmann::json json = nlohmann::json::object();
  for (RegionId id : kRegions) {
    nlohmann::json points = nlohmann::json::array();
    for (const Point& p : regions[id]) points.push_back({p.x, p.y});
    json[std::string(regionName(id))] = points;
  }
  return json;
}

}  // namespace facsimile::motion
