// Writes and reads the generic face's OBJ + JSON pair (see face_asset.h). Numbers are
// written with six decimals (a micrometre of a real face), so the files are stable
// text that diff well; the loader checks every count, index and name so that a
// hand-edited or truncated asset fails with a line saying what is wrong.
#include "face/face_asset.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "face/feature_points.h"

namespace facsimile::face {
namespace {

constexpr Part kParts[] = {Part::Skin,     Part::Brow,     Part::UpperLid,      Part::LowerLid, Part::Eyeball,
                           Part::UpperLip, Part::LowerLip, Part::MouthInterior, Part::Nose};
constexpr Region kRegions[] = {Region::Forehead,  Region::BrowLeft,   Region::BrowRight,     Region::EyeLeft,
                               Region::EyeRight,  Region::Nose,       Region::CheekLeft,     Region::CheekRight,
                               Region::UpperLip,  Region::LowerLip,   Region::MouthInterior, Region::Chin,
                               Region::JawLeft,   Region::JawRight};

std::string fmt(const char* format, double a, double b, double c = 0.0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

[[noreturn]] void fail(std::string_view name, const std::string& what) {
  throw InputError("'" + std::string(name) + "': " + what);
}

// Parses the numbers after an OBJ keyword; fails naming the line.
std::vector<double> numbers(std::string_view rest, size_t expected, std::string_view name, int line,
                            std::string_view keyword) {
  std::vector<double> out;
  std::istringstream in{std::string(rest)};
  std::string word;
  while (in >> word) {
    double value = 0;
    const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec != std::errc() || end != word.data() + word.size())
      fail(name, "line " + std::to_string(line) + ": '" + word + "' is not a number");
    out.push_back(value);
  }
  if (out.size() < expected || out.size() > expected + 1)
    fail(name, "line " + std::to_string(line) + ": expected " + std::to_string(expected) + " numbers after '" +
                   std::string(keyword) + "', got " + std::to_string(out.size()));
  return out;
}

uint32_t objIndex(const std::string& token, size_t count, std::string_view name, int line) {
  long value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size() || value < 1 || size_t(value) > count)
    fail(name, "line " + std::to_string(line) + ": index '" + token + "' is not between 1 and " +
                   std::to_string(count));
  return static_cast<uint32_t>(value - 1);
}

template <typename T, size_t N, typename NameOf>
T byName(const std::string& text, const T (&all)[N], NameOf nameOf, std::string_view file, const std::string& what) {
  for (T value : all)
    if (nameOf(value) == text) return value;
  fail(file, "unknown " + what + " '" + text + "'");
}

}  // namespace

std::string faceObjText(const FaceMesh& mesh) {
  std::string out = "# facsimile generic face (paper §3.1): face units, x right (subject's left), y up, z to viewer\n";
  out += "# " + std::to_string(mesh.vertexCount()) + " vertices, " + std::to_string(mesh.triangleCount()) +
         " triangles; made by 'facsimile face generate'\n";
  for (const glm::vec3& p : mesh.positions) out += fmt("v %.6f %.6f %.6f\n", p.x, p.y, p.z);
  for (const glm::vec2& t : mesh.uvs) out += fmt("vt %.6f %.6f\n", t.x, 1.0 - t.y);
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const uint32_t a = mesh.indices[3 * t] + 1, b = mesh.indices[3 * t + 1] + 1, c = mesh.indices[3 * t + 2] + 1;
    out += "f " + std::to_string(a) + "/" + std::to_string(a) + " " + std::to_string(b) + "/" + std::to_string(b) +
           " " + std::to_string(c) + "/" + std::to_string(c) + "\n";
  }
  return out;
}

