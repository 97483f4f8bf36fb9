// `facsimile track` as a user meets it, run as a child process (fork/exec, no shell)
// in a fresh folder, as tests/cli/cli_test.cpp runs the other subcommands: the exit
// code, what it printed and the files it left in its output folder.
//
// The inputs are made here: a smooth random texture shifted by kStepX pixels a frame
// (so the face's horizontal motion is known), written as a folder of PNGs or as a
// printf-style pattern, and a regions.json with the six regions inside it. One real
// video (Megamind.avi from opencv-doc) exercises --init auto.
//
// A refusal made before any work must be exit 1 (bad input) or 2 (bad command line),
// exactly one stderr line "facsimile: ..." naming what is wrong, nothing on stdout,
// and no output folder or file left. A failure part-way (a frame of another size)
// leaves the files complete up to the frame before the bad one.
//
// Children run with FACSIMILE_VALIDATE=1, so a Vulkan validation error in the GPU
// flow shows up on their stderr and fails the test.
//
// The child process and the refusal checks are cli_test.cpp's, in cli_support.h.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_support.h"
#include "cli/progress_lines.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;
namespace fs = std::filesystem;

// This binary's scratch folders: facsimile-track-XXXXXX.
constexpr const char* kScratchPrefix = "facsimile-track";

// --- inputs -------------------------------------------------------------------------

constexpr int kWidth = 160, kHeight = 120;
constexpr int kFrames = 6;
// Frame k (1-based) is the texture shifted right by (k - 1)·kStepX: the true flow
// from each frame to the next is +kStepX everywhere (facsimile's I1(x) = I2(x + U)).
constexpr double kStepX = 0.75;

std::string frameName(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d.png", frame);
  return name;
}

// `folder`/0001.png .. : `count` frames of the shifting texture.
void writeFrames(const Scratch& scratch, const std::string& folder, int count, std::uint64_t seed = 11) {
  fs::create_directories(scratch.path(folder));
  const cv::Mat base = texture(kWidth, kHeight, seed);
  for (int k = 1; k <= count; ++k) writePng(scratch.path(folder) / frameName(k), shifted(base, (k - 1) * kStepX, 0.0));
}

using Outline = std::vector<std::pair<double, double>>;

// Six valid regions inside kWidth×kHeight, well clear of each other and of the
// border (the face moves (kFrames - 1)·kStepX px right). Left and right are the
// subject's: the left eye is on the image's right. Quads go round (top-left,
// top-right, bottom-right, bottom-left).
std::map<std::string, Outline> validRegions() {
  return {
      {"face", {{30, 12}, {125, 12}, {125, 110}, {30, 110}}},
      {"eye_right", {{44, 44}, {72, 44}, {72, 58}, {44, 58}}},
      {"eye_left", {{84, 44}, {112, 44}, {112, 58}, {84, 58}}},
      {"brow_right", {{42, 32}, {58, 26}, {74, 30}, {74, 37}, {42, 38}}},
      {"brow_left", {{82, 30}, {98, 26}, {114, 32}, {114, 38}, {82, 37}}},
      {"mouth", {{54, 82}, {78, 76}, {102, 82}, {96, 96}, {60, 96}}},
  };
}

nlohmann::json regionsJson(const std::map<std::string, Outline>& regions) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, outline] : regions) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& [x, y] : outline) points.push_back({x, y});
    j[name] = points;
  }
  return j;
}

void writeRegions(const Scratch& scratch, const std::string& name,
                  const std::map<std::string, Outline>& regions = validRegions()) {
  writeBytes(scratch.path(name), regionsJson(regions).dump(1) + "\n");
}

// --- reading the outputs ------------------------------------------------------------

const std::vector<std::string> kRegionNames{"face", "eye_left", "eye_right", "brow_left", "brow_right", "mouth"};
const std::vector<std::string> kParamsHeader{"frame",      "region",   "a0",         "a1",         "a2",
                                             "a3",         "a4",       "a5",         "p0",         "p1",
                                             "c",          "horizontal", "vertical", "divergence", "curl",
                                             "deformation", "curvature", "fit_rmse"};

// A CSV as the command writes it: the header and rows, fields split on ", ".
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string error;  // why it could not be read, if it could not

  [[nodiscard]] int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(", ", start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 2;
  }
  return fields;
}

// Every line ends in '\n', every row has the header's field count, and no field
// holds a stray comma or space (the separator is exactly ", ").
Csv readCsv(const fs::path& path) {
  Csv csv;
  if (!fs::is_regular_file(path)) {
    csv.error = path.string() + " does not exist";
    return csv;
  }
  const std::string text = readAll(path);
  if (text.empty() || text.back() != '\n') {
    csv.error = path.string() + " is empty or its last line is not complete";
    return csv;
  }
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string> fields = splitFields(line);
    for (const auto& f : fields)
      if (f.empty() || f.find_first_of(", \t\r") != std::string::npos) {
        csv.error = path.string() + " line " + std::to_string(number) + " has a bad field: '" + line + "'";
        return csv;
      }
    if (number == 1) {
      csv.header = std::move(fields);
    } else if (fields.size() != csv.header.size()) {
      csv.error = path.string() + " line " + std::to_string(number) + " has " + std::to_string(fields.size()) +
                  " fields, the header " + std::to_string(csv.header.size());
      return csv;
    } else {
      csv.rows.push_back(std::move(fields));
    }
  }
  return csv;
}

double toNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end && *end == '\0' && end != text.c_str() ? v : std::nan("");
}

// aus.csv read as OpenFace's users read it: fields split on ',' with the spaces
// after each skipped (pandas.read_csv(path, skipinitialspace=True), OpenFace's own
// readers), its header OpenFace 2.0's column names in OpenFace's order, then the
// project's extras; and the number format: integers where OpenFace writes them,
// fixed decimals (three for the timestamp, two for the confidence and the
// intensities) with no sign on a zero and no exponent, presences 0 or 1. A cell the
// tracker did not read is empty, never a number: every AU cell of a frame without
// a face, and every frame's cells of an AU the tracker does not measure.
// Returns each row's success flag.
const std::vector<std::string> kOpenFaceIntensities{"AU01", "AU02", "AU04", "AU05", "AU06", "AU07",
                                                    "AU09", "AU10", "AU12", "AU14", "AU15", "AU17",
                                                    "AU20", "AU23", "AU25", "AU26", "AU45"};
const std::vector<std::string> kOpenFacePresences{"AU01", "AU02", "AU04", "AU05", "AU06", "AU07",
                                                  "AU09", "AU10", "AU12", "AU14", "AU15", "AU17",
                                                  "AU20", "AU23", "AU25", "AU26", "AU28", "AU45"};
const std::vector<std::string> kExtras{"AU18",   "AU24",   "AU27",   "AU28",   "AU43",   "AU01_L", "AU01_R", "AU02_L",
                                       "AU02_R", "AU04_L", "AU04_R", "AU12_L", "AU12_R", "AU15_L", "AU15_R", "AU45_L",
                                       "AU45_R"};
// The AUs the tracker measures (an AU added to the estimator is added here).
const std::set<std::string> kMeasured{"AU01", "AU02", "AU04", "AU05", "AU06", "AU07", "AU09", "AU10",
                                      "AU12", "AU14", "AU15", "AU17", "AU20", "AU23", "AU25", "AU26", "AU45", "AU18",
                                      "AU24", "AU27", "AU28", "AU43", "AU45_L", "AU45_R", "AU01_L", "AU01_R",
                                      "AU02_L", "AU02_R", "AU04_L", "AU04_R", "AU12_L", "AU12_R", "AU15_L",
                                      "AU15_R"};

std::vector<std::string> openFaceFields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    field.erase(0, field.find_first_not_of(' '));  // skipinitialspace
    fields.push_back(field);
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool matches(const std::string& text, const char* pattern) { return std::regex_match(text, std::regex(pattern)); }

std::vector<int> checkAus(const fs::path& folder, int frames) {
  SCOPED_TRACE("aus.csv");
  const fs::path path = folder / "aus.csv";
  EXPECT_TRUE(fs::is_regular_file(path));
  const std::string text = fs::is_regular_file(path) ? readAll(path) : std::string();
  EXPECT_TRUE(!text.empty() && text.back() == '\n') << "its last line is not complete";
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> expected{"frame", "face_id", "timestamp", "confidence", "success"};
  for (const auto& au : kOpenFaceIntensities) expected.push_back(au + "_r");
  for (const auto& au : kOpenFacePresences) expected.push_back(au + "_c");
  for (const auto& au : kExtras) expected.push_back(au + "_r");
  // AU28's presence is OpenFace's (its intensity is not): only once, where OpenFace has it.
  for (const auto& au : kExtras)
    if (std::find(kOpenFacePresences.begin(), kOpenFacePresences.end(), au) == kOpenFacePresences.end())
      expected.push_back(au + "_c");
  const std::vector<std::string> header = openFaceFields(line);
  EXPECT_EQ(header, expected);
  if (header != expected) return {};

  std::vector<int> success;
  int number = 1;
  std::vector<double> timestamps;
  while (std::getline(in, line)) {
    ++number;
    SCOPED_TRACE("aus.csv line " + std::to_string(number));
    const std::vector<std::string> row = openFaceFields(line);
    EXPECT_EQ(row.size(), header.size());
    if (row.size() != header.size()) return {};
    EXPECT_EQ(row[0], std::to_string(number - 1)) << "frames are numbered from 1";
    EXPECT_TRUE(matches(row[1], "[0-9]+")) << "face_id '" << row[1] << "'";
    EXPECT_TRUE(matches(row[2], "[0-9]+\\.[0-9]{3}")) << "timestamp '" << row[2] << "'";
    timestamps.push_back(toNumber(row[2]));
    EXPECT_TRUE(matches(row[3], "[01]\\.[0-9]{2}")) << "confidence '" << row[3] << "'";
    EXPECT_LE(toNumber(row[3]), 1.0);
    EXPECT_TRUE(row[4] == "0" || row[4] == "1") << "success is '" << row[4] << "'";
    const bool face = row[4] == "1";
    success.push_back(face ? 1 : 0);
    for (size_t c = 5; c < row.size(); ++c) {
      const std::string& column = header[c];
      const std::string au = column.substr(0, column.size() - 2);
      const bool presence = column.ends_with("_c");
      if (!face || !kMeasured.contains(au)) {
        EXPECT_EQ(row[c], "") << column << (face ? " is not measured" : " without a face");
      } else if (presence) {
        EXPECT_TRUE(row[c] == "0" || row[c] == "1") << column << " is '" << row[c] << "'";
      } else {
        EXPECT_TRUE(matches(row[c], "[0-5]\\.[0-9]{2}")) << column << " is '" << row[c] << "'";
        EXPECT_LE(toNumber(row[c]), 5.0) << column;
      }
    }
  }
  EXPECT_EQ(success.size(), static_cast<size_t>(frames)) << "one row per frame";
  for (size_t i = 1; i < timestamps.size(); ++i) EXPECT_GT(timestamps[i], timestamps[i - 1]) << "timestamps rise";
  return success;
}

