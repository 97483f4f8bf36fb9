// The generic face's sanity (face/generic_face.h, paper §3.1): its size, that every
// triangle faces the viewer with positive area, that it has no duplicate vertices,
// that its skin covers the outline exactly once (no overlap, no gap) apart from the
// eye and mouth openings, that its 39 fitting points sit where their names say, and
// that lips and lids are separate rows that meet only at the corners.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "face/feature_points.h"
#include "face/generic_face.h"

namespace facsimile::face {
namespace {

double signedArea(const FaceMesh& m, size_t t) {
  const glm::vec3 &a = m.positions[m.indices[3 * t]], &b = m.positions[m.indices[3 * t + 1]],
                  &c = m.positions[m.indices[3 * t + 2]];
  return 0.5 * ((double(b.x) - a.x) * (double(c.y) - a.y) - (double(b.y) - a.y) * (double(c.x) - a.x));
}

const FaceMesh& mesh() {
  static const FaceMesh m = buildGenericFace();
  return m;
}

TEST(FaceMesh, SizeNearThePapers469) {
  const FaceMesh& m = mesh();
  std::printf("generic face: %zu vertices, %zu triangles\n", m.vertexCount(), m.triangleCount());
  EXPECT_GE(m.vertexCount(), 420u);
  EXPECT_LE(m.vertexCount(), 520u);
  EXPECT_EQ(m.uvs.size(), m.vertexCount());
  EXPECT_EQ(m.parts.size(), m.vertexCount());
  EXPECT_EQ(m.regions.size(), m.vertexCount());
  EXPECT_EQ(m.indices.size() % 3, 0u);
}

TEST(FaceMesh, IsDeterministic) {
  const FaceMesh again = buildGenericFace();
  EXPECT_EQ(again.positions, mesh().positions);
  EXPECT_EQ(again.indices, mesh().indices);
}

TEST(FaceMesh, EveryTriangleIsCounterClockwiseWithArea) {
  const FaceMesh& m = mesh();
  double smallest = 1e9;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    smallest = std::min(smallest, signedArea(m, t));
    EXPECT_GT(signedArea(m, t), 1e-6) << "triangle " << t;
    for (int k = 0; k < 3; ++k) EXPECT_LT(m.indices[3 * t + k], m.vertexCount());
  }
  std::printf("smallest triangle area %.2e\n", smallest);
}

TEST(FaceMesh, NoDuplicateVerticesAndEveryVertexUsed) {
  const FaceMesh& m = mesh();
  for (size_t i = 0; i < m.vertexCount(); ++i)
    for (size_t j = i + 1; j < m.vertexCount(); ++j)
      EXPECT_GT(glm::length(m.positions[i] - m.positions[j]), 1e-4f) << i << " and " << j;
  std::vector<int> used(m.vertexCount(), 0);
  for (uint32_t i : m.indices) used[i] = 1;
  for (size_t i = 0; i < used.size(); ++i) EXPECT_TRUE(used[i]) << "vertex " << i << " is in no triangle";
}

// Each edge is shared by at most two triangles, and those two lie on opposite sides
// of it (a consistently oriented surface with no folds).
TEST(FaceMesh, IsAnOrientedManifold) {
  const FaceMesh& m = mesh();
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int e = 0; e < 3; ++e) ++directed[{m.indices[3 * t + e], m.indices[3 * t + (e + 1) % 3]}];
  for (const auto& [edge, count] : directed) EXPECT_EQ(count, 1) << edge.first << "->" << edge.second;
}

// The skin (everything but eyeballs and mouth interior) tiles the outline polygon
// minus the openings: its area equals theirs, so nothing overlaps and nothing is missing.
TEST(FaceMesh, SkinCoversTheOutlineOnce) {
  const FaceMesh& m = mesh();
  auto polygonArea = [&](const std::vector<uint32_t>& loop) {
    double a = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
      const glm::vec3 &p = m.positions[loop[i]], &q = m.positions[loop[(i + 1) % loop.size()]];
      a += 0.5 * (double(p.x) * q.y - double(q.x) * p.y);
    }
    return std::abs(a);
  };
  auto closed = [&](const std::string& upper, const std::string& lower) {
    std::vector<uint32_t> loop = m.row(upper);
    const auto& low = m.row(lower);
    for (size_t i = low.size() - 2; i >= 1; --i) loop.push_back(low[i]);
    return loop;
  };
  std::vector<uint32_t> outline = m.row("outline_jaw");
  for (uint32_t v : m.row("outline_top")) outline.push_back(v);
  const double expected = polygonArea(outline) - polygonArea(closed("eye_left_margin_upper", "eye_left_margin_lower")) -
                          polygonArea(closed("eye_right_margin_upper", "eye_right_margin_lower")) -
                          polygonArea(closed("mouth_inner_upper", "mouth_inner_lower"));
  double skin = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const Part p = m.parts[m.indices[3 * t]];
    if (p == Part::Eyeball || p == Part::MouthInterior) continue;
    skin += signedArea(m, t);
  }
  EXPECT_NEAR(skin, expected, 1e-6 * expected);
}

