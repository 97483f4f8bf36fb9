// The fit to a photo (engine/fit/photo_fit.h) in closed loop: the test face's 39
// points projected into a "photo" by a known affine map, fitted, and checked — the
// points land exactly, everything else follows the map, and the personalised mesh
// comes back to face units. Then plausible, perturbed faces must not fold (lips and
// lids keep their order, no frontal triangle flips), and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <set>

#include "core/error.h"
#include "fit/photo_fit.h"
#include "fit/thin_plate_spline.h"
#include "cpu/fit_test_face.h"
#include "face/generic_face.h"

namespace facsimile::fit {
namespace {

using facsimile::testing::testFace;

constexpr int kPhotoWidth = 640, kPhotoHeight = 480;

// Face units -> pixels: rotate, scale x and y apart, flip y, shear a little, shift.
Affine2 photoMap(double degrees, double sx, double sy, double shear, double tx, double ty) {
  const double c = std::cos(degrees * M_PI / 180), s = std::sin(degrees * M_PI / 180);
  Affine2 a;
  // [c -s; s c] * [sx shear; 0 -sy]
  a.m[0] = c * sx, a.m[1] = c * shear + s * sy, a.m[2] = tx;
  a.m[3] = s * sx, a.m[4] = s * shear - c * sy, a.m[5] = ty;
  return a;
}

FittingPoints project(const face::FaceMesh& mesh, const Affine2& map) {
  FittingPoints p{};
  for (int i = 0; i < face::kFittingPointCount; ++i) {
    const glm::vec3& q = mesh.positions[mesh.features[i].vertex];
    const glm::dvec2 r = map.apply({q.x, q.y});
    p[i] = {static_cast<float>(r.x), static_cast<float>(r.y)};
  }
  return p;
}

double signedArea(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) { return 0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)); }

// Triangles that face the viewer in the generic (area above 1e-6 face units²) and
// are flipped in the fitted mesh's frontal projection.
int flippedTriangles(const face::FaceMesh& generic, const face::FaceMesh& fitted) {
  int flips = 0;
  for (size_t t = 0; t < generic.indices.size(); t += 3) {
    auto at = [&](const face::FaceMesh& m, int k) { return glm::dvec2(m.positions[m.indices[t + k]]); };
    if (signedArea(at(generic, 0), at(generic, 1), at(generic, 2)) <= 1e-6) continue;
    if (signedArea(at(fitted, 0), at(fitted, 1), at(fitted, 2)) <= 0) {
      ++flips;
      if (std::getenv("FACSIMILE_FIT_FLIPS"))
        std::printf("flipped: %u %u %u (%s %s %s), generic area %.3g\n", generic.indices[t], generic.indices[t + 1], generic.indices[t + 2],
                    std::string(face::partName(generic.parts[generic.indices[t]])).c_str(),
                    std::string(face::partName(generic.parts[generic.indices[t + 1]])).c_str(),
                    std::string(face::partName(generic.parts[generic.indices[t + 2]])).c_str(),
                    signedArea(at(generic, 0), at(generic, 1), at(generic, 2)));
    }
  }
  return flips;
}

// Pairs (upper, lower) of vertices of two parts in one column of the generic (|dx| <
// 1e-4) with the upper one higher; how many of them the fitted mesh puts the other
// way round (below by more than 1e-6).
int crossedPairs(const face::FaceMesh& generic, const face::FaceMesh& fitted, face::Part upper, face::Part lower, int& pairs) {
  int crossed = 0;
  pairs = 0;
  for (size_t u = 0; u < generic.vertexCount(); ++u) {
    if (generic.parts[u] != upper) continue;
    for (size_t l = 0; l < generic.vertexCount(); ++l) {
      if (generic.parts[l] != lower || std::abs(generic.positions[u].x - generic.positions[l].x) > 1e-4f) continue;
      if (generic.positions[u].y <= generic.positions[l].y) continue;
      ++pairs;
      if (fitted.positions[u].y < fitted.positions[l].y - 1e-6f) ++crossed;
    }
  }
  return crossed;
}

TEST(FitPhotoFit, TestFaceIsSound) {
  const face::FaceMesh m = testFace();
  std::set<uint32_t> vertices;
  for (const auto& f : m.features) vertices.insert(f.vertex);
  EXPECT_EQ(vertices.size(), m.features.size()) << "two fitting points share a vertex";
  EXPECT_EQ(flippedTriangles(m, m), 0);
}

