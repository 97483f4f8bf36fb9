// The iBUG 300-W .pts reader: a good file (and its Windows and indented variants),
// and one test per refusal, each naming the file, the line and what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "fit/pts_file.h"

namespace facsimile::fit {
namespace {

std::string ptsText(int points, const std::string& eol = "\n", int header = -1) {
  std::ostringstream s;
  s << "version: 1" << eol << "n_points:  " << (header < 0 ? points : header) << eol << "{" << eol;
  for (int i = 0; i < points; ++i) s << 100.25 + i << " " << 200.5 + 2 * i << eol;
  s << "}" << eol;
  return s.str();
}

// The message of the InputError parsing `text` throws (fails the test if none).
std::string refusal(const std::string& text) {
  try {
    (void)parsePts(text, "face.pts");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

void expectMentions(const std::string& message, std::initializer_list<std::string> parts) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const std::string& p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' missing from: " << message;
}

TEST(PtsFile, ReadsThe68Points) {
  const IbugPoints p = parsePts(ptsText(68), "face.pts");
  EXPECT_FLOAT_EQ(p[0].x, 100.25f);
  EXPECT_FLOAT_EQ(p[0].y, 200.5f);
  EXPECT_FLOAT_EQ(p[67].x, 167.25f);
  EXPECT_FLOAT_EQ(p[67].y, 334.5f);
}

TEST(PtsFile, AcceptsWindowsLineEndsIndentationAndBlankLines) {
  std::string text = ptsText(68, "\r\n");
  text.insert(text.find("{"), "\r\n   \r\n");
  const IbugPoints p = parsePts(text, "face.pts");
  EXPECT_FLOAT_EQ(p[10].x, 110.25f);
  const IbugPoints q = parsePts("  version: 1\n\tn_points: 68\n {\n" + ptsText(68).substr(ptsText(68).find("{") + 2), "face.pts");
  EXPECT_FLOAT_EQ(q[67].y, 334.5f);
}

TEST(PtsFile, ReadsAFileAndRefusesAMissingOne) {
  const std::string path = ::testing::TempDir() + "/pts_file_test.pts";
  std::ofstream(path) << ptsText(68);
  EXPECT_FLOAT_EQ(readPts(path)[5].x, 105.25f);
  std::filesystem::remove(path);
  try {
    (void)readPts(path);
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    expectMentions(e.what(), {path, "no such file"});
  }
}

TEST(PtsFile, RefusesAWrongHeader) {
  expectMentions(refusal("version 1\nn_points: 68\n{\n}\n"), {"face.pts", "line 1", "version"});
  expectMentions(refusal("version: 2\nn_points: 68\n{\n}\n"), {"face.pts", "line 1", "version 2"});
  expectMentions(refusal("version: 1\npoints: 68\n{\n}\n"), {"line 2", "n_points"});
  expectMentions(refusal("version: 1\nn_points: many\n{\n}\n"), {"line 2", "many"});
  expectMentions(refusal(""), {"face.pts", "empty"});
}

TEST(PtsFile, RefusesAWrongPointCount) {
  // The header says 67.
  expectMentions(refusal(ptsText(67)), {"face.pts", "line 2", "67", "68"});
  // The header says 68, the file has 67.
  expectMentions(refusal(ptsText(67, "\n", 68)), {"face.pts", "line 71", "67 points", "68"});
  // The header says 68, the file has 69.
  expectMentions(refusal(ptsText(69, "\n", 68)), {"face.pts", "line 72", "more than 68"});
}

TEST(PtsFile, RefusesMalformedAndNonFiniteLines) {
  std::string text = ptsText(68);
  const std::string line10 = "109.25 218.5";
  ASSERT_NE(text.find(line10), std::string::npos);
  auto with = [&](const std::string& replacement) {
    std::string t = text;
    t.replace(t.find(line10), line10.size(), replacement);
    return t;
  };
  // Point 10 is on line 13 (two header lines and the brace first).
  expectMentions(refusal(with("109.25")), {"face.pts", "line 13", "two numbers", "point 10"});
  expectMentions(refusal(with("109.25 abc")), {"line 13", "'abc' is not a number"});
  expectMentions(refusal(with("109.25 218.5 3")), {"line 13", "two numbers"});
  expectMentions(refusal(with("109.25 218.5x")), {"line 13", "not a number"});
  expectMentions(refusal(with("nan 218.5")), {"line 13", "not a finite"});
  expectMentions(refusal(with("109.25 inf")), {"line 13", "not a finite"});
}

TEST(PtsFile, RefusesMissingBraces) {
  std::string noOpen = ptsText(68);
  noOpen.erase(noOpen.find("{\n"), 2);
  expectMentions(refusal(noOpen), {"face.pts", "line 3", "expected '{'"});
  std::string noClose = ptsText(68);
  noClose.erase(noClose.rfind("}"));
  expectMentions(refusal(noClose), {"face.pts", "closing '}'"});
  expectMentions(refusal(ptsText(68) + "extra\n"), {"face.pts", "line 73", "after the closing"});
}

}  // namespace
}  // namespace facsimile::fit