TEST(FaceMesh, FeaturePointsInOrderAndWhereNamed) {
  const FaceMesh& m = mesh();
  ASSERT_GE(m.features.size(), size_t(kFittingPointCount));
  for (int i = 0; i < kFittingPointCount; ++i) EXPECT_EQ(m.features[i].name, kFittingPoints[i]);
  std::set<uint32_t> distinct;
  for (const auto& f : m.features) {
    EXPECT_LT(f.vertex, m.vertexCount()) << f.name;
    distinct.insert(f.vertex);
    if (f.name.find("left") != std::string::npos) {
      EXPECT_GT(m.positions[f.vertex].x, 0.05f) << f.name;
    }
    if (f.name.find("right") != std::string::npos) {
      EXPECT_LT(m.positions[f.vertex].x, -0.05f) << f.name;
    }
  }
  EXPECT_EQ(distinct.size(), m.features.size()) << "two feature points share a vertex";
  auto y = [&](const char* n) { return m.point(n).y; };
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    EXPECT_GT(y(("brow_" + s + "_middle").c_str()), y(("eye_" + s + "_top").c_str()));
    EXPECT_GT(y(("eye_" + s + "_top").c_str()), y(("eye_" + s + "_bottom").c_str()));
    EXPECT_GT(y(("eye_" + s + "_bottom").c_str()), y("nose_tip"));
    EXPECT_GT(y(("brow_" + s + "_middle").c_str()), y(("brow_" + s + "_inner").c_str()));
    // Inner corners nearer the midline than outer ones.
    EXPECT_LT(std::abs(m.point(("eye_" + s + "_inner").c_str()).x), std::abs(m.point(("eye_" + s + "_outer").c_str()).x));
  }
  EXPECT_GT(y("nose_bridge"), y("nose_tip"));
  EXPECT_GT(y("nose_tip"), y("nose_base"));
  EXPECT_GT(y("nose_base"), y("upper_lip_outer"));
  EXPECT_GT(y("upper_lip_outer"), y("upper_lip_inner"));
  EXPECT_GT(y("upper_lip_inner"), y("lower_lip_inner"));
  EXPECT_GT(y("lower_lip_inner"), y("lower_lip_outer"));
  EXPECT_GT(y("lower_lip_outer"), y("contour_05"));
  EXPECT_GT(y("upper_lip_left_peak"), y("upper_lip_outer"));  // Cupid's bow
  // The nose stands out: its tip is the frontmost point of the face.
  for (const glm::vec3& p : m.positions) EXPECT_LE(p.z, m.point("nose_tip").z + 1e-6f);
  EXPECT_GT(m.point("nose_tip").z - m.point("nose_left_wing").z, 0.1f);
  // The contour runs from the right temple round the chin to the left temple.
  EXPECT_LT(m.point("contour_00").x, -0.6f);
  EXPECT_GT(m.point("contour_11").x, 0.6f);
  EXPECT_LT(y("contour_05"), -0.9f);
  for (int k = 1; k < 12; ++k) {
    char a[16], b[16];
    std::snprintf(a, sizeof a, "contour_%02d", k - 1);
    std::snprintf(b, sizeof b, "contour_%02d", k);
    EXPECT_GT(m.point(b).x, m.point(a).x) << b;
  }
  // About 2 units tall, centred.
  float lo = 1e9f, hi = -1e9f;
  for (const glm::vec3& p : m.positions) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  EXPECT_NEAR(hi - lo, 2.0f, 0.05f);
  EXPECT_NEAR(hi + lo, 0.0f, 0.05f);
}

