#include "fit/pts_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/input_file.h"

namespace facsimile::fit {

namespace {

struct Line {
  int number;  // 1-based, as an editor shows it
  std::string text;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The file's non-blank lines, trimmed (Windows line ends and indentation allowed).
std::vector<Line> contentLines(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  for (int number = 1; std::getline(in, raw); ++number) {
    const std::string_view t = trim(raw);
    if (!t.empty()) lines.push_back({number, std::string(t)});
  }
  return lines;
}

class Reader {
 public:
  Reader(const std::string& text, const std::string& name) : lines_(contentLines(text)), name_(name) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError("'" + name_ + "' line " + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void failAtEnd(const std::string& what) const {
    throw InputError("'" + name_ + "': " + what);
  }
  bool atEnd() const { return next_ >= lines_.size(); }
  const Line& peek(const std::string& expected) const {
    if (atEnd()) failAtEnd("ends early, expected " + expected);
    return lines_[next_];
  }
  const Line& take(const std::string& expected) {
    if (atEnd()) failAtEnd("ends early, expected " + expected);
    return lines_[next_++];
  }

  // "key: value" with the value an integer.
  long header(const std::string& key) {
    const Line& line = take("'" + key + ": ...'");
    const std::string_view t = line.text;
    if (t.substr(0, key.size()) != key || trim(t.substr(key.size())).substr(0, 1) != ":")
      fail(line.number, "expected '" + key + ": ...', found '" + line.text + "'");
    const std::string_view afterKey = trim(t.substr(key.size()));
    const std::string value(trim(afterKey.substr(1)));
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || errno == ERANGE)
      fail(line.number, "'" + key + "' must be a whole number, found '" + value + "'");
    return n;
  }

  void brace(char c) {
    const Line& line = take(std::string("'") + c + "'");
    if (line.text != std::string(1, c)) fail(line.number, std::string("expected '") + c + "', found '" + line.text + "'");
  }

  glm::vec2 point(int index) {
    const Line& line = take("point " + std::to_string(index + 1));
    if (line.text == "}")
      fail(line.number, "found 'x y' lines for " + std::to_string(index) + " points, expected " +
                            std::to_string(kIbugPointCount));
    std::istringstream in(line.text);
    in.imbue(std::locale::classic());
    std::string xs, ys, extra;
    in >> xs >> ys;
    if (ys.empty() || (in >> extra))
      fail(line.number, "expected two numbers 'x y' for point " + std::to_string(index + 1) + ", found '" + line.text + "'");
    return {number(line, xs), number(line, ys)};
  }

 private:
  float number(const Line& line, const std::string& s) const {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0') fail(line.number, "'" + s + "' is not a number");
    if (!std::isfinite(v) || std::abs(v) > 1e7) fail(line.number, "'" + s + "' is not a finite pixel coordinate");
    return static_cast<float>(v);
  }

  std::vector<Line> lines_;
  std::string name_;
  size_t next_ = 0;
};

}  // namespace

IbugPoints parsePts(const std::string& text, const std::string& name) {
  Reader r(text, name);
  if (r.atEnd()) r.failAtEnd("is empty, expected a 68-point .pts file ('version: 1', 'n_points: 68', '{', 68 lines 'x y', '}')");
  const int versionLine = r.peek("'version: ...'").number;
  const long version = r.header("version");
  if (version != 1) r.fail(versionLine, "version " + std::to_string(version) + ", expected 1");
  const int countLine = r.peek("'n_points: ...'").number;
  const long count = r.header("n_points");
  if (count != kIbugPointCount)
    r.fail(countLine, "n_points is " + std::to_string(count) + ", expected " + std::to_string(kIbugPointCount) +
                          " (the iBUG 300-W markup)");
  r.brace('{');
  IbugPoints points;
  for (int i = 0; i < kIbugPointCount; ++i) points[i] = r.point(i);
  if (r.atEnd()) r.failAtEnd("ends without the closing '}'");
  const Line& closing = r.peek("'}'");
  if (closing.text != "}") {
    // One more coordinate line means more points than the header says.
    std::istringstream probe(closing.text);
    double x = 0, y = 0;
    if (probe >> x >> y)
      r.fail(closing.number, "more than " + std::to_string(kIbugPointCount) + " 'x y' lines, expected " +
                                 std::to_string(kIbugPointCount) + " then '}'");
  }
  r.brace('}');
  if (!r.atEnd()) {
    const Line& after = r.peek("nothing");
    r.fail(after.number, "unexpected text after the closing '}': '" + after.text + "'");
  }
  return points;
}

IbugPoints readPts(const std::string& path) {
  return parsePts(io::readInputFile(path, "a .pts file"), path);
}

}  // namespace facsimile::fit