// params.csv: the exact header, the six regions for each of frames 2..`frames`, in
// that order. Returns the face's horizontal and vertical motion per frame.
std::vector<std::pair<double, double>> checkParams(const fs::path& folder, int frames) {
  SCOPED_TRACE("params.csv");
  const Csv params = readCsv(folder / "params.csv");
  EXPECT_TRUE(params.error.empty()) << params.error;
  if (!params.error.empty()) return {};
  EXPECT_EQ(params.header, kParamsHeader);
  if (params.header != kParamsHeader) return {};
  EXPECT_EQ(params.rows.size(), static_cast<size_t>(6 * (frames - 1))) << "six regions a frame from frame 2 on";
  std::vector<std::pair<double, double>> face;
  for (size_t i = 0; i < params.rows.size(); ++i) {
    const auto& row = params.rows[i];
    SCOPED_TRACE("params.csv row " + std::to_string(i + 1));
    EXPECT_EQ(row[0], std::to_string(2 + i / 6));
    EXPECT_EQ(row[1], kRegionNames[i % 6]);
    for (size_t c = 2; c < row.size(); ++c) EXPECT_TRUE(std::isfinite(toNumber(row[c]))) << params.header[c];
    EXPECT_GE(toNumber(row[row.size() - 1]), 0.0) << "fit_rmse";
    if (row[1] == "face") face.emplace_back(toNumber(row[params.column("horizontal")]),
                                            toNumber(row[params.column("vertical")]));
  }
  return face;
}

// actions.csv: its header and the same frames and regions as params.csv.
void checkActions(const fs::path& folder, int frames) {
  SCOPED_TRACE("actions.csv");
  const Csv actions = readCsv(folder / "actions.csv");
  EXPECT_TRUE(actions.error.empty()) << actions.error;
  if (!actions.error.empty()) return;
  EXPECT_EQ(actions.header, (std::vector<std::string>{"frame", "region", "horizontal", "vertical", "divergence",
                                                      "curl", "deformation", "curvature"}));
  EXPECT_EQ(actions.rows.size(), static_cast<size_t>(6 * (frames - 1)));
  for (size_t i = 0; i < actions.rows.size(); ++i) {
    EXPECT_EQ(actions.rows[i][0], std::to_string(2 + i / 6)) << "actions.csv row " << i + 1;
    EXPECT_EQ(actions.rows[i][1], kRegionNames[i % 6]) << "actions.csv row " << i + 1;
  }
}

