// The Action Unit basis, intensities and deformation (see action_units.h). The
// basis is built once per mesh: three harmonic systems (both sides free; right side
// pinned for left-only targets; left side pinned for right-only targets, so that a
// one-sided AU leaves the other half of the face exactly where it was), then one
// solve per target, plus what deform()'s two combination rules need (each target's
// one-sided variants, the margin pairs and how much each target closes them, and
// the left half of the lid closers). deform() stays a sparse sum over the non-zero
// intensities, with a handful of per-pair sums before it.
#include "face/action_units.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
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

namespace {

// Twice the signed area of a triangle seen from the front (x, y): positive when
// counter-clockwise, as the face's triangles are.
float frontalArea(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// The largest s in [0, 1] such that every guarded triangle of neutral + σ·motion,
// for every σ in [0, s], keeps its area floor. Each area is A + Bσ + Cσ², so the
// answer is the smallest root in (0, 1] of A - floor + Bσ + Cσ² (1 if none).
float wedgeFactor(const AuCombination& basis, std::span<const glm::vec3> neutral, std::span<const glm::vec3> moved) {
  auto cross = [](glm::dvec2 p, glm::dvec2 q) { return p.x * q.y - p.y * q.x; };
  double s = 1.0;
  for (size_t t = 0; t < basis.areaFloor.size(); ++t) {
    const uint32_t a = basis.guarded[3 * t], b = basis.guarded[3 * t + 1], c = basis.guarded[3 * t + 2];
    const glm::dvec2 e1(neutral[b] - neutral[a]), e2(neutral[c] - neutral[a]);
    const glm::dvec2 d1 = glm::dvec2(moved[b] - moved[a]) - e1, d2 = glm::dvec2(moved[c] - moved[a]) - e2;
    const double a0 = cross(e1, e2) - basis.areaFloor[t], b0 = cross(e1, d2) + cross(d1, e2), c0 = cross(d1, d2);
    // a0 > 0: the neutral keeps its floor. Below it somewhere in (0, s] only if the
    // end is below, or the parabola's minimum lies inside and dips below.
    const bool endBelow = a0 + b0 * s + c0 * s * s < 0.0;
    const double vertex = c0 > 0.0 ? -b0 / (2 * c0) : -1.0;
    const bool dips = vertex > 0.0 && vertex < s && a0 + b0 * vertex + c0 * vertex * vertex < 0.0;
    if (!endBelow && !dips) continue;
    double root = 0.0;  // the first σ > 0 where it reaches the floor
    if (std::abs(c0) < 1e-18) {
      root = -a0 / b0;  // b0 < 0 here
    } else {
      const double q = std::sqrt(std::max(0.0, b0 * b0 - 4 * c0 * a0));
      const double r1 = (-b0 - q) / (2 * c0), r2 = (-b0 + q) / (2 * c0);
      root = std::min(r1, r2) > 0.0 ? std::min(r1, r2) : std::max(r1, r2);
    }
    s = std::clamp(root, 0.0, s);
  }
  return static_cast<float>(s);
}

// +1 for a "_L" target, -1 for "_R", 0 for a bilateral one.
int targetSide(std::string_view name) {
  if (name.size() > 2 && name[name.size() - 2] == '_') return name.back() == 'L' ? 1 : name.back() == 'R' ? -1 : 0;
  return 0;
}

// The pairs of one opening and what every target does to them. The floor of a pair is
// the smallest gap any single target leaves at full strength (never below touching):
// each single AU on its own is a sound face at every intensity (face_au_test), so a
// combination closing a pair no further than that stays within shapes already
// known to be sound, and a single AU or a combination that never reached the floor
// is left exactly as it was.
MarginLimit makeLimit(const FaceMesh& mesh, const FaceMesh& rows, std::string name, int side,
                      const std::vector<std::pair<std::string, std::string>>& rowPairs,
                      const std::vector<AuTarget>& targets) {
  MarginLimit limit{std::move(name), side, {}, {}, {}, {}};
  for (const auto& [up, down] : rowPairs) {
    const auto& u = rows.row(up);
    const auto& l = rows.row(down);
    if (u.size() != l.size()) throw Error("action units: rows " + up + " and " + down + " differ in length");
    for (size_t i = 1; i + 1 < u.size(); ++i) {  // the corners are shared by both rows
      // A pair the neutral face already has out of order cannot be kept in it, and
      // would stop every AU that closes it at 0 (a fit whose spline spiked the lips'
      // middle rows through their border: its face moved nothing for AU20, AU24 or AU25).
      if (mesh.positions[u[i]].y <= mesh.positions[l[i]].y) continue;
      limit.upper.push_back(u[i]);
      limit.lower.push_back(l[i]);
    }
  }
  const size_t n = limit.upper.size();
  std::vector<double> gap(n), floor(n);
  for (size_t i = 0; i < n; ++i) floor[i] = gap[i] = double(mesh.positions[limit.upper[i]].y) - mesh.positions[limit.lower[i]].y;
  for (size_t t = 0; t < targets.size(); ++t) {
    const std::vector<glm::vec3>& d = targets[t].delta;
    MarginLimit::Mover m{static_cast<int>(t), false, std::vector<float>(n)};
    bool moves = false;
    for (size_t i = 0; i < n; ++i) {
      const float c = d[limit.lower[i]].y - d[limit.upper[i]].y;
      m.closure[i] = c;
      moves = moves || c != 0.0f;
      m.closes = m.closes || c > 0.0f;
      floor[i] = std::min(floor[i], gap[i] - c);
    }
    if (moves) limit.movers.push_back(std::move(m));
  }
  limit.room.resize(n);
  for (size_t i = 0; i < n; ++i) limit.room[i] = static_cast<float>(std::max(0.0, gap[i] - std::max(0.0, floor[i])));
  return limit;
}

// The common factor for the closers of one opening: the largest s in [0, 1] with
// Σ_openers w·c + s·Σ_closers w·c <= room at every pair. Openers only widen a pair
// (c <= 0 everywhere), so s = 0 always satisfies it.
float limitFactor(const MarginLimit& limit, const std::vector<float>& w, std::vector<float>& closing, std::vector<float>& other) {
  const size_t n = limit.room.size();
  closing.assign(n, 0.0f);
  other.assign(n, 0.0f);
  bool any = false;
  for (const MarginLimit::Mover& m : limit.movers) {
    const float weight = w[m.target];
    if (weight == 0.0f) continue;
    any = any || m.closes;
    std::vector<float>& sum = m.closes ? closing : other;
    for (size_t i = 0; i < n; ++i) sum[i] += weight * m.closure[i];
  }
  float s = 1.0f;
  if (!any) return s;
  for (size_t i = 0; i < n; ++i)
    if (closing[i] > 0.0f && closing[i] + other[i] > limit.room[i])
      s = std::min(s, std::max(0.0f, (limit.room[i] - other[i]) / closing[i]));
  return s;
}

}  // namespace

AuBasis buildAuBasis(const FaceMesh& mesh) {
  // Two key sets: most AUs leave the skin round the lips to the interpolation, the
  // lip family (au_catalog.h's movesPerioralSkin) moves it itself. Each set has one
  // fill for both sides and one for each side alone. Sides come from vertexSides (the
  // generic face's x), the same test auKeys uses.
  const std::vector<int> sides = vertexSides(mesh);
  struct Fills {
    HarmonicFill both, leftOnly, rightOnly;
  };
  auto fillsFor = [&](const std::vector<bool>& keys) {
    std::vector<bool> pinRight = keys, pinLeft = keys;
    for (size_t v = 0; v < mesh.vertexCount(); ++v) {
      if (sides[v] < 0) pinRight[v] = true;
      if (sides[v] > 0) pinLeft[v] = true;
    }
    return Fills{HarmonicFill(mesh, keys), HarmonicFill(mesh, pinRight), HarmonicFill(mesh, pinLeft)};
  };
  const Fills usual = fillsFor(auKeys(mesh, "AU01", 0).pinned), perioral = fillsFor(auKeys(mesh, "AU28", 0).pinned);
  AuBasis basis;
  for (const AuDefinition& au : auDefinitions()) {
    const std::string code(au.code);
    const Fills& fills = movesPerioralSkin(code) ? perioral : usual;
    if (au.laterality != Laterality::OneSidedOnly)
      basis.targets.push_back(makeTarget(code, fills.both, auKeys(mesh, code, 0)));
    if (au.laterality != Laterality::Bilateral) {
      basis.targets.push_back(makeTarget(code + "_L", fills.leftOnly, auKeys(mesh, code, +1)));
      basis.targets.push_back(makeTarget(code + "_R", fills.rightOnly, auKeys(mesh, code, -1)));
    }
  }
  prepareAuBasis(mesh, basis);
  return basis;
}

namespace {
AuCombination makeCombination(const FaceMesh& mesh, const AuBasis& basis) {
  for (const AuTarget& t : basis.targets)
    if (t.delta.size() != mesh.vertexCount()) throw Error("action units: target " + t.name + " does not belong to this mesh");
  AuCombination c;
  const size_t count = basis.targets.size();
  c.leftOf.assign(count, -1);
  c.rightOf.assign(count, -1);
  for (size_t t = 0; t < count; ++t) {
    if (targetSide(basis.targets[t].name) != 0) continue;
    c.leftOf[t] = basis.index(basis.targets[t].name + "_L");
    c.rightOf[t] = basis.index(basis.targets[t].name + "_R");
  }

  // The openings: each lid's margins, and the lips' rows from the upper vermilion
  // border down to the lower one (the inner pair is the opening, the others keep the
  // red of each lip from folding over itself when several AUs thin it at once).
  const FaceMesh& generic = genericFace();
  const FaceMesh* rows = !mesh.rows.empty() ? &mesh : generic.vertexCount() == mesh.vertexCount() ? &generic : nullptr;
  if (rows) {
    for (const char* eye : {"left", "right"}) {
      const std::string e = std::string("eye_") + eye;
      c.limits.push_back(
          makeLimit(mesh, *rows, e, eye[0] == 'l' ? 1 : -1, {{e + "_margin_upper", e + "_margin_lower"}}, basis.targets));
    }
    c.limits.push_back(makeLimit(mesh, *rows, "mouth", 0,
                                 {{"mouth_border_upper", "mouth_middle_upper"},
                                  {"mouth_middle_upper", "mouth_inner_upper"},
                                  {"mouth_inner_upper", "mouth_inner_lower"},
                                  {"mouth_inner_lower", "mouth_middle_lower"},
                                  {"mouth_middle_lower", "mouth_border_lower"}},
                                 basis.targets));
  }
  // Where a target moves several openings (none of the catalog's does: lids and lips
  // are keys of different rows, and no rule moves both) it takes the smallest factor.

  // A bilateral lid closer may be limited differently on each side: its two halves,
  // split where auKeys splits the one-sided targets. (Not the harmonic fill of the
  // left keys, which a basis read from a file cannot redo: the lid AUs move next to
  // nothing at the midline, the nose and forehead rows between the eyes being keys.)
  c.leftPart.assign(count, {});
  const std::vector<int> sides = vertexSides(mesh);
  for (const MarginLimit& limit : c.limits) {
    if (limit.side == 0) continue;
    for (const MarginLimit::Mover& m : limit.movers) {
      if (!m.closes || targetSide(basis.targets[m.target].name) != 0 || !c.leftPart[m.target].empty()) continue;
      const std::vector<glm::vec3>& d = basis.targets[m.target].delta;
      std::vector<glm::vec3>& left = c.leftPart[m.target];
      left.resize(d.size());
      for (size_t v = 0; v < d.size(); ++v) left[v] = static_cast<float>(sideShare(sides[v], +1)) * d[v];
    }
  }
  // The wedge guard: every surface triangle with a proper neutral area.
  constexpr float kAreaFraction = 0.02f;
  const bool parts = mesh.parts.size() == mesh.vertexCount();
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const uint32_t* corner = &mesh.indices[3 * t];
    bool surface = true;
    for (int k = 0; k < 3 && parts; ++k)
      surface = surface && mesh.parts[corner[k]] != Part::Eyeball && mesh.parts[corner[k]] != Part::MouthInterior;
    const float area = frontalArea(mesh.positions[corner[0]], mesh.positions[corner[1]], mesh.positions[corner[2]]);
    if (!surface || !(area > 0.0f)) continue;
    c.guarded.insert(c.guarded.end(), corner, corner + 3);
    c.areaFloor.push_back(kAreaFraction * area);
  }
  return c;
}
}  // namespace