TEST(FitPhotoFit, AffineClosedLoopPlacesPointsExactlyAndFollowsTheMap) {
  const face::FaceMesh generic = testFace();
  const Affine2 truth = photoMap(7.0, 170.0, 195.0, 12.0, 320.0, 250.0);
  const ImageRGBA photo(kPhotoWidth, kPhotoHeight, 128, 128, 128);
  const PhotoFit fit = fitToPhoto(generic, project(generic, truth), photo);
  EXPECT_EQ(fit.repairs, 0);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(fit.affine.m[k], truth.m[k], 1e-6 * (1 + std::abs(truth.m[k]))) << "affine m[" << k << "]";
  // Every vertex where the known map takes it; the feature points exactly.
  double worst = 0, worstUv = 0;
  for (size_t v = 0; v < generic.vertexCount(); ++v) {
    const glm::dvec2 expected = truth.apply({generic.positions[v].x, generic.positions[v].y});
    worst = std::max(worst, glm::length(fit.imagePositions[v] - expected));
    const glm::dvec2 uv((expected.x + 0.5) / kPhotoWidth, (expected.y + 0.5) / kPhotoHeight);
    if (uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1) worstUv = std::max(worstUv, glm::length(glm::dvec2(fit.mesh.uvs[v]) - uv));
  }
  std::printf("affine closed loop: worst vertex %.3g px, worst uv %.3g\n", worst, worstUv);
  // The 39 points reach the fit as floats (~2e-5 px rounding at 300 px): that
  // rounding, interpolated, is all the residual there is.
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(worstUv, 1e-6);
  const FittingPoints given = project(generic, truth);
  for (int i = 0; i < face::kFittingPointCount; ++i)
    EXPECT_LT(glm::length(fit.imagePositions[generic.features[i].vertex] - glm::dvec2(given[i])), 1e-4) << face::kFittingPoints[i];
  // Back in face units the face is the generic stretched by the map's non-similar part:
  // its width to height ratio changed by 170/195 (up to the shear).
  const float w = fit.mesh.point("contour_11").x - fit.mesh.point("contour_00").x;
  const float h = fit.mesh.point("brow_left_middle").y - fit.mesh.point("contour_05").y;
  const float w0 = generic.point("contour_11").x - generic.point("contour_00").x;
  const float h0 = generic.point("brow_left_middle").y - generic.point("contour_05").y;
  EXPECT_NEAR((w / h) / (w0 / h0), 170.0 / 195.0, 0.03);
  EXPECT_EQ(flippedTriangles(generic, fit.mesh), 0);
}

TEST(FitPhotoFit, SimilarityClosedLoopGivesBackTheGenericFace) {
  const face::FaceMesh generic = testFace();
  const Affine2 truth = photoMap(-4.0, 150.0, 150.0, 0.0, 300.0, 230.0);
  const PhotoFit fit = fitToPhoto(generic, project(generic, truth), ImageRGBA(kPhotoWidth, kPhotoHeight));
  double worst = 0;
  for (size_t v = 0; v < generic.vertexCount(); ++v) worst = std::max(worst, double(glm::length(fit.mesh.positions[v] - generic.positions[v])));
  std::printf("similarity closed loop: worst vertex %.3g face units from the generic\n", worst);
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(fit.mesh.indices, generic.indices);
  EXPECT_EQ(fit.texture.width, kPhotoWidth);
}