// regions.json: {"frames": [{"frame": 1, "regions": {...} or null}, ...]}. Returns
// the frames' entries.
nlohmann::json checkRegionsJson(const fs::path& folder, int frames) {
  SCOPED_TRACE("regions.json");
  const std::string text = readAll(folder / "regions.json");
  EXPECT_TRUE(nlohmann::json::accept(text)) << "regions.json is not JSON:\n" << text.substr(0, 400);
  if (!nlohmann::json::accept(text)) return nlohmann::json::array();
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j.is_object() && j.contains("frames") && j.at("frames").is_array());
  if (!(j.is_object() && j.contains("frames") && j.at("frames").is_array())) return nlohmann::json::array();
  const nlohmann::json& list = j.at("frames");
  EXPECT_EQ(list.size(), static_cast<size_t>(frames)) << "one entry per frame";
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& entry = list[i];
    SCOPED_TRACE("regions.json entry " + std::to_string(i));
    EXPECT_TRUE(entry.is_object() && entry.contains("frame") && entry.contains("regions"));
    if (!(entry.is_object() && entry.contains("frame") && entry.contains("regions"))) continue;
    EXPECT_EQ(entry.at("frame"), static_cast<int>(i + 1));
    const nlohmann::json& regions = entry.at("regions");
    if (regions.is_null()) continue;  // no face in this frame
    EXPECT_TRUE(regions.is_object());
    std::set<std::string> keys;
    for (const auto& item : regions.items()) keys.insert(item.key());
    EXPECT_EQ(keys, std::set<std::string>(kRegionNames.begin(), kRegionNames.end()));
    for (const auto& item : regions.items()) {
      EXPECT_TRUE(item.value().is_array() && item.value().size() >= 3) << item.key();
      for (const auto& p : item.value())
        EXPECT_TRUE(p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number()) << item.key();
    }
  }
  return list;
}

// A video: exactly one of `stem`.mp4 and `stem`.avi, not empty.
void checkVideo(const fs::path& folder, const std::string& stem) {
  const bool mp4 = fs::is_regular_file(folder / (stem + ".mp4")), avi = fs::is_regular_file(folder / (stem + ".avi"));
  EXPECT_NE(mp4, avi) << "expected " << stem << ".mp4 or " << stem << ".avi in " << folder;
  if (mp4 != avi) {
    EXPECT_GT(fs::file_size(folder / (stem + (mp4 ? ".mp4" : ".avi"))), 0u);
  }
}

std::set<std::string> outputNames(const fs::path& folder) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) names.insert(entry.path().filename().string());
  return names;
}

void expectOutputFiles(const fs::path& folder) {
  std::set<std::string> names = outputNames(folder);
  const std::set<std::string> csvs{"actions.csv", "aus.csv", "aus.png", "params.csv", "regions.json", "animation.glb"};
  for (const auto& name : csvs) EXPECT_TRUE(names.count(name)) << name << " is missing from " << folder;
  // aus.png: the curves drawn, a picture of the plot's size.
  const cv::Mat plot = cv::imread((folder / "aus.png").string());
  EXPECT_EQ(plot.cols, 1200) << folder;
  EXPECT_EQ(plot.rows, 480) << folder;
  std::set<std::string> videos;
  for (const auto& name : names)
    if (!csvs.count(name)) videos.insert(name);
  const std::set<std::string> mp4s{"overlay.mp4", "face.mp4", "side_by_side.mp4"};
  const std::set<std::string> avis{"overlay.avi", "face.avi", "side_by_side.avi"};
  EXPECT_TRUE(videos == mp4s || videos == avis)
      << "besides the CSVs, aus.png, regions.json and animation.glb, expected the three videos; found "
      << videos.size() << " other entries";
  for (const char* stem : {"overlay", "face", "side_by_side"}) checkVideo(folder, stem);
}

// The whole run's outputs for a successful --regions run over `frames` frames of the
// shifting texture: every file, every frame tracked, the face moving kStepX a frame.
void expectTrackedTexture(const fs::path& out, int frames) {
  expectOutputFiles(out);
  const std::vector<int> success = checkAus(out, frames);
  EXPECT_EQ(success, std::vector<int>(frames, 1)) << "every frame has the given regions";
  const auto face = checkParams(out, frames);
  checkActions(out, frames);
  ASSERT_EQ(face.size(), static_cast<size_t>(frames - 1));
  for (size_t i = 0; i < face.size(); ++i) {
    EXPECT_NEAR(face[i].first, kStepX, 0.3) << "the face's horizontal motion into frame " << i + 2;
    EXPECT_NEAR(face[i].second, 0.0, 0.3) << "the face's vertical motion into frame " << i + 2;
  }
  // The regions follow the texture: the face's corners in the last frame lie
  // (frames - 1)·kStepX px right of where they were given.
  const nlohmann::json list = checkRegionsJson(out, frames);
  ASSERT_EQ(list.size(), static_cast<size_t>(frames));
  const Outline given = validRegions().at("face");
  for (int k : {0, frames - 1}) {
    SCOPED_TRACE("regions.json frame " + std::to_string(k + 1));
    const nlohmann::json& corners = list[k].at("regions").at("face");
    ASSERT_EQ(corners.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(corners[i][0].get<double>(), given[i].first + k * kStepX, 0.5) << "corner " << i << " x";
      EXPECT_NEAR(corners[i][1].get<double>(), given[i].second, 0.5) << "corner " << i << " y";
    }
  }
}

// --- success --------------------------------------------------------------------------

