// The Action Unit basis, intensities and deformation (see action_units.h). The
// basis is built once per mesh: three harmonic systems (both sides free; right side
// pinned for left-only targets; left side pinned for right-only targets, so that a
// one-sided AU leaves the other half of the face exactly where it was), then one
// solve per target. deform() is a sparse sum over the non-zero intensities.
#include "face/action_units.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>

#include <charconv>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "face/au_catalog.h"
#include "face/generic_face.h"
#include "face/harmonic_fill.h"

namespace facsimile::face {
namespace {

constexpr const char* kHeadNames[] = {"AU51", "AU52", "AU53", "AU54", "AU55", "AU56"};

bool isHead(std::string_view name) {
  for (const char* h : kHeadNames)
    if (name == h) return true;
  return false;
}

// "au6_l" -> "AU06_L": the prefix and side in capitals, the number zero-padded.
std::string normaliseName(std::string_view raw) {
  std::string name(raw);
  for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (name.size() >= 3 && name.rfind("AU", 0) == 0 && std::isdigit(static_cast<unsigned char>(name[2])) &&
      (name.size() == 3 || !std::isdigit(static_cast<unsigned char>(name[3]))))
    name.insert(2, "0");
  return name;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

AuTarget makeTarget(const std::string& name, const HarmonicFill& fill, const KeyDisplacements& keys) {
  const std::vector<glm::dvec3> full = fill.fill(keys.delta);
  AuTarget t{name, {}};
  t.delta.reserve(full.size());
  for (const glm::dvec3& d : full) t.delta.emplace_back(d);
  return t;
}

}  // namespace

int AuBasis::index(std::string_view name) const {
  for (size_t i = 0; i < targets.size(); ++i)
    if (targets[i].name == name) return static_cast<int>(i);
  return -1;
}

AuBasis buildAuBasis(const FaceMesh& mesh) {
  // The key set is the same for every AU; only the sides pinned differ.
  const std::vector<bool> keys = auKeys(mesh, "AU01", 0).pinned;
  std::vector<bool> pinRight = keys, pinLeft = keys;
  for (size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (mesh.positions[v].x < 0.0f) pinRight[v] = true;
    if (mesh.positions[v].x > 0.0f) pinLeft[v] = true;
  }
  const HarmonicFill both(mesh, keys), leftOnly(mesh, pinRight), rightOnly(mesh, pinLeft);
  AuBasis basis;
  for (const AuDefinition& au : auDefinitions()) {
    const std::string code(au.code);
    if (au.laterality != Laterality::OneSidedOnly) basis.targets.push_back(makeTarget(code, both, auKeys(mesh, code, 0)));
    if (au.laterality != Laterality::Bilateral) {
      basis.targets.push_back(makeTarget(code + "_L", leftOnly, auKeys(mesh, code, +1)));
      basis.targets.push_back(makeTarget(code + "_R", rightOnly, auKeys(mesh, code, -1)));
    }
  }
  return basis;
}

const AuBasis& genericAuBasis() {
  static const AuBasis basis = buildAuBasis(genericFace());
  return basis;
}

const std::vector<std::string>& auNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const AuDefinition& au : auDefinitions()) {
      const std::string code(au.code);
      if (au.laterality != Laterality::OneSidedOnly) n.push_back(code);
      if (au.laterality != Laterality::Bilateral) {
        n.push_back(code + "_L");
        n.push_back(code + "_R");
      }
    }
    for (const char* h : kHeadNames) n.push_back(h);
    return n;
  }();
  return names;
}

float fromOpenFaceScale(float r) {
  if (!(r >= 0.0f && r <= 5.0f))
    throw InputError("AU intensity " + std::to_string(r) + " is outside OpenFace's 0..5 scale");
  return r / 5.0f;
}

