// `facsimile track`'s 3D face (issue 5) as a user meets it, run as a child process on
// a synthetic smile (`facsimile synth`, the closed loop's own input: a face whose
// first-frame regions are known): face.mp4 and side_by_side.mp4 hold every frame at
// their sizes, animation.glb re-reads with tinygltf with one keyframe per frame, one
// morph target per AU target, the tracker's AUs as its weights and a head rotation
// channel; stderr holds the progress lines and nothing else; an output folder that
// cannot be made is refused before any work; a write that fails part-way (a file-size
// limit, as a full disk) stops the run with one line naming the file and leaves the
// other files valid.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "cli/progress_lines.h"
#include "face/action_units.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;
namespace fs = std::filesystem;

constexpr const char* kScratchPrefix = "facsimile-track-face";
constexpr int kFrames = 16;  // of the smile (30 in the paper): its rise and peak
// The smile's neutral lead-in at 16 frames is frames 1-4 (synth/au_timeline.h): the
// AUs calibrate on frames 2-4 (the first has no motion), as `demo` does.
constexpr const char* kNeutralFrames = "3";

// The lines of a text.
std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct Video {
  int frames = -1;
  cv::Size size;
  std::vector<cv::Mat> pictures;
};
Video readVideo(const fs::path& path) {
  Video v;
  cv::VideoCapture capture(path.string());
  if (!capture.isOpened()) return v;
  v.frames = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_COUNT));
  for (cv::Mat frame; capture.read(frame);) v.pictures.push_back(frame.clone());
  if (!v.pictures.empty()) v.size = v.pictures[0].size();
  return v;
}

double meanAbsDifference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// aus.csv's AU columns: per frame, name → intensity (0-5); an empty cell (an AU the
// tracker does not read) has no entry.
std::vector<std::map<std::string, double>> readAus(const fs::path& path) {
  std::vector<std::map<std::string, double>> rows;
  const std::vector<std::string> lines = linesOf(readAll(path));
  if (lines.empty()) return rows;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) {
      const size_t start = cell.find_first_not_of(' ');
      cells.push_back(start == std::string::npos ? std::string() : cell.substr(start));
    }
    return cells;
  };
  const std::vector<std::string> header = split(lines[0]);
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> cells = split(lines[i]);
    std::map<std::string, double> row;
    for (size_t c = 0; c < header.size() && c < cells.size(); ++c)
      if (header[c].starts_with("AU") && header[c].ends_with("_r") && !cells[c].empty())
        row[header[c].substr(0, header[c].size() - 2)] = std::stod(cells[c]);  // AU12, AU12_L, ...
    rows.push_back(row);
  }
  return rows;
}

// The smile, synthesised once for the whole suite (synth writes frames/,
// regions.json, truth_aus.csv).
class TrackFace : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sequence_ = std::make_unique<Scratch>(kScratchPrefix);
    const Result r = sequence_->run({"synth", "--sequence", "smile", "--frames", std::to_string(kFrames), "-o", "seq"});
    ASSERT_TRUE(succeeded(r)) << r;  // synth has no progress lines
  }
  static void TearDownTestSuite() { sequence_.reset(); }
  static std::string frames() { return (sequence_->path("seq") / "frames").string(); }
  static std::string regions() { return (sequence_->path("seq") / "regions.json").string(); }
  static std::unique_ptr<Scratch> sequence_;
};
std::unique_ptr<Scratch> TrackFace::sequence_;