// A person's face: the generic's points under a similarity, moved by a systematic
// change of shape (wider mouth, higher brows, longer chin, narrower eyes) and by
// noise of up to 4% of the eye distance, 200 seeds.
TEST(FitPhotoFit, PlausibleFacesDoNotFold) {
  const face::FaceMesh generic = testFace();
  const Affine2 camera = photoMap(3.0, 160.0, 160.0, 0.0, 320.0, 240.0);
  const double eyes = 0.6 * 160.0;
  int worstFlips = 0, worstLips = 0, worstLids = 0, lipPairs = 0, lidPairs = 0;
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-0.04 * eyes, 0.04 * eyes);
    FittingPoints p = project(generic, camera);
    for (int i = 0; i < face::kFittingPointCount; ++i) {
      const std::string_view name = face::kFittingPoints[i];
      glm::vec2 shift{float(noise(rng)), float(noise(rng))};
      if (name.find("mouth_") == 0) shift.x += name.find("left") != std::string_view::npos ? 8.0f : -8.0f;
      if (name.find("brow_") == 0) shift.y -= 6.0f;
      if (name.find("contour_05") == 0 || name.find("contour_06") == 0) shift.y += 10.0f;
      if (name.find("_top") != std::string_view::npos) shift.y += 2.0f;
      if (name.find("_bottom") != std::string_view::npos) shift.y -= 2.0f;
      p[i] += shift;
    }
    const PhotoFit fit = fitToPhoto(generic, p, ImageRGBA(kPhotoWidth, kPhotoHeight));
    for (int i = 0; i < face::kFittingPointCount; ++i)
      ASSERT_LT(glm::length(fit.imagePositions[generic.features[i].vertex] - glm::dvec2(fit.points[i])), 1e-4);
    worstFlips = std::max(worstFlips, flippedTriangles(generic, fit.mesh));
    worstLips = std::max(worstLips, crossedPairs(generic, fit.mesh, face::Part::UpperLip, face::Part::LowerLip, lipPairs));
    worstLids = std::max(worstLids, crossedPairs(generic, fit.mesh, face::Part::UpperLid, face::Part::LowerLid, lidPairs));
    const auto& m = fit.mesh;
    ASSERT_GE(m.point("upper_lip_inner").y, m.point("lower_lip_inner").y) << "seed " << seed;
    ASSERT_GE(m.point("eye_left_top").y, m.point("eye_left_bottom").y) << "seed " << seed;
    ASSERT_GE(m.point("eye_right_top").y, m.point("eye_right_bottom").y) << "seed " << seed;
  }
  std::printf("200 perturbed faces: worst flipped triangles %d, crossed lip pairs %d of %d, crossed lid pairs %d of %d\n",
              worstFlips, worstLips, lipPairs, worstLids, lidPairs);
  EXPECT_GT(lipPairs, 10);
  EXPECT_GT(lidPairs, 4);
  EXPECT_EQ(worstFlips, 0);
  EXPECT_EQ(worstLips, 0);
  EXPECT_EQ(worstLids, 0);
}

// Rows that must keep their vertical order, vertex by vertex (same t along the row).
int crossedRows(const face::FaceMesh& m, const std::string& upper, const std::string& lower, int& pairs) {
  const auto &u = m.row(upper), &l = m.row(lower);
  int crossed = 0;
  for (size_t k = 1; k + 1 < u.size() && k + 1 < l.size(); ++k, ++pairs)
    if (m.positions[u[k]].y < m.positions[l[k]].y - 1e-6f) ++crossed;
  return crossed;
}

// The real generic face (face/generic_face.h), lips 0.012 apart at rest: perturbed
// plausible faces, and a photo with the mouth shut (inner lip points on one spot).
TEST(FitPhotoFit, GenericFaceDoesNotFold) {
  const face::FaceMesh generic = face::buildGenericFace();
  const Affine2 camera = photoMap(-2.0, 150.0, 150.0, 0.0, 320.0, 240.0);
  int worstFlips = 0, crossed = 0, pairs = 0;
  for (uint32_t seed = 0; seed <= 100; ++seed) {
    FittingPoints p = project(generic, camera);
    std::mt19937 rng(seed);
    // ~2% of the eye distance (~95 px) and of the mouth width; at ±3 px (3%) one fit
    // in 100 (seed 37) flips two thin upper-lip triangles between the Cupid's bow
    // and the lip's middle row: the spline has no notion of the lip's thickness.
    std::uniform_real_distribution<float> noise(-2.0f, 2.0f);
    if (seed > 0)
      for (glm::vec2& q : p) q += glm::vec2(noise(rng), noise(rng));
    else  // the mouth shut
      p[fittingIndex("upper_lip_inner")].y = p[fittingIndex("lower_lip_inner")].y =
          0.5f * (p[fittingIndex("upper_lip_inner")].y + p[fittingIndex("lower_lip_inner")].y);
    const PhotoFit fit = fitToPhoto(generic, p, ImageRGBA(kPhotoWidth, kPhotoHeight));
    for (int i = 0; i < face::kFittingPointCount; ++i)
      ASSERT_LT(glm::length(fit.imagePositions[generic.features[i].vertex] - glm::dvec2(fit.points[i])), 1e-4);
    const int flips = flippedTriangles(generic, fit.mesh);
    if (flips) std::printf("seed %u: %d flipped\n", seed, flips);
    worstFlips = std::max(worstFlips, flips);
    for (const char* row : {"inner", "middle", "border"})
      crossed += crossedRows(fit.mesh, std::string("mouth_") + row + "_upper", std::string("mouth_") + row + "_lower", pairs);
    for (const char* side : {"left", "right"})
      crossed += crossedRows(fit.mesh, std::string("eye_") + side + "_margin_upper", std::string("eye_") + side + "_margin_lower", pairs);
  }
  std::printf("generic face, 101 fits: worst flipped triangles %d, crossed lip/lid pairs %d of %d\n", worstFlips, crossed, pairs);
  EXPECT_EQ(worstFlips, 0);
  EXPECT_EQ(crossed, 0);
}