AuIntensities parseAuList(std::string_view text, AuScale scale) {
  AuIntensities out;
  const float top = scale == AuScale::OpenFace ? 5.0f : 1.0f;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = trim(text.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) {
      if (comma == text.size()) break;
      throw InputError("AU list '" + std::string(text) + "': empty entry");
    }
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InputError("AU list: '" + std::string(item) + "' is not NAME=VALUE (e.g. AU12=0.8)");
    const std::string name = normaliseName(trim(item.substr(0, eq)));
    const std::string_view number = trim(item.substr(eq + 1));
    bool known = false;
    for (const std::string& n : auNames()) known = known || n == name;
    if (!known) {
      if (name == "AU46") throw InputError("AU list: AU46 (wink) is one-sided: use AU46_L or AU46_R");
      throw InputError("AU list: unknown Action Unit '" + std::string(trim(item.substr(0, eq))) +
                       "' (see 'facsimile face aus')");
    }
    float value = 0;
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (number.empty() || ec != std::errc() || end != number.data() + number.size() || !std::isfinite(value))
      throw InputError("AU list: " + name + " has '" + std::string(number) + "', not a number");
    if (value < 0.0f || value > top)
      throw InputError("AU list: " + name + "=" + std::string(number) + " is outside 0.." +
                       (scale == AuScale::OpenFace ? "5 (OpenFace scale)" : "1"));
    if (!out.emplace(name, scale == AuScale::OpenFace ? fromOpenFaceScale(value) : value).second)
      throw InputError("AU list: " + name + " appears twice");
  }
  return out;
}

HeadPose headPose(const AuIntensities& in) {
  auto get = [&](const char* n) {
    const auto it = in.find(n);
    return it == in.end() ? 0.0f : it->second;
  };
  const float unit = glm::radians(kHeadAngleDegrees);
  return {unit * (get("AU51") - get("AU52")), unit * (get("AU53") - get("AU54")), unit * (get("AU55") - get("AU56"))};
}

namespace {
glm::mat3 headRotation(const HeadPose& pose) {
  // Yaw about +y turns the nose towards +x (the subject's left); pitch about -x lifts
  // the chin; roll about -z tips the top of the head towards +x. Yaw, then pitch, then roll.
  glm::mat4 r(1.0f);
  r = glm::rotate(r, -pose.roll, glm::vec3(0, 0, 1));
  r = glm::rotate(r, -pose.pitch, glm::vec3(1, 0, 0));
  r = glm::rotate(r, pose.yaw, glm::vec3(0, 1, 0));
  return glm::mat3(r);
}
}  // namespace

glm::vec3 applyHeadPose(const HeadPose& pose, const glm::vec3& p) {
  return headRotation(pose) * (p - kNeckPivot) + kNeckPivot;
}

void deform(const FaceMesh& mesh, const AuBasis& basis, const AuIntensities& intensities, std::span<glm::vec3> out) {
  const size_t n = mesh.vertexCount();
  if (out.size() != n) throw Error("deform: output holds " + std::to_string(out.size()) + " positions, mesh has " + std::to_string(n));
  std::copy(mesh.positions.begin(), mesh.positions.end(), out.begin());
  bool head = false;
  for (const auto& [name, weight] : intensities) {
    if (isHead(name)) {
      head = head || weight != 0.0f;
      continue;
    }
    const int i = basis.index(name);
    if (i < 0) throw InputError("deform: unknown Action Unit '" + name + "'");
    if (weight == 0.0f) continue;
    const std::vector<glm::vec3>& delta = basis.targets[i].delta;
    if (delta.size() != n) throw Error("deform: basis target " + name + " does not belong to this mesh");
    for (size_t v = 0; v < n; ++v) out[v] += weight * delta[v];
  }
  if (head) {
    const glm::mat3 r = headRotation(headPose(intensities));
    for (glm::vec3& p : out) p = r * (p - kNeckPivot) + kNeckPivot;
  }
}

std::vector<glm::vec3> deform(const FaceMesh& mesh, const AuBasis& basis, const AuIntensities& intensities) {
  std::vector<glm::vec3> out(mesh.vertexCount());
  deform(mesh, basis, intensities, out);
  return out;
}

}  // namespace facsimile::face