TEST(CliTrack, RegionsOnAFolderOfFrames) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", kFrames);
  writeRegions(scratch, "regions.json");
  const Result r = scratch.run({"track", "frames", "-o", "out", "--regions", "regions.json"});
  ASSERT_TRUE(trackSucceeded(r));
  EXPECT_NE(r.out.find(std::to_string(kFrames) + " frames, " + std::to_string(kFrames) + " with a tracked face"),
            std::string::npos)
      << r;
  expectTrackedTexture(scratch.path("out"), kFrames);
}

TEST(CliTrack, RegionsOnAnImagePattern) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", kFrames);
  writeRegions(scratch, "regions.json");
  const Result r = scratch.run({"track", "frames/%04d.png", "-o", "out", "--regions", "regions.json"});
  ASSERT_TRUE(r.exited && r.exitCode == 0) << r;
  // As every successful command: nothing on stderr, OpenCV's own warnings included,
  // but the progress lines (stderr is not a terminal here), the last on all frames.
  const SplitStderr err = splitProgress(r.err);
  EXPECT_EQ(err.rest, "") << "a successful run printed on stderr";
  ASSERT_FALSE(err.progress.empty()) << r;
  EXPECT_TRUE(err.progress.back().starts_with("track: " + std::to_string(kFrames) + "/" + std::to_string(kFrames) +
                                              " frames (100%)"))
      << err.progress.back();
  expectTrackedTexture(scratch.path("out"), kFrames);
}

TEST(CliTrack, FramesLimitsTheRows) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", kFrames);
  writeRegions(scratch, "regions.json");
  const Result r = scratch.run({"track", "frames", "-o", "out", "--regions", "regions.json", "--frames", "3"});
  ASSERT_TRUE(trackSucceeded(r));
  expectTrackedTexture(scratch.path("out"), 3);
}

// --frames N tracks the first N frames: a frame after them is not the run's business
// (here frame 3 has another size, and --frames 2 must not read it).
TEST(CliTrack, FramesLimitIgnoresTheFramesAfterIt) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 4);
  writePng(scratch.path("frames") / frameName(3), texture(120, 90, 5));
  writeRegions(scratch, "regions.json");
  const Result r = scratch.run({"track", "frames", "-o", "out", "--regions", "regions.json", "--frames", "2"});
  ASSERT_TRUE(trackSucceeded(r));
  expectTrackedTexture(scratch.path("out"), 2);
}

// A video that stops decoding part-way (here an MJPEG AVI cut at 60% of its bytes: its
// header still says 20 frames, FFmpeg decodes 12) is an error, not its end: exit 1,
// one line naming the frame, and the outputs of the frames before it whole (issue 21:
// a damaged file ended early with exit 0).
TEST(CliTrackPartWay, AVideoCutShortIsAnError) {
  constexpr int kCount = 20;
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", kCount);
  writeRegions(scratch, "regions.json");
  {
    cv::VideoWriter writer(scratch.path("whole.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                           cv::Size(kWidth, kHeight));
    ASSERT_TRUE(writer.isOpened());
    for (int k = 1; k <= kCount; ++k) writer.write(cv::imread((scratch.path("frames") / frameName(k)).string()));
  }
  const std::string whole = readAll(scratch.path("whole.avi"));
  writeBytes(scratch.path("cut.avi"), whole.substr(0, whole.size() * 6 / 10));
  const Result r = scratch.run({"track", "cut.avi", "-o", "out", "--regions", "regions.json"});
  EXPECT_TRUE(failedWith(withoutProgress(r), kBadInput,
                         {"'cut.avi'", "of 20 cannot be decoded", "damaged or cut short", "track stopped at frame"},
                         false));
  std::smatch held;
  ASSERT_TRUE(std::regex_search(r.err, held, std::regex("hold frames 1-([0-9]+)"))) << r;
  const int frames = std::stoi(held[1]);
  EXPECT_GE(frames, 5);
  EXPECT_LT(frames, kCount - 2);
  const fs::path out = scratch.path("out");
  expectOutputFiles(out);
  checkAus(out, frames);
  checkRegionsJson(out, frames);
}

// SIGINT or SIGTERM part-way stops the run before its next frame with every file whole:
// the videos playable with the frames written, the CSVs and regions.json to the same
// frame; exit 1 and one line naming the signal (issue 21: the default action left
// every .mp4 without its index and no regions.json, aus.png or animation.glb).
TEST(CliTrackPartWay, ASignalClosesEveryFileWhole) {
  constexpr int kCount = 240;
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", kCount);
  writeRegions(scratch, "regions.json");
  for (const auto& [signal, name] : std::vector<std::pair<int, std::string>>{{SIGINT, "SIGINT"}, {SIGTERM, "SIGTERM"}}) {
    SCOPED_TRACE(name);
    RunOptions options;
    options.signalOnProgress = signal;
    const std::string folder = "out_" + name;
    const Result r = scratch.run({"track", "frames", "-o", folder, "--regions", "regions.json"}, options);
    EXPECT_TRUE(failedWith(withoutProgress(r), kBadInput, {"interrupted by " + name, "track stopped at frame"}, false));
    std::smatch held;
    ASSERT_TRUE(std::regex_search(r.err, held, std::regex("hold frames 1-([0-9]+)"))) << r;
    const int frames = std::stoi(held[1]);
    EXPECT_GE(frames, 1);
    EXPECT_LT(frames, kCount);
    const fs::path out = scratch.path(folder);
    expectOutputFiles(out);
    checkAus(out, frames);
    checkRegionsJson(out, frames);
    for (const char* video : {"overlay.mp4", "face.mp4", "side_by_side.mp4"}) {
      cv::VideoCapture capture((out / video).string());
      ASSERT_TRUE(capture.isOpened()) << video;
      int decoded = 0;
      for (cv::Mat frame; capture.read(frame);) ++decoded;
      EXPECT_EQ(decoded, frames) << video;
    }
  }
}

// --- refusals before any work -----------------------------------------------------------

TEST(CliTrackRefusal, RegionsOrInitExactlyOnce) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 2);
  writeRegions(scratch, "regions.json");
  expectRefusal(scratch, {"track", "frames", "-o", "out"}, kBadInput, {"--regions", "--init auto"});
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json", "--init", "auto"}, kBadInput,
                {"--regions", "--init auto"});
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--init", "manual"}, kBadInput, {"--init manual", "'auto'"});
}