TEST_F(TrackFace, DrivesTheFaceWithTheTrackedAus) {
  Scratch scratch(kScratchPrefix);
  const Result r = scratch.run({"track", frames(), "-o", "out", "--regions", regions(), "--neutral-frames", kNeutralFrames});
  ASSERT_TRUE(r.exited && r.exitCode == 0) << r;
  EXPECT_NE(r.out.find("3D face: the generic face fitted to frame 1"), std::string::npos) << r;
  EXPECT_NE(r.out.find("face.mp4, side_by_side.mp4, animation.glb"), std::string::npos) << r;
  // stderr is not a terminal here: plain progress lines, ending on the whole run.
  const SplitStderr err = splitProgress(r.err);
  EXPECT_EQ(err.rest, "") << "stderr holds more than progress lines\n" << r;
  ASSERT_FALSE(err.progress.empty()) << r;
  EXPECT_LE(err.progress.size(), 11u) << "more than one line per tenth";
  EXPECT_TRUE(err.progress.back().starts_with("track: 16/16 frames (100%)")) << err.progress.back();

  const fs::path out = scratch.path("out");
  const Video face = readVideo(out / "face.mp4");
  const Video row = readVideo(out / "side_by_side.mp4");
  const Video overlay = readVideo(out / "overlay.mp4");
  ASSERT_EQ(face.frames, kFrames);
  ASSERT_EQ(row.frames, kFrames);
  ASSERT_EQ(static_cast<int>(face.pictures.size()), kFrames);
  ASSERT_EQ(static_cast<int>(row.pictures.size()), kFrames);
  ASSERT_EQ(static_cast<int>(overlay.pictures.size()), kFrames);
  EXPECT_EQ(face.size, cv::Size(330, 330)) << "a square of the frame's height";
  EXPECT_EQ(row.size, cv::Size(440 + 440 + 330, 330)) << "input | overlay | face";
  // A face is drawn, not a blank picture.
  cv::Scalar mean, deviation;
  cv::meanStdDev(face.pictures[0], mean, deviation);
  EXPECT_GT(deviation[1], 15.0) << "face.mp4's first frame is nearly one colour";
  // side_by_side's columns are the input, the overlay and the face (to the codec's loss).
  const cv::Mat input = cv::imread((fs::path(frames()) / "0001.png").string(), cv::IMREAD_COLOR);
  for (int f : {0, kFrames - 1}) {
    SCOPED_TRACE("frame " + std::to_string(f + 1));
    const cv::Mat& picture = row.pictures[f];
    if (f == 0) {
      EXPECT_LT(meanAbsDifference(picture(cv::Rect(0, 0, 440, 330)), input), 6.0);
    }
    EXPECT_LT(meanAbsDifference(picture(cv::Rect(440, 0, 440, 330)), overlay.pictures[f]), 6.0);
    EXPECT_LT(meanAbsDifference(picture(cv::Rect(880, 0, 330, 330)), face.pictures[f]), 6.0);
  }

  // animation.glb with tinygltf: keyframes, targets, weights, the rotation channel.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, (out / "animation.glb").string())) << error;
  ASSERT_EQ(model.meshes.size(), 1u);
  const tinygltf::Mesh& mesh = model.meshes[0];
  const size_t targets = mesh.primitives.at(0).targets.size();
  EXPECT_EQ(targets, face::genericAuBasis().targets.size()) << "one morph target per AU target";
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& animation = model.animations[0];
  auto floats = [&](int accessor) {
    const tinygltf::Accessor& a = model.accessors.at(accessor);
    const tinygltf::BufferView& view = model.bufferViews.at(a.bufferView);
    const float* data =
        reinterpret_cast<const float*>(model.buffers.at(view.buffer).data.data() + view.byteOffset + a.byteOffset);
    return std::vector<float>(data, data + a.count * tinygltf::GetNumComponentsInType(a.type));
  };
  std::vector<float> weights, rotations, times;
  for (const tinygltf::AnimationChannel& c : animation.channels) {
    const tinygltf::AnimationSampler& s = animation.samplers.at(c.sampler);
    if (c.target_path == "weights") weights = floats(s.output), times = floats(s.input);
    if (c.target_path == "rotation") rotations = floats(s.output);
  }
  ASSERT_EQ(times.size(), static_cast<size_t>(kFrames)) << "one keyframe per frame";
  EXPECT_NEAR(times.back(), (kFrames - 1) / 25.0, 1e-4) << "at the video's frame rate (the folder's 25 fps)";
  ASSERT_EQ(weights.size(), kFrames * targets);
  ASSERT_EQ(rotations.size(), 4u * kFrames) << "a head rotation channel, one rotation per frame";
  // The weights are the tracker's AUs on the face's scale: aus.csv's r / 5, to the
  // CSV's two decimals (0.005 of 5: 0.001 of a weight).
  const auto aus = readAus(out / "aus.csv");
  ASSERT_EQ(aus.size(), static_cast<size_t>(kFrames));
  const tinygltf::Value& names = mesh.extras.Get("targetNames");
  ASSERT_TRUE(names.IsArray());
  std::set<std::string> targetNames;
  for (size_t t = 0; t < targets; ++t) targetNames.insert(names.Get(static_cast<int>(t)).Get<std::string>());
  double peak = 0.0;
  for (size_t t = 0; t < targets; ++t) {
    const std::string name = names.Get(static_cast<int>(t)).Get<std::string>();
    // An AU read on each side too (AU12_L, AU12_R) moves the face by its sides' targets
    // alone, which add up to the AU's: its own target stays still.
    const bool bySides = aus[0].contains(name + "_L") && aus[0].contains(name + "_R") &&
                         targetNames.contains(name + "_L") && targetNames.contains(name + "_R");
    for (int f = 0; f < kFrames; ++f) {
      const auto it = aus[f].find(name);
      const double expected = bySides || it == aus[f].end() ? 0.0 : std::clamp(it->second / 5.0, 0.0, 1.0);
      ASSERT_NEAR(weights[f * targets + t], expected, 0.001 + 1e-6) << name << " frame " << f + 1;
      if (name == "AU12_L" || name == "AU12_R") peak = std::max(peak, expected);
    }
  }
  EXPECT_GT(peak, 0.3) << "the smile's AU12 drives the face, by its sides";
  // The face moved with it: the peak frame differs from the first more than the
  // neutral second frame does.
  int peakFrame = 0;
  for (int f = 0; f < kFrames; ++f)
    if (aus[f].at("AU12") > aus[peakFrame].at("AU12")) peakFrame = f;
  EXPECT_GT(meanAbsDifference(face.pictures[peakFrame], face.pictures[0]),
            2.0 * meanAbsDifference(face.pictures[1], face.pictures[0]) + 0.3);

  // The face a user gives instead: the animation.glb just written, read as --face.
  const Result again = scratch.run({"track", frames(), "-o", "again", "--regions", regions(), "--frames", "3",
                                    "--face", "out/animation.glb"});
  ASSERT_TRUE(again.exited && again.exitCode == 0) << again;
  EXPECT_NE(again.out.find("3D face: 'out/animation.glb'"), std::string::npos) << again;
  EXPECT_EQ(readVideo(scratch.path("again") / "face.mp4").frames, 3);
}

