// The six basic expression presets (see expressions.h).
#include "face/expressions.h"

#include "core/error.h"

namespace facsimile::face {
namespace {

struct Preset {
  const char* name;
  AuIntensities aus;
};

const std::vector<Preset>& presets() {
  static const std::vector<Preset> list = {
      {"happiness", {{"AU06", 0.8f}, {"AU12", 1.0f}}},
      {"sadness", {{"AU01", 0.9f}, {"AU04", 0.5f}, {"AU15", 0.9f}}},
      {"surprise", {{"AU01", 1.0f}, {"AU02", 1.0f}, {"AU05", 0.9f}, {"AU26", 1.0f}}},
      {"fear",
       {{"AU01", 0.9f}, {"AU02", 0.6f}, {"AU04", 0.6f}, {"AU05", 1.0f}, {"AU07", 0.5f}, {"AU20", 0.9f}, {"AU26", 0.7f}}},
      {"anger", {{"AU04", 1.0f}, {"AU05", 0.6f}, {"AU07", 0.8f}, {"AU23", 0.9f}}},
      {"disgust", {{"AU09", 1.0f}, {"AU15", 0.6f}, {"AU16", 0.7f}}},
  };
  return list;
}

}  // namespace

AuIntensities expression(std::string_view name) {
  for (const Preset& p : presets())
    if (p.name == name) return p.aus;
  std::string known;
  for (const Preset& p : presets()) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw InputError("unknown expression '" + std::string(name) + "' (known: " + known + ")");
}

const std::vector<std::string>& expressionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Preset& p : presets()) n.push_back(p.name);
    return n;
  }();
  return names;
}

}  // namespace facsimile::face