TEST(CliTrackRefusal, FramesAndNeutralFramesOutOfRange) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 2);
  writeRegions(scratch, "regions.json");
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json", "--frames", "1"}, kBadInput,
                {"--frames"});
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json", "--frames", "-3"}, kBadInput,
                {"--frames"});
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json", "--neutral-frames", "0"},
                kBadInput, {"--neutral-frames"});
}

TEST(CliTrackRefusal, MissingInput) {
  Scratch scratch(kScratchPrefix);
  writeRegions(scratch, "regions.json");
  expectRefusal(scratch, {"track", "nothing-here", "-o", "out", "--regions", "regions.json"}, kBadInput,
                {"'nothing-here'", "no such file"});
  expectRefusal(scratch, {"track", "nothing/%04d.png", "-o", "out", "--regions", "regions.json"}, kBadInput,
                {"'nothing/%04d.png'"});
}

// One line of ours and nothing of OpenCV's, GStreamer's or FFmpeg's (issue 21: 6-12
// lines of theirs came first).
TEST(CliTrackRefusal, ATextFileNamedAsAVideo) {
  Scratch scratch(kScratchPrefix);
  writeRegions(scratch, "regions.json");
  writeBytes(scratch.path("notes.mp4"), "not a video\n");
  expectRefusal(scratch, {"track", "notes.mp4", "-o", "out", "--regions", "regions.json"}, kBadInput,
                {"'notes.mp4'", "cannot be opened as a video"});
}

TEST(CliTrackRefusal, EmptyFolder) {
  Scratch scratch(kScratchPrefix);
  writeRegions(scratch, "regions.json");
  fs::create_directory(scratch.path("frames"));
  writeBytes(scratch.path("frames") / "notes.txt", "not an image\n");
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json"}, kBadInput,
                {"'frames'", "no images"});
}

// A folder another run is writing into is refused before any work, and the run that
// holds it is left alone (issue 21: two runs into one folder interleaved their CSVs and
// videos). The lock is an flock on out/.facsimile.lock, here held by the test.
TEST(CliTrackRefusal, AFolderAnotherRunIsWritingInto) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", kFrames);
  writeRegions(scratch, "regions.json");
  fs::create_directory(scratch.path("out"));
  const std::string lockFile = (scratch.path("out") / ".facsimile.lock").string();
  const int fd = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const Result r = scratch.run({"track", "frames", "-o", "out", "--regions", "regions.json"});
  EXPECT_TRUE(failedWith(r, kBadInput, {"-o 'out'", "another facsimile run"}, true)) << r;
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch.path("out")), fs::directory_iterator()), 1)
      << "the refused run wrote into the folder";
  ::close(fd);
  fs::remove(lockFile);
  // Once it is free the folder takes a run, and is left without the lock file.
  ASSERT_TRUE(trackSucceeded(scratch.run({"track", "frames", "-o", "out", "--regions", "regions.json"})));
  EXPECT_FALSE(fs::exists(lockFile));
}

TEST(CliTrackRefusal, OneFrameOnly) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 1);
  writeRegions(scratch, "regions.json");
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json"}, kBadInput,
                {"'frames'", "one frame only"});
}

// The second frame is read before anything is written: refused cleanly.
TEST(CliTrackRefusal, SecondFrameOfAnotherSize) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 3);
  writePng(scratch.path("frames") / frameName(2), texture(120, 90, 5));
  writeRegions(scratch, "regions.json");
  expectRefusal(scratch, {"track", "frames", "-o", "out", "--regions", "regions.json"}, kBadInput,
                {"'frames'", "frame 2 is 120x90", "the first was 160x120"});
}

