// Action Units driven together (face/action_units.h): a tracker scores several AUs a
// frame, bilateral and one-sided ones included, so deform() must give a sound face
// for any combination of intensities in [0, 1]. Checked here: a bilateral AU and its
// one-sided variant add per side and saturate at 1; random and known-bad combinations
// neither flip a triangle nor push a lid or lip margin through the opposite one; the
// limit that prevents it leaves combinations that never cross exactly linear; and on
// a fitted face, whose midline is not at x = 0, one-sided targets split the face where
// they split the generic one.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "face/action_units.h"
#include "face/au_catalog.h"
#include "face/expressions.h"
#include "face/generic_face.h"
#include "face/measurements.h"
#include "face_test_support.h"

namespace facsimile::face {
namespace {

const FaceMesh& mesh() { return genericFace(); }
const AuBasis& basis() { return genericAuBasis(); }

std::vector<glm::vec3> linearSum(const std::vector<std::pair<std::string, float>>& terms) {
  std::vector<glm::vec3> p = mesh().positions;
  for (const auto& [name, w] : terms) {
    const auto& d = basis().targets.at(basis().index(name)).delta;
    for (size_t v = 0; v < p.size(); ++v) p[v] += w * d[v];
  }
  return p;
}

float largestDifference(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  float worst = 0;
  for (size_t v = 0; v < a.size(); ++v) worst = std::max(worst, glm::length(a[v] - b[v]));
  return worst;
}

std::string describe(const AuIntensities& aus) {
  std::string s;
  for (const auto& [n, w] : aus) s += (s.empty() ? "" : ",") + n + "=" + std::to_string(w);
  return s;
}

void expectSound(const AuIntensities& aus) {
  const auto f = test_support::faults(mesh(), deform(mesh(), basis(), aus));
  EXPECT_TRUE(f.empty()) << describe(aus) << ": " << test_support::summary(f);
}

// ---- A bilateral AU and its one-sided variant -----------------------------------------

// Side s of AU X moves at min(1, X + X_s): the two add, and a side saturates at 1.
TEST(ActionUnitCombinations, BilateralAndOneSidedAddPerSideAndSaturate) {
  for (const char* au : {"AU01", "AU02", "AU12", "AU20", "AU43"}) {
    const std::string x = au, l = x + "_L", r = x + "_R";
    // Saturated: X at 1 with a side at 1 is X at 1, exactly — not that side at 2.
    const auto alone = deform(mesh(), basis(), {{x, 1.0f}});
    EXPECT_EQ(largestDifference(deform(mesh(), basis(), {{x, 1.0f}, {l, 1.0f}}), alone), 0.0f) << au;
    EXPECT_EQ(largestDifference(deform(mesh(), basis(), {{x, 1.0f}, {l, 0.4f}, {r, 1.0f}}), alone), 0.0f) << au;
    // One of them alone: unchanged, neutral + w·delta.
    EXPECT_LT(largestDifference(deform(mesh(), basis(), {{l, 0.6f}}), linearSum({{l, 0.6f}})), 1e-6f) << au;
  }
  // Below saturation the sides simply add (AU12: 0.5 + 0.3 on the left).
  EXPECT_LT(largestDifference(deform(mesh(), basis(), {{"AU12", 0.5f}, {"AU12_L", 0.3f}}),
                              linearSum({{"AU12", 0.5f}, {"AU12_L", 0.3f}})),
            1e-6f);
  // Left saturates: min(1, 0.8 + 0.5) = 1 on the left, 0.8 on the right — the
  // bilateral target at 0.8 and the left one for the remaining 0.2.
  EXPECT_LT(largestDifference(deform(mesh(), basis(), {{"AU12", 0.8f}, {"AU12_L", 0.5f}}),
                              linearSum({{"AU12", 0.8f}, {"AU12_L", 0.2f}})),
            1e-6f);
  // Each side on its own: min(1, .7+.2) = .9 on the left, min(1, .7+.6) = 1 on the right.
  EXPECT_LT(largestDifference(deform(mesh(), basis(), {{"AU12", 0.7f}, {"AU12_L", 0.2f}, {"AU12_R", 0.6f}}),
                              linearSum({{"AU12", 0.7f}, {"AU12_L", 0.2f}, {"AU12_R", 0.3f}})),
            1e-6f);
  // The measured result: the doubled lid no longer passes the lower one.
  const FaceMeasurements m = measure(mesh(), deform(mesh(), basis(), {{"AU43", 1.0f}, {"AU43_L", 1.0f}}));
  EXPECT_GE(m.left.eyeHeight, -1e-5f);
  EXPECT_NEAR(m.left.eyeHeight, 0.0f, 0.002f);
  // The parser accepts the pair: it is what a tracker produces.
  const AuIntensities parsed = parseAuList("AU43=1,AU43_L=1");
  EXPECT_EQ(parsed.size(), 2u);
}

// ---- Any combination stays sound ------------------------------------------------------

TEST(ActionUnitCombinations, KnownCrossingCombinationsAreSound) {
  const std::vector<AuIntensities> combos = {
      {{"AU43", 1}, {"AU43_L", 1}},
      {{"AU12", 1}, {"AU12_L", 1}},
      {{"AU20", 1}, {"AU20_L", 1}},
      {{"AU01", 1}, {"AU01_L", 1}, {"AU02", 1}, {"AU02_L", 1}},
      {{"AU46_L", 1}, {"AU43_L", 1}, {"AU05_L", 1}},
      {{"AU43", 1}, {"AU45", 1}},
      {{"AU41", 1}, {"AU42", 1}, {"AU43", 1}, {"AU44", 1}, {"AU45", 1}, {"AU46_L", 1}, {"AU46_R", 1}},
      {{"AU06", 1}, {"AU07", 1}, {"AU43", 1}, {"AU44", 1}},
      {{"AU24", 1}, {"AU26", 1}},
      {{"AU28", 1}, {"AU25", 1}},
      {{"AU23", 1}, {"AU27", 1}},
      {{"AU23", 1}, {"AU24", 1}, {"AU28", 1}, {"AU17", 1}},
      {{"AU10", 1}, {"AU12", 1}, {"AU15", 1}, {"AU16", 1}, {"AU17", 1}, {"AU20", 1}, {"AU25", 1}, {"AU27", 1}},
  };
  for (const AuIntensities& aus : combos) expectSound(aus);
}

TEST(ActionUnitCombinations, EveryExpressionWithEveryLidAuIsSound) {
  std::vector<std::string> lidAus;
  for (const AuTarget& t : basis().targets)
    for (const char* lid : {"AU05", "AU06", "AU07", "AU41", "AU42", "AU43", "AU44", "AU45", "AU46"})
      if (t.name.starts_with(lid)) lidAus.push_back(t.name);
  ASSERT_GE(lidAus.size(), 20u);
  for (const std::string& e : expressionNames())
    for (const std::string& lid : lidAus) {
      AuIntensities aus = expression(e);
      for (auto& [n, w] : aus) w = 1.0f;
      aus[lid] = 1.0f;
      expectSound(aus);
    }
}

// 2000 random subsets of 2-8 targets at random intensities (fixed seed, so a failure
// reproduces), plus the same subsets all at 1, the hardest case.
TEST(ActionUnitCombinations, RandomCombinationsAreSound) {
  std::mt19937 rng(20240613);
  std::uniform_int_distribution<size_t> pick(0, basis().targets.size() - 1);
  std::uniform_int_distribution<int> count(2, 8);
  std::uniform_real_distribution<float> intensity(0.0f, 1.0f);
  int unsound = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    AuIntensities aus, full;
    const int n = count(rng);
    while (static_cast<int>(aus.size()) < n) {
      const std::string& name = basis().targets[pick(rng)].name;
      aus[name] = intensity(rng);
      full[name] = 1.0f;
    }
    for (const AuIntensities* a : {&aus, &full}) {
      const auto f = test_support::faults(mesh(), deform(mesh(), basis(), *a));
      if (!f.empty() && ++unsound <= 10) ADD_FAILURE() << describe(*a) << ": " << test_support::summary(f);
    }
  }
  EXPECT_EQ(unsound, 0);
}

// The limit acts only where a margin would cross: what never crosses stays linear.
TEST(ActionUnitCombinations, LimitLeavesSoundCombinationsLinear) {
  for (const std::string& e : expressionNames()) {
    std::vector<std::pair<std::string, float>> terms;
    for (const auto& [n, w] : expression(e)) terms.emplace_back(n, w);
    EXPECT_LT(largestDifference(deform(mesh(), basis(), expression(e)), linearSum(terms)), 1e-6f) << e;
  }
  // Every single target at full strength: exactly its delta, none of the limits acts.
  for (const AuTarget& t : basis().targets)
    EXPECT_LT(largestDifference(deform(mesh(), basis(), {{t.name, 1.0f}}), linearSum({{t.name, 1.0f}})), 1e-6f) << t.name;
  // Opposing muscles: AU05 lifts the upper lid as AU43 lowers it, they do not meet.
  EXPECT_LT(largestDifference(deform(mesh(), basis(), {{"AU05", 1}, {"AU43", 1}}), linearSum({{"AU05", 1}, {"AU43", 1}})),
            1e-6f);
  // A blink on closed eyes: still closed, just touching; the mouth untouched.
  const auto both = deform(mesh(), basis(), {{"AU43", 1}, {"AU45", 1}});
  const FaceMeasurements m = measure(mesh(), both);
  for (const EyeMeasurements& eye : {m.left, m.right}) {
    EXPECT_GE(eye.eyeHeight, -1e-5f);
    EXPECT_NEAR(eye.eyeHeight, 0.0f, 0.002f);
  }
  for (uint32_t v : mesh().row("mouth_inner_upper")) EXPECT_EQ(both[v], mesh().positions[v]);
}

// A basis assembled from targets alone (a .glb's morph targets) on a mesh without
// rows (what the .glb reader gives) limits as the built one does: the rows are the
// generic face's, whose vertex order the mesh keeps.
TEST(ActionUnitCombinations, BasisFromTargetsAloneIsLimitedTheSame) {
  AuBasis bare{basis().targets, {}};
  FaceMesh noRows = mesh();
  noRows.rows.clear();
  for (const AuIntensities& aus : {AuIntensities{{"AU43", 1}, {"AU45", 1}}, AuIntensities{{"AU23", 1}, {"AU24", 1}, {"AU28", 1}},
                                   AuIntensities{{"AU15", 1}, {"AU18", 1}, {"AU41_L", 1}}}) {
    EXPECT_EQ(largestDifference(deform(noRows, bare, aus), deform(mesh(), basis(), aus)), 0.0f) << describe(aus);
    prepareAuBasis(noRows, bare);
    EXPECT_EQ(largestDifference(deform(noRows, bare, aus), deform(mesh(), basis(), aus)), 0.0f) << describe(aus);
  }
}

// The openings are limited independently: no target moves both a lid and the lips.
TEST(ActionUnitCombinations, NoTargetMovesBothALidAndTheLips) {
  const AuCombination& c = basis().combination;
  ASSERT_EQ(c.limits.size(), 3u);
  std::vector<int> eye(basis().targets.size(), 0), lips(basis().targets.size(), 0);
  for (const MarginLimit& l : c.limits)
    for (const MarginLimit::Mover& m : l.movers) (l.side != 0 ? eye : lips)[m.target] = 1;
  for (size_t t = 0; t < eye.size(); ++t) EXPECT_FALSE(eye[t] && lips[t]) << basis().targets[t].name;
  EXPECT_GE(std::count(eye.begin(), eye.end(), 1), 15);
  EXPECT_GE(std::count(lips.begin(), lips.end(), 1), 10);
}

// ---- Sides on a fitted face -----------------------------------------------------------

// A fitted face has the generic's vertices in the same order but its own positions:
// here the generic scaled, stretched a little and shifted off x = 0, so its midline
// vertices sit at x = 0.03 rather than on the origin.
FaceMesh shiftedFace() {
  FaceMesh f = mesh();
  for (glm::vec3& p : f.positions) p = glm::vec3(1.1f * p.x + 0.03f, 1.05f * p.y - 0.02f, 1.08f * p.z);
  return f;
}

TEST(ActionUnitCombinations, SidesOfAFittedFaceAreTheGenericFacesSides) {
  const FaceMesh fitted = shiftedFace();
  const AuBasis fittedBasis = buildAuBasis(fitted);
  ASSERT_EQ(fittedBasis.targets.size(), basis().targets.size());
  for (const char* au : {"AU10", "AU16", "AU20"})  // each moves midline lip points
    for (const char* suffix : {"_L", "_R"}) {
      const std::string name = std::string(au) + suffix;
      const bool left = suffix[1] == 'L';
      const auto& one = fittedBasis.targets[fittedBasis.index(name)].delta;
      const auto& both = fittedBasis.targets[fittedBasis.index(au)].delta;
      const auto& genericOne = basis().targets[basis().index(name)].delta;
      const auto& genericBoth = basis().targets[basis().index(au)].delta;
      int midline = 0;
      for (size_t v = 0; v < mesh().vertexCount(); ++v) {
        const float x = mesh().positions[v].x;  // the side is the generic face's
        if (left ? x < 0.0f : x > 0.0f) {
          EXPECT_EQ(one[v], glm::vec3(0.0f)) << name << " moves vertex " << v << " of the other side";
        }
        // A midline key (the lips', the nose's, the chin's) moves half of the
        // bilateral motion, on the fitted face as on the generic one.
        const bool key = fitted.parts[v] == Part::UpperLip || fitted.parts[v] == Part::LowerLip;
        if (x == 0.0f && key && glm::length(both[v]) > 1e-4f) {
          ++midline;
          EXPECT_LT(glm::length(one[v] - 0.5f * both[v]), 1e-6f) << name << " vertex " << v;
          EXPECT_LT(glm::length(genericOne[v] - 0.5f * genericBoth[v]), 1e-6f) << name << " vertex " << v;
        }
      }
      EXPECT_GE(midline, 2) << name;
    }
  // Measured: the left smile lifts the left corner and leaves the right one exactly.
  const std::vector<glm::vec3> smile = deform(fitted, fittedBasis, {{"AU12_L", 1.0f}});
  const uint32_t cl = fitted.vertex("mouth_left_corner"), cr = fitted.vertex("mouth_right_corner");
  EXPECT_GT(smile[cl].y - fitted.positions[cl].y, 0.03f);
  EXPECT_EQ(smile[cr], fitted.positions[cr]);
}

// A mesh that is not a fit of the generic face (another vertex count) is split on its
// own x: here the generic face less its last vertex, every side as its x says.
TEST(ActionUnitCombinations, AnotherMeshIsSplitOnItsOwnX) {
  FaceMesh other = shiftedFace();
  other.positions.pop_back();
  const std::vector<int> sides = vertexSides(other);
  ASSERT_EQ(sides.size(), other.vertexCount());
  for (size_t v = 0; v < sides.size(); ++v)
    EXPECT_EQ(sides[v], other.positions[v].x > 1e-6f ? 1 : other.positions[v].x < -1e-6f ? -1 : 0) << v;
  const std::vector<int> fittedSides = vertexSides(shiftedFace());
  for (size_t v = 0; v < fittedSides.size(); ++v)
    EXPECT_EQ(fittedSides[v], mesh().positions[v].x > 1e-6f ? 1 : mesh().positions[v].x < -1e-6f ? -1 : 0) << v;
}

TEST(FaceAuCombination, APairOutOfOrderInTheNeutralStopsNothing) {
  // A fitted face whose middle row of the upper lip sits above its border at one place
  // (a fit's spline spiking the lips' middle): the AUs that close that pair still move
  // the face, as far as the sum of their targets takes it.
  FaceMesh spiked = genericFace();
  const auto& middle = spiked.row("mouth_middle_upper");
  const auto& border = spiked.row("mouth_border_upper");
  const size_t i = middle.size() / 2;
  spiked.positions[middle[i]].y = spiked.positions[border[i]].y + 0.01f;
  const AuBasis b = buildAuBasis(spiked);
  for (const char* au : {"AU20", "AU24"}) {
    SCOPED_TRACE(au);
    const std::vector<glm::vec3> moved = deform(spiked, b, {{au, 1.0f}});
    std::vector<glm::vec3> sum = spiked.positions;
    const auto& d = b.targets.at(b.index(au)).delta;
    for (size_t v = 0; v < sum.size(); ++v) sum[v] += d[v];
    EXPECT_GT(largestDifference(moved, spiked.positions), 0.01f);
    EXPECT_LT(largestDifference(moved, sum), 1e-6f);
  }
}

}  // namespace
}  // namespace facsimile::face