void prepareAuBasis(const FaceMesh& mesh, AuBasis& basis) { basis.combination = makeCombination(mesh, basis); }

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
  const size_t n = mesh.vertexCount(), count = basis.targets.size();
  if (out.size() != n) throw Error("deform: output holds " + std::to_string(out.size()) + " positions, mesh has " + std::to_string(n));
  // A basis assembled by hand (not prepared) gets its combination data here.
  AuCombination derived;
  const AuCombination* prepared = &basis.combination;
  if (prepared->leftOf.size() != count || prepared->leftPart.size() != count) {
    derived = makeCombination(mesh, basis);
    prepared = &derived;
  }
  const AuCombination& combo = *prepared;
  std::copy(mesh.positions.begin(), mesh.positions.end(), out.begin());
  std::vector<float> w(count, 0.0f);
  bool head = false;
  for (const auto& [name, weight] : intensities) {
    if (isHead(name)) {
      head = head || weight != 0.0f;
      continue;
    }
    const int i = basis.index(name);
    if (i < 0) throw InputError("deform: unknown Action Unit '" + name + "'");
    if (weight == 0.0f) continue;
    if (basis.targets[i].delta.size() != n) throw Error("deform: basis target " + name + " does not belong to this mesh");
    w[i] = weight;
  }
  // Rule 1: side s of X at min(1, X + X_s) — the one-sided variant gets what is left.
  for (size_t t = 0; t < count; ++t) {
    if (w[t] == 0.0f) continue;
    const float rest = std::max(0.0f, 1.0f - w[t]);
    for (int v : {combo.leftOf[t], combo.rightOf[t]})
      if (v >= 0) w[v] = std::min(w[v], rest);
  }
  // Rule 2: the closers of each opening scaled by a common factor where they would
  // close it past its floor (makeLimit). One factor per opening, not per pair, so the
  // closing motion keeps its shape along the lid or lip, and the harmonic fill being
  // linear, the skin between the margins and the folds shrinks with it; on a lid the
  // factor scales the closers' left or right half (leftPart), on the lips the whole.
  std::vector<float> scaleLeft(count, 1.0f), scaleRight(count, 1.0f), closing, other;
  for (const MarginLimit& limit : combo.limits) {
    const float s = limitFactor(limit, w, closing, other);
    if (s == 1.0f) continue;
    for (const MarginLimit::Mover& m : limit.movers) {
      if (!m.closes) continue;
      if (limit.side >= 0) scaleLeft[m.target] = std::min(scaleLeft[m.target], s);
      if (limit.side <= 0) scaleRight[m.target] = std::min(scaleRight[m.target], s);
    }
  }
  for (size_t t = 0; t < count; ++t) {
    if (w[t] == 0.0f) continue;
    const std::vector<glm::vec3>& delta = basis.targets[t].delta;
    const int side = targetSide(basis.targets[t].name);
    const float kl = scaleLeft[t], kr = scaleRight[t];
    if (side != 0 || kl == kr) {
      const float a = w[t] * (side < 0 ? kr : kl);
      for (size_t v = 0; v < n; ++v) out[v] += a * delta[v];
      continue;
    }
    const std::vector<glm::vec3>& left = combo.leftPart[t];
    if (left.size() != n) throw Error("deform: basis target " + basis.targets[t].name + " has no left part");
    const float a = w[t] * kr, b = w[t] * (kl - kr);  // kr·(delta - left) + kl·left
    for (size_t v = 0; v < n; ++v) out[v] += a * delta[v] + b * left[v];
  }
  // Rule 3: the wedge guard (action_units.h).
  if (combo.areaFloor.size() * 3 != combo.guarded.size()) throw Error("deform: the basis was not made by buildAuBasis");
  if (const float s = wedgeFactor(combo, mesh.positions, out); s < 1.0f)
    for (size_t v = 0; v < n; ++v) out[v] = mesh.positions[v] + s * (out[v] - mesh.positions[v]);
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