TEST(CliTrackRefusal, BadRegionsFiles) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 2);
  const std::vector<std::string> track{"track", "frames", "-o", "out", "--regions"};
  auto with = [&](const std::string& file) {
    std::vector<std::string> args = track;
    args.push_back(file);
    return args;
  };
  expectRefusal(scratch, with("absent.json"), kBadInput, {"'absent.json'", "no such file"});

  writeBytes(scratch.path("malformed.json"), "{\"face\": [[30, 12], [125, 12],\n");
  expectRefusal(scratch, with("malformed.json"), kBadInput, {"'malformed.json'", "malformed JSON"});

  auto regions = validRegions();
  regions["nose"] = {{70, 60}, {90, 60}, {80, 75}};
  writeRegions(scratch, "unknown.json", regions);
  expectRefusal(scratch, with("unknown.json"), kBadInput, {"'unknown.json'", "unknown region 'nose'"});

  regions = validRegions();
  regions.erase("mouth");
  writeRegions(scratch, "missing.json", regions);
  expectRefusal(scratch, with("missing.json"), kBadInput, {"'missing.json'", "'mouth'", "missing"});

  regions = validRegions();
  regions["eye_left"][1] = {160.5, 44};  // x beyond the last column (159)
  writeRegions(scratch, "outside.json", regions);
  expectRefusal(scratch, with("outside.json"), kBadInput, {"'outside.json'", "'eye_left'", "outside the 160x120"});

  regions = validRegions();
  regions["brow_left"] = {{90, 30}, {94, 30}, {94, 33}, {90, 33}};  // about 16 pixels
  writeRegions(scratch, "small.json", regions);
  expectRefusal(scratch, with("small.json"), kBadInput, {"'small.json'", "'brow_left'", "fewer than the 30"});

  regions = validRegions();
  regions["eye_right"].pop_back();  // a quad with three corners
  writeRegions(scratch, "corners.json", regions);
  expectRefusal(scratch, with("corners.json"), kBadInput, {"'corners.json'", "'eye_right'", "4 corners"});

  // A number no double holds: the JSON library's own words, with the file's name.
  writeBytes(scratch.path("huge.json"), "{\"face\": [[1e999, 12]]}\n");
  expectRefusal(scratch, with("huge.json"), kBadInput, {"'huge.json'", "malformed JSON"});

  // An outline of more points than any outline has (a million tracked at 0.2 fps).
  regions = validRegions();
  Outline many;
  for (int i = 0; i < 1001; ++i) {
    const double a = 2.0 * M_PI * i / 1001.0;
    many.push_back({78 + 20 * std::cos(a), 88 + 6 * std::sin(a)});
  }
  regions["mouth"] = many;
  writeRegions(scratch, "many.json", regions);
  expectRefusal(scratch, with("many.json"), kBadInput, {"'many.json'", "'mouth'", "1001 points", "1000"});
}

// `track`'s own regions.json starts a track from its first frame's regions.
TEST(CliTrack, RegionsFromAnEarlierTracksRegionsJson) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 3);
  writeRegions(scratch, "regions.json");
  ASSERT_TRUE(trackSucceeded(scratch.run({"track", "frames", "-o", "first", "--regions", "regions.json"})));
  const Result r = scratch.run({"track", "frames", "-o", "again", "--regions", "first/regions.json"});
  ASSERT_TRUE(trackSucceeded(r));
  const nlohmann::json first = nlohmann::json::parse(readAll(scratch.path("first/regions.json")));
  const nlohmann::json again = nlohmann::json::parse(readAll(scratch.path("again/regions.json")));
  EXPECT_EQ(again.at("frames")[0].at("regions"), first.at("frames")[0].at("regions"));
}

// --- a failure part-way ------------------------------------------------------------------

// Frame 4 of 5 has another size. It is found after frames were written, so the
// command fails with the bad frame named and leaves complete files for frames 1-3.
TEST(CliTrackPartWay, FrameOfAnotherSizeStopsAfterTheFramesBeforeIt) {
  constexpr int kBad = 4;
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 5);
  writePng(scratch.path("frames") / frameName(kBad), texture(120, 90, 5));
  writeRegions(scratch, "regions.json");
  const Result r = scratch.run({"track", "frames", "-o", "out", "--regions", "regions.json"});
  EXPECT_TRUE(failedWith(withoutProgress(r), kBadInput,
                         {"'frames'", "frame 4 is 120x90", "the first was 160x120", "track stopped at frame 4",
                          "frames 1-3"},
                         false));
  const fs::path out = scratch.path("out");
  expectOutputFiles(out);
  const std::vector<int> success = checkAus(out, kBad - 1);
  EXPECT_EQ(std::count(success.begin(), success.end(), 0), 0) << "a frame before the bad one has success 0";
  checkParams(out, kBad - 1);
  checkActions(out, kBad - 1);
  checkRegionsJson(out, kBad - 1);
  for (const auto& name : outputNames(out)) EXPECT_FALSE(name.starts_with(".")) << "a temporary left: " << name;
}

