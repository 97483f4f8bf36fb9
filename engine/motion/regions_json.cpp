#include "motion/regions_json.h"

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace facsimile::motion {

FaceRegions regionsFromJson(const nlohmann::json& json, const std::string& source) {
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
    for (size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        throw InputError(source + ": region '" + name + "' point " + std::to_string(i) + " is not [x, y]");
      regions[id].push_back({p[0].get<double>(), p[1].get<double>()});
    }
  }
  return regions;
}

FaceRegions readRegionsFile(const std::string& path, int width, int height) {
  std::ifstream in(path);
  if (!in) throw InputError("--regions '" + path + "': cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("--regions '" + path + "': malformed JSON (" + std::string(e.what()) + ")");
  }
  const std::string source = "--regions '" + path + "'";
  FaceRegions regions = regionsFromJson(json, source);
  validateRegions(regions, width, height, source);
  return regions;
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