std::string faceSidecarText(const FaceMesh& mesh, int generatorVersion) {
  nlohmann::ordered_json j;
  j["generator"] = "facsimile generic face";
  j["version"] = generatorVersion;
  j["vertex_count"] = mesh.vertexCount();
  j["triangle_count"] = mesh.triangleCount();
  j["features"] = nlohmann::ordered_json::array();
  for (const FeaturePoint& f : mesh.features) j["features"].push_back({{"name", f.name}, {"vertex", f.vertex}});
  j["parts"] = nlohmann::ordered_json::array();
  for (Part p : mesh.parts) j["parts"].push_back(partName(p));
  j["regions"] = nlohmann::ordered_json::array();
  for (Region r : mesh.regions) j["regions"].push_back(regionName(r));
  j["rows"] = nlohmann::ordered_json::array();
  for (const VertexRow& r : mesh.rows) j["rows"].push_back({{"name", r.name}, {"vertices", r.vertices}});
  // One entry per line for the short records, whole arrays on a line for the long
  // per-vertex lists: a diff of two versions stays readable.
  std::string out = "{\n";
  size_t k = 0;
  for (const auto& [key, value] : j.items()) {
    out += "  \"" + key + "\": ";
    if (value.is_array() && !value.empty() && value[0].is_object()) {
      out += "[\n";
      for (size_t i = 0; i < value.size(); ++i) out += "    " + value[i].dump() + (i + 1 < value.size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += value.dump();
    }
    out += ++k < j.size() ? ",\n" : "\n";
  }
  return out + "}\n";
}

int sidecarGeneratorVersion(std::string_view jsonText, std::string_view jsonName) {
  nlohmann::json j = nlohmann::json::parse(jsonText, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail(jsonName, "not a JSON object");
  if (!j.contains("version") || !j["version"].is_number_integer()) fail(jsonName, "no integer 'version'");
  return j["version"].get<int>();
}

FaceMesh parseFaceAsset(std::string_view objText, std::string_view jsonText, std::string_view objName,
                        std::string_view jsonName) {
  FaceMesh mesh;
  std::vector<glm::vec2> uvs;
  std::istringstream in{std::string(objText)};
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const size_t space = line.find(' ');
    const std::string keyword = line.substr(0, space);
    const std::string_view rest = space == std::string::npos ? std::string_view() : std::string_view(line).substr(space);
    if (keyword == "v") {
      const auto n = numbers(rest, 3, objName, lineNo, keyword);
      mesh.positions.emplace_back(n[0], n[1], n[2]);
    } else if (keyword == "vt") {
      const auto n = numbers(rest, 2, objName, lineNo, keyword);
      uvs.emplace_back(n[0], 1.0 - n[1]);
    } else if (keyword == "f") {
      std::istringstream words{std::string(rest)};
      std::string word;
      std::vector<uint32_t> corner;
      while (words >> word) {
        const size_t slash = word.find('/');
        if (slash == std::string::npos)
          fail(objName, "line " + std::to_string(lineNo) + ": face corner '" + word + "' has no texture index (v/vt)");
        const uint32_t v = objIndex(word.substr(0, slash), mesh.positions.size(), objName, lineNo);
        const uint32_t t = objIndex(word.substr(slash + 1, word.find('/', slash + 1) - slash - 1), uvs.size(),
                                    objName, lineNo);
        if (v != t)
          fail(objName, "line " + std::to_string(lineNo) + ": corner '" + word +
                            "' pairs a vertex with another vertex's texture coordinate");
        corner.push_back(v);
      }
      if (corner.size() != 3)
        fail(objName, "line " + std::to_string(lineNo) + ": expected a triangle, got " + std::to_string(corner.size()) +
                          " corners");
      mesh.indices.insert(mesh.indices.end(), corner.begin(), corner.end());
    } else {
      fail(objName, "line " + std::to_string(lineNo) + ": unexpected '" + keyword + "' (only v, vt, f)");
    }
  }
  if (mesh.positions.empty() || mesh.indices.empty()) fail(objName, "no vertices or no faces");
  if (uvs.size() != mesh.positions.size())
    fail(objName, std::to_string(mesh.positions.size()) + " vertices but " + std::to_string(uvs.size()) +
                      " texture coordinates");
  mesh.uvs = std::move(uvs);

  const nlohmann::json j = nlohmann::json::parse(jsonText, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail(jsonName, "not a JSON object");
  auto array = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key) || !j[key].is_array()) fail(jsonName, std::string("no array '") + key + "'");
    return j[key];
  };
  const size_t n = mesh.vertexCount();
  const auto& parts = array("parts");
  const auto& regions = array("regions");
  if (parts.size() != n || regions.size() != n)
    fail(jsonName, "'parts' and 'regions' need one entry per vertex (" + std::to_string(n) + " in the OBJ), got " +
                       std::to_string(parts.size()) + " and " + std::to_string(regions.size()));
  for (const auto& p : parts) {
    if (!p.is_string()) fail(jsonName, "'parts' holds a non-string");
    mesh.parts.push_back(byName(p.get<std::string>(), kParts, partName, jsonName, "part"));
  }
  for (const auto& r : regions) {
    if (!r.is_string()) fail(jsonName, "'regions' holds a non-string");
    mesh.regions.push_back(byName(r.get<std::string>(), kRegions, regionName, jsonName, "region"));
  }
  auto vertexIndex = [&](const nlohmann::json& v, const std::string& what) {
    if (!v.is_number_unsigned() || v.get<uint64_t>() >= n)
      fail(jsonName, what + ": vertex " + v.dump() + " is not an index below " + std::to_string(n));
    return v.get<uint32_t>();
  };
  std::set<std::string> seen;
  for (const auto& f : array("features")) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("vertex"))
      fail(jsonName, "a feature needs a string 'name' and a 'vertex'");
    const std::string name = f["name"].get<std::string>();
    if (!seen.insert(name).second) fail(jsonName, "feature '" + name + "' appears twice");
    mesh.features.push_back({name, vertexIndex(f["vertex"], "feature '" + name + "'")});
  }
  if (mesh.features.size() < kFittingPoints.size()) fail(jsonName, "fewer than the 39 fitting points");
  for (size_t i = 0; i < kFittingPoints.size(); ++i)
    if (mesh.features[i].name != kFittingPoints[i])
      fail(jsonName, "feature " + std::to_string(i) + " is '" + mesh.features[i].name + "', expected '" +
                         std::string(kFittingPoints[i]) + "'");
  for (const auto& r : array("rows")) {
    if (!r.is_object() || !r.contains("name") || !r["name"].is_string() || !r.contains("vertices") ||
        !r["vertices"].is_array())
      fail(jsonName, "a row needs a string 'name' and an array 'vertices'");
    VertexRow row{r["name"].get<std::string>(), {}};
    for (const auto& v : r["vertices"]) row.vertices.push_back(vertexIndex(v, "row '" + row.name + "'"));
    mesh.rows.push_back(std::move(row));
  }
  return mesh;
}

FaceMesh loadFaceAsset(const std::string& objPath, const std::string& jsonPath) {
  auto read = [](const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError("'" + path + "': cannot be opened");
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
  };
  return parseFaceAsset(read(objPath), read(jsonPath), objPath, jsonPath);
}

}  // namespace facsimile::face
