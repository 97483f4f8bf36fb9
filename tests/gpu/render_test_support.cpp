#include "render_test_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace facsimile::testing {

namespace {

bool inEllipse(float x, float y, float cx, float cy, float rx, float ry) {
  const float dx = (x - cx) / rx, dy = (y - cy) / ry;
  return dx * dx + dy * dy <= 1.0f;
}

face::Part partAt(float x, float y) {
  using face::Part;
  if (inEllipse(x, y, 0.0f, -0.5f, 0.22f, 0.05f)) return Part::MouthInterior;
  if (inEllipse(x, y, 0.0f, -0.45f, 0.3f, 0.09f)) return Part::UpperLip;
  if (inEllipse(x, y, 0.0f, -0.56f, 0.3f, 0.09f)) return Part::LowerLip;
  if (inEllipse(x, y, -0.32f, 0.3f, 0.14f, 0.08f) || inEllipse(x, y, 0.32f, 0.3f, 0.14f, 0.08f)) return Part::Eyeball;
  if (inEllipse(x, y, -0.32f, 0.52f, 0.2f, 0.05f) || inEllipse(x, y, 0.32f, 0.52f, 0.2f, 0.05f)) return Part::Brow;
  if (inEllipse(x, y, 0.0f, 0.0f, 0.12f, 0.2f)) return Part::Nose;
  return Part::Skin;
}

float heightAt(float x, float y) {
  const float dome = 0.35f * (1.0f - (x / 0.9f) * (x / 0.9f) - (y / 1.2f) * (y / 1.2f));
  const float nose = 0.28f * std::exp(-(x * x / (2 * 0.08f * 0.08f) + (y + 0.05f) * (y + 0.05f) / (2 * 0.15f * 0.15f)));
  const float sockets = -0.06f * (std::exp(-((x - 0.32f) * (x - 0.32f) + (y - 0.3f) * (y - 0.3f)) / 0.01f) +
                                  std::exp(-((x + 0.32f) * (x + 0.32f) + (y - 0.3f) * (y - 0.3f)) / 0.01f));
  return dome + nose + sockets;
}

cv::Mat toBgra(const ImageRGBA& image) {
  cv::Mat rgba(image.height, image.width, CV_8UC4, const_cast<uint8_t*>(image.data.data()));
  cv::Mat bgra;
  cv::cvtColor(rgba, bgra, cv::COLOR_RGBA2BGRA);
  return bgra;
}

std::string goldenPath(const std::string& name) {
  return std::string(FACSIMILE_GOLDEN_DIR) + "/" + name + ".png";
}

}  // namespace

face::FaceMesh bumpyFace(int columns, int rows) {
  face::FaceMesh mesh;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i) {
      const float u = static_cast<float>(i) / columns, v = static_cast<float>(j) / rows;
      const float x = -0.75f + 1.5f * u, y = 1.0f - 2.0f * v;  // row 0 at the top
      mesh.positions.emplace_back(x, y, heightAt(x, y));
      mesh.uvs.emplace_back(u, v);
      mesh.parts.push_back(partAt(x, y));
    }
  const auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (columns + 1) + i); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      // Rows run downwards, so (top-left, bottom-left, bottom-right) is counter-clockwise from +z.
      const uint32_t tl = at(i, j), tr = at(i + 1, j), bl = at(i, j + 1), br = at(i + 1, j + 1);
      mesh.indices.insert(mesh.indices.end(), {tl, bl, br, tl, br, tr});
    }
  return mesh;
}

ImageRGBA checkerTexture(int size, int cells) {
  ImageRGBA image(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool dark = ((x * cells / size) + (y * cells / size)) % 2 == 1;
      uint8_t* p = image.at(x, y);
      const int shade = dark ? 60 : 0;
      p[0] = static_cast<uint8_t>(std::max(0, 80 + 175 * x / size - shade));
      p[1] = static_cast<uint8_t>(std::max(0, 80 + 175 * y / size - shade));
      p[2] = static_cast<uint8_t>(dark ? 90 : 200);
      p[3] = 255;
    }
  return image;
}