// -o inside a file: no folder can be made there. Refused before any work.
TEST_F(TrackFace, UnwritableOutputFolderRefusedBeforeAnyWork) {
  Scratch scratch(kScratchPrefix);
  writeBytes(scratch.path("notes.txt"), "a file, not a folder\n");
  expectRefusal(scratch, {"track", frames(), "-o", "notes.txt/out", "--regions", regions()}, kBadInput,
                {"'notes.txt/out'", "is a file"});
}

// A file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored: writes past it fail with EFBIG,
// as on a full disk) that the overlay and the face videos fit under and
// side_by_side.mp4 does not: the run fails with one line naming that file, which is
// removed (it would play nowhere); the others are complete and valid.
TEST_F(TrackFace, AWriteThatFailsIsNamedAndTheOtherFilesStayValid) {
  Scratch scratch(kScratchPrefix);
  // Find the sizes first, unlimited.
  const Result sized = scratch.run({"track", frames(), "-o", "sized", "--regions", regions(), "--neutral-frames", kNeutralFrames});
  ASSERT_TRUE(sized.exited && sized.exitCode == 0) << sized;
  const auto sizeOf = [&](const char* name) { return fs::file_size(scratch.path("sized") / name); };
  const std::uintmax_t big = sizeOf("side_by_side.mp4");
  std::uintmax_t small = 0;
  for (const char* name : {"overlay.mp4", "face.mp4", "aus.csv", "params.csv", "actions.csv", "aus.png"})
    small = std::max(small, sizeOf(name));
  ASSERT_LT(small + 4096, big) << "side_by_side.mp4 is expected to be the largest video";
  const rlim_t limit = (small + big) / 2;

  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous = ::signal(SIGXFSZ, SIG_IGN);  // inherited: the child gets EFBIG, not a signal
  rlimit lowered = saved;
  lowered.rlim_cur = limit;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lowered), 0);
  const Result r = scratch.run({"track", frames(), "-o", "out", "--regions", regions(), "--neutral-frames", kNeutralFrames});
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::signal(SIGXFSZ, previous);

  EXPECT_TRUE(failedWith(withoutProgress(r), kBadInput,
                         {"hold every frame, except side_by_side.mp4 (could not be written", "and was removed"}, false))
      << r;
  const fs::path out = scratch.path("out");
  EXPECT_FALSE(fs::exists(out / "side_by_side.mp4")) << "a video that is not whole is not left under its name";
  EXPECT_EQ(readVideo(out / "overlay.mp4").frames, kFrames);
  EXPECT_EQ(static_cast<int>(readVideo(out / "face.mp4").pictures.size()), kFrames);
  EXPECT_EQ(readAus(out / "aus.csv").size(), static_cast<size_t>(kFrames)) << "aus.csv holds every frame";
  EXPECT_EQ(readAll(out / "aus.csv"), readAll(scratch.path("sized") / "aus.csv"));
  EXPECT_EQ(readAll(out / "params.csv"), readAll(scratch.path("sized") / "params.csv"));
  EXPECT_FALSE(cv::imread((out / "aus.png").string()).empty()) << "aus.png is written all the same";
}

}  // namespace
}  // namespace facsimile::cli