// --- --init auto -------------------------------------------------------------------------

// Megamind.avi opens on a frame without a face; the cascades find one a few frames on,
// and the landmarks with it.
TEST(CliTrackAuto, FindsTheFaceInMegamind) {
  Scratch scratch(kScratchPrefix);
  const std::string video = opencvData("Megamind.avi");
  const Result r = scratch.run({"track", video, "-o", "out", "--init", "auto", "--frames", "12"});
  ASSERT_TRUE(trackSucceeded(r));
  EXPECT_NE(r.out.find("12 frames, "), std::string::npos) << r;
  EXPECT_NE(r.out.find(": face "), std::string::npos) << "no 'frame N: face WxH at ...' line\n" << r;
  // The 3D face is fitted to the first tracked frame from the face's 68 landmarks.
  EXPECT_NE(r.out.find("(points from its 68 landmarks)"), std::string::npos) << r;
  // The landmarks have their own line in the per-frame times.
  EXPECT_NE(r.out.find(", landmarks "), std::string::npos) << r;
  const fs::path out = scratch.path("out");
  expectOutputFiles(out);
  const std::vector<int> success = checkAus(out, 12);
  ASSERT_EQ(success.size(), 12u);
  EXPECT_EQ(success[0], 0) << "frame 1 of Megamind.avi has no face";
  EXPECT_NE(std::count(success.begin() + 1, success.end(), 1), 0) << "no later frame has a face";
  const nlohmann::json list = checkRegionsJson(out, 12);
  ASSERT_EQ(list.size(), 12u);
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(list[i].at("regions").is_null(), success[i] == 0) << "regions.json and aus.csv disagree on frame "
                                                                   << i + 1;
    // Each tracked frame has the face's 68 landmarks, in the frame.
    EXPECT_EQ(list[i].contains("landmarks"), success[i] == 1) << "frame " << i + 1;
    if (list[i].contains("landmarks")) {
      const nlohmann::json& points = list[i].at("landmarks");
      ASSERT_EQ(points.size(), 68u) << "frame " << i + 1;
      for (const auto& p : points) {
        EXPECT_GE(p.at(0).get<double>(), 0.0);
        EXPECT_LT(p.at(0).get<double>(), 720.0);
        EXPECT_GE(p.at(1).get<double>(), 0.0);
        EXPECT_LT(p.at(1).get<double>(), 528.0);
      }
    }
  }
}

// Megamind.avi cuts from the woman to the man at frame 100: a new track, a new
// face_id; every row of a track has its track's id.
TEST(CliTrackAuto, ADifferentFaceAfterACutHasItsOwnFaceId) {
  Scratch scratch(kScratchPrefix);
  const Result r = scratch.run({"track", opencvData("Megamind.avi"), "-o", "out", "--init", "auto", "--frames", "110"});
  ASSERT_TRUE(trackSucceeded(r));
  const fs::path out = scratch.path("out");
  const std::vector<int> success = checkAus(out, 110);
  ASSERT_EQ(success.size(), 110u);
  std::istringstream in(readAll(out / "aus.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> ids;
  while (std::getline(in, line)) ids.push_back(openFaceFields(line).at(1));
  ASSERT_EQ(ids.size(), 110u);
  for (int frame = 2; frame <= 99; ++frame) EXPECT_EQ(ids[frame - 1], "0") << "frame " << frame << ", the woman";
  for (int frame = 100; frame <= 110; ++frame) EXPECT_EQ(ids[frame - 1], "1") << "frame " << frame << ", the man";
  EXPECT_EQ(success[99], 1) << "the man is tracked from the cut on";
}

// A texture without a face: every frame is written with success 0, and the command
// then fails, saying so and pointing at --regions.
TEST(CliTrackAuto, NoFaceAnywhereFailsAfterWritingTheFrames) {
  Scratch scratch(kScratchPrefix);
  writeFrames(scratch, "frames", 4);
  const Result r = scratch.run({"track", "frames", "-o", "out", "--init", "auto"});
  EXPECT_TRUE(failedWith(withoutProgress(r), kBadInput, {"'frames'", "no face found", "--regions"}, false));
  const fs::path out = scratch.path("out");
  expectOutputFiles(out);
  const std::vector<int> success = checkAus(out, 4);
  EXPECT_EQ(success, std::vector<int>(4, 0));
  checkParams(out, 1);  // header only
  const nlohmann::json list = checkRegionsJson(out, 4);
  for (const auto& entry : list) EXPECT_TRUE(entry.at("regions").is_null());
}

}  // namespace
}  // namespace facsimile::cli