ImageRGBA readPng(const std::string& path) {
  const cv::Mat bgra = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (bgra.empty()) return {};
  cv::Mat rgba;
  if (bgra.channels() == 4)
    cv::cvtColor(bgra, rgba, cv::COLOR_BGRA2RGBA);
  else if (bgra.channels() == 3)
    cv::cvtColor(bgra, rgba, cv::COLOR_BGR2RGBA);
  else
    cv::cvtColor(bgra, rgba, cv::COLOR_GRAY2RGBA);
  ImageRGBA image(rgba.cols, rgba.rows);
  for (int y = 0; y < rgba.rows; ++y) std::copy_n(rgba.ptr<uint8_t>(y), rgba.cols * 4, image.at(0, y));
  return image;
}

void writePng(const std::string& path, const ImageRGBA& image) {
  if (!cv::imwrite(path, toBgra(image))) ADD_FAILURE() << "could not write " << path;
}

::testing::AssertionResult matchesGolden(const ImageRGBA& image, const std::string& name) {
  const std::string golden = goldenPath(name);
  const char* update = std::getenv("FACSIMILE_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    writePng(golden, image);
    std::printf("wrote golden %s\n", golden.c_str());
  }
  const ImageRGBA expected = readPng(golden);
  if (expected.empty())
    return ::testing::AssertionFailure() << "no golden " << golden
                                         << " (run with FACSIMILE_UPDATE_GOLDEN=1 to make it)";
  if (expected.width != image.width || expected.height != image.height)
    return ::testing::AssertionFailure() << "golden " << golden << " is " << expected.width << "x" << expected.height
                                         << ", the render " << image.width << "x" << image.height;

  // Per channel: a histogram of |difference| gives the mean and the 99th percentile.
  std::array<std::array<size_t, 256>, 4> histogram{};
  ImageRGBA diff(image.width, image.height);
  for (size_t i = 0; i < image.data.size(); ++i) {
    const int d = std::abs(static_cast<int>(image.data[i]) - static_cast<int>(expected.data[i]));
    ++histogram[i % 4][d];
    if (i % 4 != 3) diff.data[i] = static_cast<uint8_t>(std::min(255, 8 * d));
  }
  const size_t pixels = image.pixels();
  std::ostringstream report;
  bool ok = true;
  for (int c = 0; c < 4; ++c) {
    double sum = 0.0;
    size_t seen = 0;
    int p99 = -1;
    for (int d = 0; d < 256; ++d) {
      sum += static_cast<double>(d) * histogram[c][d];
      seen += histogram[c][d];
      if (p99 < 0 && seen >= static_cast<size_t>(std::ceil(0.99 * pixels))) p99 = d;
    }
    const double mean = sum / pixels;
    report << "RGBA"[c] << ": mean " << mean << "/255, p99 " << p99 << "/255; ";
    if (mean > 1.0 || p99 > 8) ok = false;
  }
  if (ok) return ::testing::AssertionSuccess() << report.str();

  const std::filesystem::path dir = ::testing::TempDir();
  const std::string actualPath = (dir / ("render-" + name + "-actual.png")).string();
  const std::string diffPath = (dir / ("render-" + name + "-diff.png")).string();
  writePng(actualPath, image);
  writePng(diffPath, diff);
  return ::testing::AssertionFailure() << name << " differs from " << golden
                                       << " (limits: mean 1/255, p99 8/255): " << report.str()
                                       << "rendered: " << actualPath << ", difference x8: " << diffPath;
}

namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

ChildResult shell(const std::filesystem::path& dir, const std::string& command) {
  const std::string line = "cd '" + dir.string() + "' && " + command + " >stdout.txt 2>stderr.txt </dev/null";
  const int status = std::system(line.c_str());
  ChildResult run;
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(dir / "stdout.txt");
  run.err = slurp(dir / "stderr.txt");
  return run;
}

std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace facsimile::testing
