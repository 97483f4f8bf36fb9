// The key displacements of every Action Unit (see au_catalog.h). Each key vertex is
// described once (what row it is on, where along it, which side, its neutral
// position and, on a lid margin, the matching point of the other margin); each AU is
// a function from that description to a displacement. Rows run inner→outer for eyes
// and brows and right→left corner for the lips; s ∈ [0,1] is the place along a row,
// u = 2s-1 ∈ [-1,1] across the mouth (u < 0 the subject's right). A corner shared by
// an upper and a lower row is described once (from the upper row): rules that move
// corners use terms that depend on u alone, the same for both rows, so the lips and
// lids keep their order everywhere. Invariants the property tests check: upper lip
// margins stay above lower ones, upper lid margins stay at or above lower ones.
#include "face/au_catalog.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>

#include "core/error.h"
#include "face/generic_face.h"

namespace facsimile::face {
namespace {

using glm::dvec3;
constexpr double kPi = std::numbers::pi;

enum class Kind {
  EyeMarginUpper, EyeMarginLower, EyeFoldUpper, EyeFoldLower, Eyeball,
  Brow, Forehead1, Forehead2,
  Nose, Cheek, Chin, OutlineJaw, OutlineTop,
  LipInnerUpper, LipInnerLower, LipMiddleUpper, LipMiddleLower, LipBorderUpper, LipBorderLower,
  LipSkinUpper, LipSkinLower,  // the skin round the lips: keys only of the AUs movesPerioralSkin names
  Interior,
};

struct Key {
  Kind kind;
  int side = 0;      // +1 subject's left, -1 right, 0 midline rows
  double s = 0;      // place along the row
  dvec3 p{0.0};      // neutral position
  // Eye rows: the upper and lower margin points at the same place along the row.
  dvec3 upperMargin{0.0}, lowerMargin{0.0};
  int interiorRow = 0;
  // The mouth's line: the height of its corners (the lip rules that scale the lips'
  // heights towards it, so that a photo-fitted mouth keeps its own line).
  double mouthY = 0;
};

bool upperLip(Kind k) { return k == Kind::LipInnerUpper || k == Kind::LipMiddleUpper || k == Kind::LipBorderUpper; }
bool lowerLip(Kind k) { return k == Kind::LipInnerLower || k == Kind::LipMiddleLower || k == Kind::LipBorderLower; }
bool lip(Kind k) { return upperLip(k) || lowerLip(k); }
bool perioralSkin(Kind k) { return k == Kind::LipSkinUpper || k == Kind::LipSkinLower; }

std::map<uint32_t, Key> describeKeys(const FaceMesh& mesh) {
  std::map<uint32_t, Key> keys;
  auto addRow = [&](const std::string& name, Kind kind, int side, const std::string& eye = "") {
    const auto& row = mesh.row(name);
    for (size_t i = 0; i < row.size(); ++i) {
      if (keys.count(row[i])) continue;  // a shared corner: described by its first row
      Key k{kind, side, row.size() > 1 ? double(i) / double(row.size() - 1) : 0.0, dvec3(mesh.positions[row[i]])};
      if (!eye.empty()) {
        k.upperMargin = dvec3(mesh.positions[mesh.row(eye + "_margin_upper")[i]]);
        k.lowerMargin = dvec3(mesh.positions[mesh.row(eye + "_margin_lower")[i]]);
      }
      keys[row[i]] = k;
    }
  };
  for (int side : {1, -1}) {
    const std::string n = side > 0 ? "left" : "right";
    const std::string eye = "eye_" + n;
    addRow(eye + "_margin_upper", Kind::EyeMarginUpper, side, eye);
    addRow(eye + "_margin_lower", Kind::EyeMarginLower, side, eye);
    addRow(eye + "_fold_upper", Kind::EyeFoldUpper, side, eye);
    addRow(eye + "_fold_lower", Kind::EyeFoldLower, side, eye);
    addRow("eyeball_" + n, Kind::Eyeball, side);
    for (const char* r : {"upper", "centre", "lower"}) addRow("brow_" + n + "_" + r, Kind::Brow, side);
    addRow("forehead_" + n + "_1", Kind::Forehead1, side);
    addRow("forehead_" + n + "_2", Kind::Forehead2, side);
    addRow("cheek_" + n, Kind::Cheek, side);
  }
  addRow("mouth_inner_upper", Kind::LipInnerUpper, 0);
  addRow("mouth_inner_lower", Kind::LipInnerLower, 0);
  addRow("mouth_middle_upper", Kind::LipMiddleUpper, 0);
  addRow("mouth_middle_lower", Kind::LipMiddleLower, 0);
  addRow("mouth_border_upper", Kind::LipBorderUpper, 0);
  addRow("mouth_border_lower", Kind::LipBorderLower, 0);
  addRow("mouth_skin_upper", Kind::LipSkinUpper, 0);
  addRow("mouth_skin_lower", Kind::LipSkinLower, 0);
  addRow("nose", Kind::Nose, 0);
  addRow("chin", Kind::Chin, 0);
  addRow("outline_jaw", Kind::OutlineJaw, 0);
  addRow("outline_top", Kind::OutlineTop, 0);
  for (int r = 0; r < 4; ++r)
    for (uint32_t v : mesh.row("mouth_interior_" + std::to_string(r))) {
      Key k{Kind::Interior, 0, 0.0, dvec3(mesh.positions[v])};
      k.interiorRow = r;
      keys[v] = k;
    }
  const auto& inner = mesh.row("mouth_inner_upper");
  const double mouthY = 0.5 * (mesh.positions[inner.front()].y + mesh.positions[inner.back()].y);
  for (auto& [v, k] : keys) k.mouthY = mouthY;
  return keys;
}

// ---- Building blocks ----------------------------------------------------------------
// 0 at the corners, exactly: the corners are shared by both lids' rows.
double lidShape(const Key& k) { return k.s <= 0.0 || k.s >= 1.0 ? 0.0 : std::sin(kPi * k.s); }
double u(const Key& k) { return 2.0 * k.s - 1.0; }
double sgn(double v) { return v < 0 ? -1.0 : 1.0; }
// Shared corner term |u|^p: the same for an upper and a lower row at the same u.
double corner(const Key& k, double p) { return std::pow(std::abs(u(k)), p); }
double middle(const Key& k, double p = 2.0) { return 1.0 - corner(k, p); }  // 0 at the corners
// A corner term flat at the corners (2u² - u⁴: 1 with zero slope at |u| = 1): the lip
// points next to a corner move with it, so the thin wedge of lip at the corner is
// carried along instead of being sheared through.
double cornerFlat(const Key& k) {
  const double q = u(k) * u(k);
  return 2.0 * q - q * q;
}
double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
// How much of the jaw's motion a point carries: none above the cheeks, all below the mouth.
double jawWeight(const Key& k) { return smoothstep(-0.3, -0.8, k.p.y); }

// Eyelid closure: the upper margin travels `up` of the way to the lower one and the
// lower `down` of the way to the upper; with up + down = 1 they meet, never cross.
// The folds above and below follow part of the way (the lid skin unfolds).
dvec3 lids(const Key& k, double up, double down) {
  const dvec3 opening = k.lowerMargin - k.upperMargin;  // points down
  switch (k.kind) {
    case Kind::EyeMarginUpper: return up * opening;
    case Kind::EyeMarginLower: return -down * opening;
    case Kind::EyeFoldUpper: return 0.35 * up * opening;
    case Kind::EyeFoldLower: return -0.4 * down * opening;
    default: return dvec3(0.0);
  }
}

// A brow motion D(s) carried by the brow and, less, the forehead rows above it.
dvec3 brow(const Key& k, dvec3 d) {
  switch (k.kind) {
    case Kind::Brow: return d;
    case Kind::Forehead1: return 0.6 * d;
    case Kind::Forehead2: return 0.3 * d;
    default: return dvec3(0.0);
  }
}

// The jaw dropping by `j`: the lower lip and everything below with it, the mouth
// corners (shared by both lips) `cornerShare` of it, the upper lip only near the corners.
dvec3 jaw(const Key& k, dvec3 j, double cornerShare) {
  const double c = corner(k, 4.0);
  if (lowerLip(k.kind)) return j * (cornerShare * c + (1.0 - c));
  if (upperLip(k.kind)) return j * (cornerShare * c);
  if (k.kind == Kind::Chin || k.kind == Kind::OutlineJaw) return j * jawWeight(k);
  return dvec3(0.0);
}

using Rule = std::function<dvec3(const Key&)>;

// ---- The Action Units ------------------------------------------------------------
// Sizes: brows rise ~8 mm, lids travel their ~9 mm opening, the smile lifts the
// corners ~5 mm and widens ~4 mm a side, the jaw drops ~12 mm (AU26) to ~26 mm (AU27).
const std::map<std::string_view, Rule>& rules() {
  static const std::map<std::string_view, Rule> table = {
      {"AU01", [](const Key& k) {  // inner brow raiser
         const double in = 1.0 - k.s;
         return brow(k, {-k.side * 0.012 * in, 0.085 * std::pow(in, 1.5) + 0.012, 0.0});
       }},
      {"AU02", [](const Key& k) {  // outer brow raiser
         return brow(k, {k.side * 0.005 * k.s, 0.075 * std::pow(k.s, 1.3) + 0.012, 0.0});
       }},
      {"AU04", [](const Key& k) {  // brow lowerer: down and drawn together
         if (k.kind == Kind::EyeFoldUpper) return dvec3(0.0, -0.012 * lidShape(k), 0.0);
         return brow(k, {-k.side * 0.035 * (1.0 - 0.6 * k.s), -0.045 * (1.0 - 0.4 * k.s), 0.005});
       }},
      {"AU05", [](const Key& k) {  // upper lid raiser
         if (k.kind == Kind::EyeMarginUpper) return dvec3(0.0, 0.03 * lidShape(k), -0.004 * lidShape(k));
         if (k.kind == Kind::EyeFoldUpper) return dvec3(0.0, 0.012 * lidShape(k), 0.0);
         return dvec3(0.0);
       }},
      {"AU06", [](const Key& k) {  // cheek raiser: cheeks up, lower lid pushed up, crow's feet
         if (k.kind == Kind::Cheek) return dvec3(0.0, 0.04, 0.01);
         if (k.kind == Kind::EyeMarginLower) return dvec3(0.0, 0.01 * lidShape(k), 0.0);
         if (k.kind == Kind::EyeFoldLower) return dvec3(0.0, 0.022 * lidShape(k), 0.004);
         return dvec3(0.0);
       }},
      {"AU07", [](const Key& k) {  // lid tightener: lower lid raised and straightened
         return lids(k, 0.1, 0.25) + (k.kind == Kind::EyeFoldLower ? dvec3(0.0, 0.008 * lidShape(k), 0.0) : dvec3(0.0));
       }},
      {"AU09", [](const Key& k) {  // nose wrinkler
         if (k.kind == Kind::Nose) {
           if (k.p.y > 0.1) return dvec3(0.0, -0.01, 0.0);  // the bridge skin bunches down
           return dvec3(-0.01 * std::clamp(k.p.x / 0.17, -1.0, 1.0), k.p.y < -0.1 ? 0.03 : 0.02, 0.0);
         }
         if (k.kind == Kind::Brow) return dvec3(-k.side * 0.01 * (1 - k.s), -0.025 * std::pow(1 - k.s, 2), 0.0);
         if (upperLip(k.kind)) return dvec3(0.0, 0.015 * middle(k) + 0.004, 0.0);
         if (lowerLip(k.kind)) return dvec3(0.0, 0.004 * corner(k, 2.0), 0.0);
         if (k.kind == Kind::EyeFoldLower) return dvec3(0.0, 0.008 * lidShape(k), 0.0);
         if (k.kind == Kind::Cheek) return dvec3(0.0, 0.015, 0.0);
         return dvec3(0.0);
       }},
      {"AU10", [](const Key& k) {  // upper lip raiser, its centre most
         const dvec3 corners(0.0, 0.01 * corner(k, 4.0), 0.0);
         if (upperLip(k.kind)) return corners + dvec3(0.0, 0.05 * middle(k), 0.005 * middle(k));
         if (lowerLip(k.kind)) return corners;
         if (k.kind == Kind::Nose && k.p.y < -0.2) return dvec3(0.0, std::abs(k.p.x) > 0.09 ? 0.02 : 0.01, 0.0);
         if (k.kind == Kind::Cheek) return dvec3(0.0, 0.01, 0.0);
         return dvec3(0.0);
       }},
      {"AU12", [](const Key& k) {  // lip corner puller: corners up, out and back
         if (lip(k.kind)) return cornerFlat(k) * dvec3(sgn(u(k)) * 0.045, 0.05, -0.03);
         if (k.kind == Kind::Cheek) return dvec3(k.side * 0.01, 0.025, 0.005);
         if (k.kind == Kind::EyeFoldLower) return dvec3(0.0, 0.006 * lidShape(k), 0.0);
         return dvec3(0.0);
       }},
      {"AU14", [](const Key& k) {  // dimpler: corners tightened inward and back, a dimple beside each
         if (lip(k.kind)) return cornerFlat(k) * dvec3(-sgn(u(k)) * 0.02, 0.008, -0.025);
         // The dimple: the skin just beyond each corner drawn in and back into the cheek.
         if (perioralSkin(k.kind)) return corner(k, 6.0) * dvec3(-sgn(u(k)) * 0.012, 0.006, -0.07);
         if (k.kind == Kind::Cheek) return dvec3(-k.side * 0.005, 0.0, 0.0);
         return dvec3(0.0);
       }},
      {"AU15", [](const Key& k) {  // lip corner depressor
         if (lip(k.kind)) return cornerFlat(k) * dvec3(sgn(u(k)) * 0.005, -0.045, 0.0);
         if (k.kind == Kind::Chin) return dvec3(0.0, -0.005, 0.0);
         return dvec3(0.0);
       }},
      {"AU16", [](const Key& k) {  // lower lip depressor: down and out
         if (lowerLip(k.kind)) {
           const double m = middle(k, 3.0) * (k.kind == Kind::LipBorderLower ? 0.9 : 1.0);
           return dvec3(0.0, -0.04 * m, 0.015 * m);
         }
         if (k.kind == Kind::Chin) return dvec3(0.0, -0.01, 0.0);
         return dvec3(0.0);
       }},
      {"AU17", [](const Key& k) {  // chin raiser: chin boss up, lower lip pushed up
         if (k.kind == Kind::Chin) return dvec3(0.0, 0.035, 0.012);
         if (k.kind == Kind::OutlineJaw) return dvec3(0.0, 0.015 * jawWeight(k), 0.005 * jawWeight(k));
         if (lowerLip(k.kind)) return middle(k) * dvec3(0.0, 0.02, 0.02);
         if (upperLip(k.kind)) return middle(k) * dvec3(0.0, 0.017, 0.005);
         return dvec3(0.0);
       }},
      {"AU18", [](const Key& k) {  // lip pucker: forward and narrower
         if (lip(k.kind)) return dvec3(-0.06 * u(k), 0.0, 0.05 * (1.0 - 0.5 * u(k) * u(k)));
         if (k.kind == Kind::Cheek) return dvec3(-k.side * 0.015, 0.0, 0.0);
         return dvec3(0.0);
       }},
      {"AU20", [](const Key& k) {  // lip stretcher: corners sideways, mouth wider and flatter
         if (lip(k.kind)) {
           dvec3 d(0.05 * u(k) * std::abs(u(k)), -0.012 * cornerFlat(k), -0.015 * std::abs(u(k)));
           if (k.kind == Kind::LipBorderUpper) d.y -= 0.01 * middle(k);
           if (k.kind == Kind::LipBorderLower) d.y += 0.01 * middle(k);
           return d;
         }
         if (k.kind == Kind::Cheek) return dvec3(k.side * 0.015, -0.005, 0.0);
         return dvec3(0.0);
       }},
      {"AU22", [](const Key& k) {  // lip funneler: lips flare out
         if (lip(k.kind)) {
           dvec3 d(-0.03 * u(k), 0.0, 0.045 * middle(k));
           d.y = (upperLip(k.kind) ? 1.0 : -1.0) * (k.kind == Kind::LipInnerUpper || k.kind == Kind::LipInnerLower ? 0.012 : 0.02) * middle(k);
           return d;
         }
         return dvec3(0.0);
       }},
      // AU23 and AU28 scale the lips' heights from the mouth's line (the red thinner as
      // the lips tighten or roll in, never crossing it) and draw the skin round them
      // after them, each its own way.
      {"AU23", [](const Key& k) {  // lip tightener: narrowed, the red thinner, the lips tense and a little forward
         const double h = k.p.y - k.mouthY;
         if (lip(k.kind)) return dvec3(-0.02 * u(k), -0.3 * h, 0.008 * middle(k));
         if (perioralSkin(k.kind)) return dvec3(-0.012 * u(k), -0.08 * h, 0.0);
         return dvec3(0.0);
       }},
      {"AU24", [](const Key& k) {  // lip pressor: lips pressed together
         const dvec3 common(0.0, 0.0, -0.015 * middle(k));
         switch (k.kind) {
           case Kind::LipBorderUpper: return common + dvec3(0.0, -0.015 * middle(k), 0.0);
           case Kind::LipMiddleUpper: return common + dvec3(0.0, -0.008 * middle(k), 0.0);
           case Kind::LipInnerUpper: return common + dvec3(0.0, -0.002 * middle(k), 0.0);
           case Kind::LipBorderLower: return common + dvec3(0.0, 0.018 * middle(k), 0.0);
           case Kind::LipMiddleLower: return common + dvec3(0.0, 0.009 * middle(k), 0.0);
           case Kind::LipInnerLower: return common + dvec3(0.0, 0.002 * middle(k), 0.0);
           default: return dvec3(0.0);
         }
       }},
      {"AU25", [](const Key& k) {  // lips part
         const double m = middle(k, 3.0);
         if (lowerLip(k.kind)) return dvec3(0.0, -0.045 * m * (k.kind == Kind::LipBorderLower ? 0.9 : 1.0), 0.0);
         if (upperLip(k.kind)) return dvec3(0.0, 0.01 * m, 0.0);
         if (k.kind == Kind::Chin) return dvec3(0.0, -0.005, 0.0);
         return dvec3(0.0);
       }},
      {"AU26", [](const Key& k) {  // jaw drop
         return jaw(k, {0.0, -0.13, -0.02}, 0.45);
       }},
      {"AU27", [](const Key& k) {  // mouth stretch: jaw pulled wide open
         dvec3 d = jaw(k, {0.0, -0.28, -0.04}, 0.45);
         if (lip(k.kind)) d.x -= 0.02 * u(k);
         if (upperLip(k.kind)) d.y += 0.015 * middle(k);
         return d;
       }},
      {"AU28", [](const Key& k) {  // lip suck: the lips rolled in over the teeth, the skin drawn after them
         const double h = k.p.y - k.mouthY;
         const bool inner = k.kind == Kind::LipInnerUpper || k.kind == Kind::LipInnerLower;
         if (lip(k.kind)) return dvec3(-0.006 * u(k), -0.8 * h, (inner ? -0.02 : -0.04) * middle(k));
         if (perioralSkin(k.kind)) return dvec3(-0.004 * u(k), -0.4 * h, -0.02 * middle(k));
         return dvec3(0.0);
       }},
      {"AU41", [](const Key& k) { return lids(k, 0.3, 0.0); }},    // lid droop
      {"AU42", [](const Key& k) { return lids(k, 0.7, 0.1); }},    // slit
      {"AU43", [](const Key& k) { return lids(k, 0.85, 0.15); }},  // eyes closed
      {"AU44", [](const Key& k) {  // squint: lids narrowed, lower lid up
         dvec3 d = lids(k, 0.3, 0.25);
         if (k.kind == Kind::Cheek) d += dvec3(0.0, 0.01, 0.0);
         return d;
       }},
      {"AU45", [](const Key& k) { return lids(k, 0.85, 0.15); }},  // blink: closed at its peak
      {"AU46", [](const Key& k) {  // wink: one eye shut hard, its cheek up, its brow down a little
         dvec3 d = lids(k, 0.8, 0.2);
         if (k.kind == Kind::Cheek) d += dvec3(0.0, 0.02, 0.005);
         d += brow(k, {0.0, -0.012, 0.0});
         return d;
       }},
  };
  return table;
}

}  // namespace

std::vector<int> vertexSides(const FaceMesh& mesh) {
  const FaceMesh& generic = genericFace();
  const std::vector<glm::vec3>& at = generic.vertexCount() == mesh.vertexCount() ? generic.positions : mesh.positions;
  constexpr float kMidline = 1e-6f;
  std::vector<int> sides(at.size());
  for (size_t v = 0; v < at.size(); ++v) sides[v] = at[v].x > kMidline ? 1 : at[v].x < -kMidline ? -1 : 0;
  return sides;
}

bool movesPerioralSkin(std::string_view code) { return code == "AU14" || code == "AU23" || code == "AU28"; }

double sideShare(int vertexSide, int side) {
  if (side == 0) return 1.0;
  if (vertexSide == 0) return 0.5;
  return vertexSide == side ? 1.0 : 0.0;
}

const std::vector<AuDefinition>& auDefinitions() {
  static const std::vector<AuDefinition> list = {
      {"AU01", "inner brow raiser", Laterality::AlsoOneSided},
      {"AU02", "outer brow raiser", Laterality::AlsoOneSided},
      {"AU04", "brow lowerer", Laterality::AlsoOneSided},
      {"AU05", "upper lid raiser", Laterality::AlsoOneSided},
      {"AU06", "cheek raiser", Laterality::AlsoOneSided},
      {"AU07", "lid tightener", Laterality::AlsoOneSided},
      {"AU09", "nose wrinkler", Laterality::Bilateral},
      {"AU10", "upper lip raiser", Laterality::AlsoOneSided},
      {"AU12", "lip corner puller", Laterality::AlsoOneSided},
      {"AU14", "dimpler", Laterality::AlsoOneSided},
      {"AU15", "lip corner depressor", Laterality::AlsoOneSided},
      {"AU16", "lower lip depressor", Laterality::AlsoOneSided},
      {"AU17", "chin raiser", Laterality::Bilateral},
      {"AU18", "lip pucker", Laterality::Bilateral},
      {"AU20", "lip stretcher", Laterality::AlsoOneSided},
      {"AU22", "lip funneler", Laterality::Bilateral},
      {"AU23", "lip tightener", Laterality::Bilateral},
      {"AU24", "lip pressor", Laterality::Bilateral},
      {"AU25", "lips part", Laterality::Bilateral},
      {"AU26", "jaw drop", Laterality::Bilateral},
      {"AU27", "mouth stretch", Laterality::Bilateral},
      {"AU28", "lip suck", Laterality::Bilateral},
      {"AU41", "lid droop", Laterality::AlsoOneSided},
      {"AU42", "slit", Laterality::AlsoOneSided},
      {"AU43", "eyes closed", Laterality::AlsoOneSided},
      {"AU44", "squint", Laterality::AlsoOneSided},
      {"AU45", "blink", Laterality::Bilateral},
      {"AU46", "wink", Laterality::OneSidedOnly},
  };
  return list;
}

KeyDisplacements auKeys(const FaceMesh& mesh, std::string_view code, int side) {
  const auto it = rules().find(code);
  if (it == rules().end()) throw Error("action units: no rule for '" + std::string(code) + "'");
  const std::map<uint32_t, Key> keys = describeKeys(mesh);
  const std::vector<int> sides = vertexSides(mesh);
  KeyDisplacements out{std::vector<dvec3>(mesh.vertexCount(), dvec3(0.0)), std::vector<bool>(mesh.vertexCount(), false)};
  // The skin round the lips is a key only of the AUs that move it; the others leave
  // it to the interpolation between the lips and the cheeks, as it always was.
  const bool perioral = movesPerioralSkin(code);
  for (const auto& [v, k] : keys) {
    if (perioralSkin(k.kind) && !perioral) continue;
    out.pinned[v] = true;
    if (k.kind != Kind::Interior) out.delta[v] = sideShare(sides[v], side) * it->second(k);
  }
  // The mouth interior follows the lips: its top row the upper lip's middle, its lower
  // rows the lower lip's, the row between half of each; so an open mouth shows inside.
  auto meanMiddle = [&](const char* row) {
    const auto& r = mesh.row(row);
    dvec3 sum(0.0);
    int n = 0;
    for (size_t i = r.size() / 4; i < r.size() - r.size() / 4; ++i, ++n) sum += out.delta[r[i]];
    return sum / double(n);
  };
  const dvec3 up = meanMiddle("mouth_inner_upper"), down = meanMiddle("mouth_inner_lower");
  const double weightUp[] = {1.0, 0.5, 0.0, 0.0};
  for (const auto& [v, k] : keys)
    if (k.kind == Kind::Interior) {
      const double w = weightUp[k.interiorRow];
      out.delta[v] = sideShare(sides[v], side) * (w * up + (1.0 - w) * down);
      out.delta[v].x = 0.0;  // it only needs to stay behind the opening
    }
  return out;
}

}  // namespace facsimile::face
