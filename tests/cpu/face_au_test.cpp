// Property tests of the Action Units (face/action_units.h, paper §3.2, DESIGN §4):
// every AU moves the basic measurements the way FACS describes, one-sided variants
// leave the other half of the face exactly in place, and no AU or expression at any
// intensity in [0, 1] flips a triangle of the skin, lids or lips in the frontal view
// or pushes a lip or lid margin through the opposite one. Also the basis's names,
// linearity, the head rotations, and the intensity parser's refusals.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <set>
#include <string>

#include "core/error.h"
#include "face/action_units.h"
#include "face/expressions.h"
#include "face/generic_face.h"
#include "face/measurements.h"
#include "face_test_support.h"

namespace facsimile::face {
namespace {

const FaceMesh& mesh() { return genericFace(); }
const AuBasis& basis() { return genericAuBasis(); }

FaceMeasurements measured(const AuIntensities& aus) { return measure(mesh(), deform(mesh(), basis(), aus)); }
FaceMeasurements neutral() { return measured({}); }

TEST(ActionUnits, BasisHasEveryRequiredTargetWithOneSidedVariants) {
  const std::vector<std::string> required = {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10",
                                             "AU12", "AU14", "AU15", "AU16", "AU17", "AU18", "AU20", "AU22",
                                             "AU23", "AU24", "AU25", "AU26", "AU27", "AU28", "AU41", "AU42",
                                             "AU43", "AU44", "AU45"};
  for (const auto& n : required) EXPECT_GE(basis().index(n), 0) << n;
  for (const char* n : {"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU12", "AU14", "AU15", "AU20", "AU41",
                        "AU43"}) {
    EXPECT_GE(basis().index(std::string(n) + "_L"), 0) << n;
    EXPECT_GE(basis().index(std::string(n) + "_R"), 0) << n;
  }
  EXPECT_GE(basis().index("AU46_L"), 0);
  EXPECT_GE(basis().index("AU46_R"), 0);
  EXPECT_EQ(basis().index("AU46"), -1);
  std::set<std::string> names;
  for (const AuTarget& t : basis().targets) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    ASSERT_EQ(t.delta.size(), mesh().vertexCount()) << t.name;
    float largest = 0;
    for (const glm::vec3& d : t.delta) {
      EXPECT_TRUE(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)) << t.name;
      largest = std::max(largest, glm::length(d));
    }
    EXPECT_GT(largest, 0.004f) << t.name << " moves nothing";
    EXPECT_LT(largest, 0.35f) << t.name << " moves something implausibly far";
  }
  for (const char* head : {"AU51", "AU52", "AU53", "AU54", "AU55", "AU56"})
    EXPECT_NE(std::find(auNames().begin(), auNames().end(), head), auNames().end());
}

TEST(ActionUnits, DeformIsNeutralPlusWeightedDeltas) {
  EXPECT_EQ(deform(mesh(), basis(), {}), mesh().positions);
  EXPECT_EQ(deform(mesh(), basis(), {{"AU12", 0.0f}}), mesh().positions);
  const auto half = deform(mesh(), basis(), {{"AU12", 0.5f}, {"AU26", 0.25f}});
  const auto& a = basis().targets[basis().index("AU12")].delta;
  const auto& b = basis().targets[basis().index("AU26")].delta;
  for (size_t v = 0; v < half.size(); ++v)
    EXPECT_LT(glm::length(half[v] - (mesh().positions[v] + 0.5f * a[v] + 0.25f * b[v])), 1e-6f);
  EXPECT_THROW(deform(mesh(), basis(), {{"AU99", 1.0f}}), InputError);
}