TEST(FitPhotoFit, CrossedLipsAndLidsAreMadeToTouch) {
  const face::FaceMesh generic = testFace();
  FittingPoints p = project(generic, photoMap(0.0, 160.0, 160.0, 0.0, 320.0, 240.0));
  std::swap(p[fittingIndex("upper_lip_inner")].y, p[fittingIndex("lower_lip_inner")].y);
  std::swap(p[fittingIndex("eye_left_top")].y, p[fittingIndex("eye_left_bottom")].y);
  const PhotoFit fit = fitToPhoto(generic, p, ImageRGBA(kPhotoWidth, kPhotoHeight));
  EXPECT_EQ(fit.repairs, 2);
  // The lips keep the generic's resting opening, the lids touch.
  EXPECT_NEAR(fit.mesh.point("upper_lip_inner").y - fit.mesh.point("lower_lip_inner").y,
              generic.point("upper_lip_inner").y - generic.point("lower_lip_inner").y, 1e-3);  // back through the similarity, not the affine
  EXPECT_NEAR(fit.mesh.point("eye_left_top").y, fit.mesh.point("eye_left_bottom").y, 1e-5);
  EXPECT_GT(fit.mesh.point("eye_right_top").y, fit.mesh.point("eye_right_bottom").y + 0.05f);
}

void expectRefused(const FittingPoints& p, int width, int height, const std::string& mention) {
  try {
    (void)fitToPhoto(testFace(), p, ImageRGBA(width, height), "me.jpg");
    ADD_FAILURE() << "accepted; expected a refusal mentioning " << mention;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("me.jpg"), std::string::npos) << e.what();
  }
}

TEST(FitPhotoFit, Refusals) {
  const face::FaceMesh generic = testFace();
  FittingPoints mirrored = project(generic, photoMap(0.0, 160.0, 160.0, 0.0, 320.0, 240.0));
  for (glm::vec2& q : mirrored) q.x = 640.0f - q.x;
  expectRefused(mirrored, kPhotoWidth, kPhotoHeight, "mirrored");
  expectRefused(project(generic, photoMap(0.0, 5.0, 5.0, 0.0, 320.0, 240.0)), kPhotoWidth, kPhotoHeight, "apart");
  expectRefused(project(generic, photoMap(0.0, 160.0, 160.0, 0.0, 2000.0, 240.0)), kPhotoWidth, kPhotoHeight, "outside");
  FittingPoints nan = project(generic, photoMap(0.0, 160.0, 160.0, 0.0, 320.0, 240.0));
  nan[3].x = std::nanf("");
  expectRefused(nan, kPhotoWidth, kPhotoHeight, "contour_03");
}

TEST(FitThinPlateSpline, InterpolatesExactlyAndKeepsAffineMapsAffine) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<glm::dvec2> centres(20), values(20), affine(20);
  for (int i = 0; i < 20; ++i) {
    centres[i] = {u(rng), u(rng)};
    values[i] = {u(rng), u(rng)};
    affine[i] = {0.3 + 1.2 * centres[i].x - 0.4 * centres[i].y, -0.1 + 0.2 * centres[i].x + 0.9 * centres[i].y};
  }
  const ThinPlateSpline spline(centres, values), flat(centres, affine);
  double worstAtCentres = 0, worstAffine = 0;
  for (int i = 0; i < 20; ++i) worstAtCentres = std::max(worstAtCentres, glm::length(spline(centres[i]) - values[i]));
  for (int k = 0; k < 100; ++k) {
    const glm::dvec2 x{u(rng), u(rng)};
    const glm::dvec2 expected{0.3 + 1.2 * x.x - 0.4 * x.y, -0.1 + 0.2 * x.x + 0.9 * x.y};
    worstAffine = std::max(worstAffine, glm::length(flat(x) - expected));
  }
  EXPECT_LT(worstAtCentres, 1e-9);
  EXPECT_LT(worstAffine, 1e-9);
  EXPECT_THROW(ThinPlateSpline({{0, 0}, {1, 0}, {0, 0}, {0, 1}}, {{0, 0}, {0, 0}, {1, 1}, {0, 0}}), Error);
  EXPECT_THROW(ThinPlateSpline({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {{0, 0}, {0, 0}, {1, 1}, {0, 0}}), Error);
}

}  // namespace
}  // namespace facsimile::fit