// Upper and lower margins are distinct vertices that meet only at the corners, with
// an eyeball surface behind the eye opening and a mouth interior behind the lips.
TEST(FaceMesh, LipsPartAndLidsClose) {
  const FaceMesh& m = mesh();
  for (const auto& [upper, lower, upPart, lowPart] :
       {std::tuple{"mouth_inner_upper", "mouth_inner_lower", Part::UpperLip, Part::LowerLip},
        std::tuple{"eye_left_margin_upper", "eye_left_margin_lower", Part::UpperLid, Part::LowerLid},
        std::tuple{"eye_right_margin_upper", "eye_right_margin_lower", Part::UpperLid, Part::LowerLid}}) {
    const auto& up = m.row(upper);
    const auto& low = m.row(lower);
    ASSERT_EQ(up.size(), low.size());
    EXPECT_EQ(up.front(), low.front());
    EXPECT_EQ(up.back(), low.back());
    for (size_t i = 1; i + 1 < up.size(); ++i) {
      EXPECT_NE(up[i], low[i]);
      EXPECT_EQ(m.parts[up[i]], upPart);
      EXPECT_EQ(m.parts[low[i]], lowPart);
      EXPECT_GT(m.positions[up[i]].y, m.positions[low[i]].y);
      // No triangle joins an upper margin vertex to a lower one across the opening.
      for (size_t t = 0; t < m.triangleCount(); ++t) {
        int hits = 0;
        for (int k = 0; k < 3; ++k) hits += (m.indices[3 * t + k] == up[i]) + (m.indices[3 * t + k] == low[i]);
        EXPECT_LT(hits, 2) << upper << " " << i;
      }
    }
  }
  size_t eyeball = 0, interior = 0;
  for (Part p : m.parts) eyeball += p == Part::Eyeball, interior += p == Part::MouthInterior;
  EXPECT_GE(eyeball, 2u * 9u);
  EXPECT_GE(interior, 9u);
  // Behind: the eyeball centre lies behind the lid margins, the interior behind the lips.
  for (const char* side : {"left", "right"}) {
    const std::string s = side;
    EXPECT_LT(m.point(("eyeball_" + s + "_centre").c_str()).z, m.point(("eye_" + s + "_top").c_str()).z - 0.01f);
  }
  for (uint32_t v : m.row("mouth_interior_1")) EXPECT_LT(m.positions[v].z, m.point("upper_lip_inner").z - 0.05f);
}

// Denser at the eyes, brows and mouth than on the forehead and cheeks (paper §3.1).
TEST(FaceMesh, DenserAtTheFeatures) {
  const FaceMesh& m = mesh();
  auto countNear = [&](glm::vec2 c, float r) {
    int n = 0;
    for (size_t i = 0; i < m.vertexCount(); ++i)
      if (m.parts[i] != Part::Eyeball && m.parts[i] != Part::MouthInterior &&
          glm::length(glm::vec2(m.positions[i]) - c) < r)
        ++n;
    return n;
  };
  const int eye = countNear(glm::vec2(m.point("eye_left_top")), 0.15f);
  const int mouth = countNear(glm::vec2(m.point("upper_lip_inner")), 0.15f);
  const int forehead = countNear({0.0f, 0.75f}, 0.15f);
  const int cheek = countNear({0.55f, -0.4f}, 0.15f);
  std::printf("vertices within 0.15: eye %d, mouth %d, forehead %d, cheek %d\n", eye, mouth, forehead, cheek);
  EXPECT_GT(eye, 2 * forehead);
  EXPECT_GT(mouth, 2 * cheek);
}

TEST(FaceMesh, UvsAreTheFrontalProjection) {
  // Every vertex takes its colour where it is on the neutral face's frontal picture,
  // but the eyeball, which takes it from inside the eye's opening (a raised lid
  // uncovers more eye, not the lid's lash line).
  const FaceMesh& m = mesh();
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (const glm::vec3& p : m.positions) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  // The height of a margin row (a polyline from corner to corner) at x.
  const auto heightAt = [&](const std::string& row, double x) {
    const auto& r = m.row(row);
    for (size_t i = 0; i + 1 < r.size(); ++i) {
      const glm::vec3 a = m.positions[r[i]], b = m.positions[r[i + 1]];
      if ((x - a.x) * (x - b.x) <= 0.0 && a.x != b.x) return a.y + (x - a.x) / (b.x - a.x) * (b.y - a.y);
    }
    return std::nan("");
  };
  int eyeball = 0;
  for (size_t i = 0; i < m.vertexCount(); ++i) {
    const glm::dvec2 at = texturePoint(m, i);
    EXPECT_NEAR(m.uvs[i].x, (at.x - x0) / (x1 - x0), 1e-5);
    EXPECT_NEAR(m.uvs[i].y, (y1 - at.y) / (y1 - y0), 1e-5);
    if (m.parts[i] != Part::Eyeball) {
      EXPECT_NEAR(at.x, m.positions[i].x, 1e-5);
      EXPECT_NEAR(at.y, m.positions[i].y, 1e-5);
      continue;
    }
    ++eyeball;
    const std::string eye = m.positions[i].x > 0 ? "eye_left" : "eye_right";
    const double upper = heightAt(eye + "_margin_upper", at.x), lower = heightAt(eye + "_margin_lower", at.x);
    ASSERT_FALSE(std::isnan(upper) || std::isnan(lower)) << "vertex " << i << " takes its colour beyond the eye's corners";
    EXPECT_LE(at.y, upper + 1e-6) << "vertex " << i;
    EXPECT_GE(at.y, lower - 1e-6) << "vertex " << i;
  }
  EXPECT_GT(eyeball, 0);
}

}  // namespace
}  // namespace facsimile::face