// DESIGN §4's table, as measurements.
TEST(ActionUnits, BrowsMoveTheWayFacsSays) {
  const FaceMeasurements n = neutral();
  for (const char* au : {"AU01", "AU02"}) {
    const FaceMeasurements m = measured({{au, 1.0f}});
    EXPECT_GT(m.left.browHeight - n.left.browHeight, 0.02f) << au;
    EXPECT_GT(m.right.browHeight - n.right.browHeight, 0.02f) << au;
  }
  const FaceMeasurements low = measured({{"AU04", 1.0f}});
  EXPECT_LT(low.left.browHeight - n.left.browHeight, -0.02f);
  EXPECT_LT(low.right.browHeight - n.right.browHeight, -0.02f);
  // AU04 also draws the brows together.
  const auto p = deform(mesh(), basis(), {{"AU04", 1.0f}});
  const float gap0 = mesh().point("brow_left_inner").x - mesh().point("brow_right_inner").x;
  const float gap1 = p[mesh().vertex("brow_left_inner")].x - p[mesh().vertex("brow_right_inner")].x;
  EXPECT_LT(gap1, gap0 - 0.03f);
  // AU01 lifts the inner end more than the outer, AU02 the outer more than the inner.
  auto rise = [&](const char* au, const char* point) {
    return deform(mesh(), basis(), {{au, 1.0f}})[mesh().vertex(point)].y - mesh().point(point).y;
  };
  EXPECT_GT(rise("AU01", "brow_left_inner"), rise("AU01", "brow_left_outer") + 0.03f);
  EXPECT_GT(rise("AU02", "brow_left_outer"), rise("AU02", "brow_left_inner") + 0.03f);
  // The forehead above a raised brow goes up with it, less and less towards the hairline.
  const auto raised = deform(mesh(), basis(), {{"AU01", 1.0f}});
  const uint32_t top = mesh().vertex("forehead_top");
  EXPECT_EQ(raised[top], mesh().positions[top]);
}

TEST(ActionUnits, LidsOpenAndClose) {
  const FaceMeasurements n = neutral();
  const FaceMeasurements open = measured({{"AU05", 1.0f}});
  EXPECT_GT(open.left.eyeHeight - n.left.eyeHeight, 0.02f);
  EXPECT_GT(open.left.eyeLid - n.left.eyeLid, 0.02f);
  EXPECT_NEAR(open.left.browHeight, n.left.browHeight, 1e-6f);  // the lids alone
  for (const char* au : {"AU43", "AU45"}) {
    const FaceMeasurements shut = measured({{au, 1.0f}});
    for (const EyeMeasurements& e : {shut.left, shut.right}) {
      EXPECT_NEAR(e.eyeHeight, 0.0f, 0.002f) << au;
      EXPECT_GE(e.eyeHeight, -1e-5f) << au;
    }
  }
  EXPECT_NEAR(measured({{"AU46_L", 1.0f}}).left.eyeHeight, 0.0f, 0.002f);
  EXPECT_NEAR(measured({{"AU46_L", 1.0f}}).right.eyeHeight, n.right.eyeHeight, 1e-6f);
  // Droop < slit < closed, each lower than neutral.
  const float droop = measured({{"AU41", 1.0f}}).left.eyeHeight, slit = measured({{"AU42", 1.0f}}).left.eyeHeight;
  EXPECT_LT(droop, n.left.eyeHeight - 0.01f);
  EXPECT_LT(slit, droop - 0.01f);
  EXPECT_GT(slit, 0.005f);
  for (const char* au : {"AU06", "AU07", "AU44"}) EXPECT_LT(measured({{au, 1.0f}}).left.eyeHeight, n.left.eyeHeight - 0.005f) << au;
}

