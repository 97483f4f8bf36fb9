// The generic face's files (face/face_asset.h): the committed assets/face/ equal
// what the generator makes now (so `facsimile face generate` can rebuild them), the
// embedded copy equals the committed one, writing and reading round-trips, and
// malformed files are refused with a line naming the file and the fault.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "face/face_asset.h"
#include "face/generic_face.h"

namespace facsimile::face {
namespace {

const std::string kDir = FACSIMILE_ASSET_DIR;

// Same mesh up to the six decimals the files keep.
void expectSameMesh(const FaceMesh& a, const FaceMesh& b) {
  ASSERT_EQ(a.vertexCount(), b.vertexCount());
  for (size_t i = 0; i < a.vertexCount(); ++i) {
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(a.positions[i][k], b.positions[i][k], 1e-6) << "vertex " << i;
    for (int k = 0; k < 2; ++k) ASSERT_NEAR(a.uvs[i][k], b.uvs[i][k], 1e-6) << "uv " << i;
  }
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.parts, b.parts);
  EXPECT_EQ(a.regions, b.regions);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(a.features[i].name, b.features[i].name);
    EXPECT_EQ(a.features[i].vertex, b.features[i].vertex);
  }
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].name, b.rows[i].name);
    EXPECT_EQ(a.rows[i].vertices, b.rows[i].vertices);
  }
}

TEST(FaceAsset, CommittedFilesAreWhatTheGeneratorMakes) {
  const FaceMesh committed = loadFaceAsset(kDir + "/generic_face.obj", kDir + "/generic_face.json");
  SCOPED_TRACE("if this fails after changing the generator: bump kGenericFaceVersion and run "
               "'facsimile face generate -o assets/face'");
  expectSameMesh(committed, buildGenericFace());
}

TEST(FaceAsset, EmbeddedFaceIsTheCommittedOne) {
  expectSameMesh(genericFace(), loadFaceAsset(kDir + "/generic_face.obj", kDir + "/generic_face.json"));
  EXPECT_EQ(&genericFace(), &genericFace());
}

TEST(FaceAsset, SidecarRecordsTheGeneratorVersion) {
  const FaceMesh mesh = buildGenericFace();
  EXPECT_EQ(sidecarGeneratorVersion(faceSidecarText(mesh, kGenericFaceVersion), "x.json"), kGenericFaceVersion);
}

TEST(FaceAsset, WriteThenParseRoundTrips) {
  const FaceMesh mesh = buildGenericFace();
  expectSameMesh(parseFaceAsset(faceObjText(mesh), faceSidecarText(mesh, 1), "a.obj", "a.json"), mesh);
}

// Each malformation, the text it is refused with.
TEST(FaceAsset, MalformedFilesAreRefusedWithOneLine) {
  const FaceMesh mesh = buildGenericFace();
  const std::string obj = faceObjText(mesh), json = faceSidecarText(mesh, 1);
  auto refusal = [&](const std::string& o, const std::string& j) {
    try {
      parseFaceAsset(o, j, "face.obj", "face.json");
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      return what;
    }
    return std::string("accepted");
  };
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_NE(refusal(obj + "v 1 2\n", json).find("'face.obj': line"), std::string::npos);
  EXPECT_NE(refusal(obj + "v 1 2 x\n", json).find("'x' is not a number"), std::string::npos);
  EXPECT_NE(refusal(obj + "f 1/1 2/2 99999/99999\n", json).find("is not between 1 and"), std::string::npos);
  EXPECT_NE(refusal(obj + "f 1/1 2/2 3/3 4/4\n", json).find("expected a triangle"), std::string::npos);
  EXPECT_NE(refusal(obj + "f 1/2 2/2 3/3\n", json).find("another vertex's texture"), std::string::npos);
  EXPECT_NE(refusal(obj + "f 1 2 3\n", json).find("no texture index"), std::string::npos);
  EXPECT_NE(refusal(obj + "usemtl skin\n", json).find("unexpected 'usemtl'"), std::string::npos);
  EXPECT_NE(refusal(obj + "v 0 0 0\n", json).find("texture coordinates"), std::string::npos);
  EXPECT_NE(refusal(obj, "{").find("'face.json': not a JSON object"), std::string::npos);
  EXPECT_NE(refusal(obj, replaced(json, "\"parts\"", "\"partz\"")).find("no array 'parts'"), std::string::npos);
  EXPECT_NE(refusal(obj, replaced(json, "\"eyeball\"", "\"eye_ball\"")).find("unknown part 'eye_ball'"),
            std::string::npos);
  EXPECT_NE(refusal(obj, replaced(json, "\"forehead\"", "\"scalp\"")).find("unknown region 'scalp'"),
            std::string::npos);
  EXPECT_NE(refusal(obj, replaced(json, "\"contour_00\"", "\"contour_01\"")).find("appears twice"),
            std::string::npos);
  EXPECT_NE(refusal(obj, replaced(json, "\"contour_00\",\"vertex\":0", "\"contour_00\",\"vertex\":100000"))
                .find("is not an index below"),
            std::string::npos);
  EXPECT_NE(refusal(obj, replaced(json, "\"contour_00\"", "\"chin\"")).find("expected 'contour_00'"),
            std::string::npos);
  EXPECT_THROW(loadFaceAsset(kDir + "/no_such.obj", kDir + "/generic_face.json"), InputError);
}

}  // namespace
}  // namespace facsimile::face