TEST(ActionUnits, MouthMovesTheWayFacsSays) {
  const FaceMeasurements n = neutral();
  const FaceMeasurements drop = measured({{"AU26", 1.0f}}), stretch = measured({{"AU27", 1.0f}});
  EXPECT_GT(drop.sy - n.sy, 0.08f);
  EXPECT_GT(stretch.sy - drop.sy, 0.1f);
  EXPECT_GT(measured({{"AU25", 1.0f}}).sy - n.sy, 0.03f);
  const FaceMeasurements smile = measured({{"AU12", 1.0f}});
  EXPECT_GT(smile.cornerLeft - n.cornerLeft, 0.03f);
  EXPECT_GT(smile.cornerRight - n.cornerRight, 0.03f);
  EXPECT_GT(smile.sx - n.sx, 0.06f);
  const FaceMeasurements down = measured({{"AU15", 1.0f}});
  EXPECT_LT(down.cornerLeft - n.cornerLeft, -0.03f);
  EXPECT_LT(down.cornerRight - n.cornerRight, -0.03f);
  const FaceMeasurements pucker = measured({{"AU18", 1.0f}});
  EXPECT_LT(pucker.sx - n.sx, -0.08f);
  EXPECT_GT(pucker.sz - n.sz, 0.02f);
  EXPECT_GT(measured({{"AU20", 1.0f}}).sx - n.sx, 0.06f);
  EXPECT_LT(measured({{"AU14", 1.0f}}).sx - n.sx, -0.02f);
  // The tightener draws the lips in as it thins them; the pressor squeezes them with
  // the corners where they were (what the tracker tells the two apart by).
  EXPECT_LT(measured({{"AU23", 1.0f}}).sx - n.sx, -0.02f);
  EXPECT_NEAR(measured({{"AU24", 1.0f}}).sx, n.sx, 0.002f);
  EXPECT_GT(measured({{"AU10", 1.0f}}).syUpper - n.syUpper, 0.03f);
  EXPECT_GT(measured({{"AU16", 1.0f}}).syLower - n.syLower, 0.03f);
  EXPECT_GT(measured({{"AU22", 1.0f}}).sz - n.sz, 0.02f);
  // The red of the lips thinner: the outer lip lines come towards the opening.
  auto thickness = [&](const AuIntensities& aus) {
    const auto p = deform(mesh(), basis(), aus);
    return (p[mesh().vertex("upper_lip_outer")].y - p[mesh().vertex("upper_lip_inner")].y) +
           (p[mesh().vertex("lower_lip_inner")].y - p[mesh().vertex("lower_lip_outer")].y);
  };
  for (const char* au : {"AU23", "AU24", "AU28"}) EXPECT_LT(thickness({{au, 1.0f}}), thickness({}) - 0.02f) << au;
  // AU17 pushes the chin and the lower lip up; AU09 lifts the nose wings.
  auto rise = [&](const char* au, const char* point) {
    return deform(mesh(), basis(), {{au, 1.0f}})[mesh().vertex(point)].y - mesh().point(point).y;
  };
  EXPECT_GT(rise("AU17", "lower_lip_outer"), 0.01f);
  EXPECT_GT(rise("AU09", "nose_left_wing"), 0.015f);
  // The jaw drop does not move the upper lip's middle.
  EXPECT_NEAR(rise("AU26", "upper_lip_inner"), 0.0f, 1e-4f);
  EXPECT_LT(rise("AU26", "contour_05"), -0.1f);
}

// Moving the upper lip must not drag the lower, nor the upper lid the lower lid.
TEST(ActionUnits, RegionsDoNotDragEachOther) {
  const auto& up = basis().targets[basis().index("AU10")].delta;
  EXPECT_GT(up[mesh().vertex("upper_lip_inner")].y, 0.03f);
  EXPECT_EQ(up[mesh().vertex("lower_lip_inner")], glm::vec3(0.0f));
  const auto& lid = basis().targets[basis().index("AU05")].delta;
  EXPECT_GT(lid[mesh().vertex("eye_left_top")].y, 0.02f);
  for (uint32_t v : mesh().row("eye_left_margin_lower")) EXPECT_EQ(lid[v], glm::vec3(0.0f));
  for (uint32_t v : mesh().row("eyeball_left")) EXPECT_EQ(lid[v], glm::vec3(0.0f));
}

// A one-sided variant moves its side and leaves every vertex of the other side
// exactly where it was.
TEST(ActionUnits, OneSidedVariantsMoveOnlyTheirSide) {
  int checked = 0;
  for (const AuTarget& t : basis().targets) {
    const bool left = t.name.ends_with("_L"), right = t.name.ends_with("_R");
    if (!left && !right) continue;
    ++checked;
    float own = 0;
    for (size_t v = 0; v < t.delta.size(); ++v) {
      const float x = mesh().positions[v].x;
      if ((left && x < 0) || (right && x > 0)) {
        EXPECT_EQ(t.delta[v], glm::vec3(0.0f)) << t.name << " vertex " << v;
      }
      if ((left && x > 0) || (right && x < 0)) own = std::max(own, glm::length(t.delta[v]));
    }
    EXPECT_GT(own, 0.004f) << t.name;
  }
  EXPECT_GE(checked, 30);
  const FaceMeasurements n = neutral(), smile = measured({{"AU12_L", 1.0f}});
  EXPECT_GT(smile.cornerLeft - n.cornerLeft, 0.03f);
  EXPECT_NEAR(smile.cornerRight, n.cornerRight, 0.006f);  // the midline moves half, nothing more
  const FaceMeasurements brow = measured({{"AU02_R", 1.0f}});
  EXPECT_GT(brow.right.browHeight - n.right.browHeight, 0.02f);
  EXPECT_EQ(brow.left.browHeight, n.left.browHeight);
}

// The face's two halves do the same for a bilateral AU: mirror images.
TEST(ActionUnits, BilateralTargetsAreSymmetric) {
  for (const char* au : {"AU01", "AU04", "AU12", "AU20", "AU43"}) {
    const FaceMeasurements m = measured({{au, 1.0f}});
    EXPECT_NEAR(m.left.browHeight, m.right.browHeight, 1e-4f) << au;
    EXPECT_NEAR(m.left.eyeHeight, m.right.eyeHeight, 1e-4f) << au;
    EXPECT_NEAR(m.cornerLeft, m.cornerRight, 1e-4f) << au;
    EXPECT_NEAR(m.sxLeft, m.sxRight, 1e-4f) << au;
  }
}

// The soundness checks (face_test_support.h) on the generic face.
std::vector<std::string> faults(const std::vector<glm::vec3>& p) { return test_support::faults(mesh(), p); }

TEST(ActionUnits, NoAuAtAnyIntensityFlipsATriangleOrCrossesALipOrLid) {
  EXPECT_TRUE(faults(mesh().positions).empty());
  for (const AuTarget& t : basis().targets)
    for (float w : {0.25f, 0.5f, 0.75f, 1.0f}) {
      const auto f = faults(deform(mesh(), basis(), {{t.name, w}}));
      EXPECT_TRUE(f.empty()) << t.name << "=" << w << ": " << f.size() << " faults, first: " << (f.empty() ? "" : f[0]);
    }
}

TEST(ActionUnits, NoExpressionAtAnyIntensityFlipsOrCrosses) {
  for (const std::string& name : expressionNames())
    for (float w : {0.25f, 0.5f, 0.75f, 1.0f}) {
      AuIntensities aus = expression(name);
      for (auto& [au, v] : aus) v *= w;
      const auto f = faults(deform(mesh(), basis(), aus));
      EXPECT_TRUE(f.empty()) << name << "×" << w << ": " << f.size() << " faults, first: " << (f.empty() ? "" : f[0]);
    }
}

// Head movements are rigid rotations about the neck, in the named directions.
TEST(ActionUnits, HeadMovementsRotateTheWholeFace) {
  const glm::vec3 tip = mesh().point("nose_tip"), top = mesh().point("forehead_top");
  auto moved = [&](const char* au, const char* point) {
    return deform(mesh(), basis(), {{au, 1.0f}})[mesh().vertex(point)];
  };
  EXPECT_GT(moved("AU51", "nose_tip").x - tip.x, 0.2f);   // turn to the subject's left
  EXPECT_LT(moved("AU52", "nose_tip").x - tip.x, -0.2f);
  EXPECT_GT(moved("AU53", "nose_tip").y - tip.y, 0.2f);   // head up
  EXPECT_LT(moved("AU54", "nose_tip").y - tip.y, -0.2f);
  EXPECT_GT(moved("AU55", "forehead_top").x - top.x, 0.3f);  // tilt to the left
  EXPECT_LT(moved("AU56", "forehead_top").x - top.x, -0.3f);
  // Rigid: every distance kept; 30° at unit intensity.
  const auto turned = deform(mesh(), basis(), {{"AU51", 1.0f}, {"AU53", 0.5f}, {"AU56", 0.3f}});
  for (size_t v = 1; v < turned.size(); v += 7)
    EXPECT_NEAR(glm::length(turned[v] - turned[0]), glm::length(mesh().positions[v] - mesh().positions[0]), 1e-5f);
  const glm::vec3 a = glm::normalize(tip - kNeckPivot), b = glm::normalize(moved("AU51", "nose_tip") - kNeckPivot);
  const glm::vec3 ay = glm::normalize(glm::vec3(a.x, 0, a.z)), by = glm::normalize(glm::vec3(b.x, 0, b.z));
  EXPECT_NEAR(std::acos(glm::dot(ay, by)) * 180.0f / 3.14159265f, kHeadAngleDegrees, 0.01f);
  // The measurements live in the face's own frame: a turned head measures the same.
  const FaceMeasurements still = measured({{"AU12", 1.0f}}), turnedSmile = measured({{"AU12", 1.0f}, {"AU51", 1.0f}, {"AU54", 0.7f}});
  EXPECT_NEAR(still.sx, turnedSmile.sx, 1e-5f);
  EXPECT_NEAR(still.cornerLeft, turnedSmile.cornerLeft, 1e-5f);
  EXPECT_NEAR(still.left.browHeight, turnedSmile.left.browHeight, 1e-5f);
}

TEST(ActionUnits, ParseAuList) {
  const AuIntensities a = parseAuList("AU12=0.8, AU6=0.5,au46_l=1");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_FLOAT_EQ(a.at("AU12"), 0.8f);
  EXPECT_FLOAT_EQ(a.at("AU06"), 0.5f);
  EXPECT_FLOAT_EQ(a.at("AU46_L"), 1.0f);
  EXPECT_TRUE(parseAuList("").empty());
  EXPECT_FLOAT_EQ(parseAuList("AU12=4", AuScale::OpenFace).at("AU12"), 0.8f);
  EXPECT_FLOAT_EQ(fromOpenFaceScale(5.0f), 1.0f);
  EXPECT_THROW(fromOpenFaceScale(5.5f), InputError);
  EXPECT_THROW(fromOpenFaceScale(-0.1f), InputError);
  auto refusal = [](const char* text, AuScale scale = AuScale::Unit) {
    try {
      parseAuList(text, scale);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("AU99=1").find("unknown Action Unit 'AU99'"), std::string::npos);
  EXPECT_NE(refusal("AU46=1").find("one-sided"), std::string::npos);
  EXPECT_NE(refusal("AU09_L=1").find("unknown"), std::string::npos);  // AU09 has no one-sided variant
  EXPECT_NE(refusal("AU12=abc").find("not a number"), std::string::npos);
  EXPECT_NE(refusal("AU12=").find("not a number"), std::string::npos);
  EXPECT_NE(refusal("AU12=0.5x").find("not a number"), std::string::npos);
  EXPECT_NE(refusal("AU12=1.5").find("outside 0..1"), std::string::npos);
  EXPECT_NE(refusal("AU12=-0.1").find("outside 0..1"), std::string::npos);
  EXPECT_NE(refusal("AU12=6", AuScale::OpenFace).find("outside 0..5"), std::string::npos);
  EXPECT_NE(refusal("AU12=0.5,AU12=0.2").find("twice"), std::string::npos);
  EXPECT_NE(refusal("AU12").find("NAME=VALUE"), std::string::npos);
  EXPECT_NE(refusal("AU12=1,,AU06=1").find("empty entry"), std::string::npos);
}

TEST(ActionUnits, ExpressionsAreTheSixPrototypes) {
  ASSERT_EQ(expressionNames().size(), 6u);
  auto has = [](const char* e, std::initializer_list<const char*> aus) {
    const AuIntensities x = expression(e);
    EXPECT_EQ(x.size(), aus.size()) << e;
    for (const char* au : aus) EXPECT_GT(x.count(au) ? x.at(au) : 0.0f, 0.0f) << e << " " << au;
  };
  has("happiness", {"AU06", "AU12"});
  has("sadness", {"AU01", "AU04", "AU15"});
  has("surprise", {"AU01", "AU02", "AU05", "AU26"});
  has("fear", {"AU01", "AU02", "AU04", "AU05", "AU07", "AU20", "AU26"});
  has("anger", {"AU04", "AU05", "AU07", "AU23"});
  has("disgust", {"AU09", "AU15", "AU16"});
  EXPECT_THROW(expression("contempt"), InputError);
  const FaceMeasurements n = neutral();
  EXPECT_GT(measured(expression("happiness")).cornerLeft, n.cornerLeft + 0.03f);
  EXPECT_GT(measured(expression("surprise")).sy, n.sy + 0.08f);
  EXPECT_LT(measured(expression("anger")).left.browHeight, n.left.browHeight - 0.02f);
}

}  // namespace
}  // namespace facsimile::face
