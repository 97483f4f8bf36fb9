// The facsimile CLI as a user meets it. Each test runs build/facsimile as a child
// process (fork/exec, no shell) in a fresh folder, and checks the exit code, what it
// printed and which files it left. A refusal must be exit 1 (bad input) or 2 (bad
// command line), exactly one stderr line "facsimile: ..." naming the input, nothing
// on stdout, no signal, and no output file or stray temporary (.<name>.tmp-*) left behind.
//
// Children run with FACSIMILE_VALIDATE=1, so a Vulkan validation error in any GPU
// path shows up on their stderr and fails the test; the no-Vulkan tests unset it,
// as a user without a driver would not have it set.
//
// The child process, its environment and the refusal checks are in cli_support.h.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>
#include <regex>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "cli/cli_support.h"
#include "support/gpu_test.h"

namespace facsimile::cli {
namespace {

using namespace facsimile::testing::cli;
namespace fs = std::filesystem;

constexpr int kBadCommandLine = 2;
constexpr const char* kMissingIcd = "/nonexistent/facsimile-no-such-icd.json";

// As if Mesa's lavapipe (and every other driver) were not installed.
Environment withoutVulkan() {
  Environment env;
  env.set("VK_ICD_FILENAMES", kMissingIcd).set("VK_DRIVER_FILES", kMissingIcd).unset("FACSIMILE_VALIDATE");
  return env;
}

// --- inputs -------------------------------------------------------------------

constexpr int kWidth = 112, kHeight = 96;  // above the facsimile preset's 88-px minimum
constexpr double kShiftX = 1.5, kShiftY = 0.0;

// a.png, b.png: kWidth×kHeight texture and the same shifted by (kShiftX, kShiftY).
void writeShiftedPair(const Scratch& scratch) {
  const cv::Mat a = texture(kWidth, kHeight, 11);
  writePng(scratch.path("a.png"), a);
  writePng(scratch.path("b.png"), shifted(a, kShiftX, kShiftY));
}

// Little-endian 32-bit words, for hand-made .flo headers.
std::string le32(std::uint32_t word) {
  std::string bytes(4, '\0');
  for (int i = 0; i < 4; ++i) bytes[i] = static_cast<char>((word >> (8 * i)) & 0xffu);
  return bytes;
}

std::string floHeader(std::uint32_t width, std::uint32_t height) {
  return "PIEH" + le32(width) + le32(height);
}

void writeTruth(const fs::path& path, int width, int height, float u, float v) {
  const cv::Mat truth(height, width, CV_32FC2, cv::Scalar(u, v));
  ASSERT_TRUE(cv::writeOpticalFlow(path.string(), truth)) << "cannot write " << path;
}

cv::Mat readFlow(const fs::path& path) {
  return cv::readOpticalFlow(path.string());
}

std::set<std::string> keysOf(const nlohmann::json& object) {
  std::set<std::string> keys;
  for (const auto& item : object.items()) keys.insert(item.key());
  return keys;
}

// j[key] without operator[]'s hazards: on a const object a missing key is undefined
// behaviour, on a mutable one it inserts the key (hiding its absence from keysOf).
const nlohmann::json& member(const nlohmann::json& j, const std::string& key) {
  static const nlohmann::json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

double number(const nlohmann::json& j, const std::string& key) {
  const nlohmann::json& value = member(j, key);
  return value.is_number() ? value.get<double>() : std::nan("");
}

const std::set<std::string> kPeerKeys{"cpu", "gpu", "opencv_dis_medium", "opencv_farneback"};

// Parses flowcmp --json output and checks everything but epe and the sizes.
nlohmann::json parseComparison(const Result& r, const std::string& preset) {
  if (!nlohmann::json::accept(r.out)) {
    ADD_FAILURE() << "stdout is not valid JSON\n" << r;
    return {};
  }
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.is_object());
  EXPECT_EQ(member(j, "preset"), preset);
  EXPECT_TRUE(member(j, "width").is_number_integer());
  EXPECT_TRUE(member(j, "height").is_number_integer());
  const nlohmann::json& stages = member(j, "stages");
  EXPECT_EQ(keysOf(stages), (std::set<std::string>{"bandpass", "correlation", "propagation"}));
  for (const auto& [name, stage] : stages.items()) {
    SCOPED_TRACE("stage " + name);
    EXPECT_EQ(keysOf(stage), (std::set<std::string>{"max_abs_diff", "mean_abs_diff"}));
    // NaN (a missing or non-numeric value) fails both.
    EXPECT_GE(number(stage, "max_abs_diff"), number(stage, "mean_abs_diff"));
    EXPECT_GE(number(stage, "mean_abs_diff"), 0.0);
  }
  const nlohmann::json& flow = member(j, "flow");
  EXPECT_EQ(keysOf(flow), (std::set<std::string>{"max_abs_diff", "mean_abs_diff"}));
  // The GPU must reproduce the CPU reference's final flow to 1e-3 px.
  EXPECT_LE(number(flow, "max_abs_diff"), 1e-3);
  EXPECT_GE(number(flow, "mean_abs_diff"), 0.0);
  const nlohmann::json& times = member(j, "time_ms");
  EXPECT_EQ(keysOf(times), kPeerKeys);
  for (const auto& key : kPeerKeys) EXPECT_GT(number(times, key), 0.0) << "time_ms." << key;
  return j;
}

// Every peer's end-point error: a number in [0, below).
void expectEpe(const nlohmann::json& j, double below) {
  const nlohmann::json& epe = member(j, "epe");
  EXPECT_EQ(keysOf(epe), kPeerKeys);
  for (const auto& key : kPeerKeys) {
    EXPECT_GE(number(epe, key), 0.0) << "epe." << key;
    if (key == "cpu" || key == "gpu") {
      EXPECT_LT(number(epe, key), below) << "epe." << key;
    }
  }
}

// --- success --------------------------------------------------------------------

TEST(CliFlow, CpuPaperWritesFloAndPng) {
  Scratch scratch;
  writeShiftedPair(scratch);
  const Result r = scratch.run(
      {"flow", "a.png", "b.png", "-o", "out.flo", "--png", "vis.png", "--backend", "cpu", "--preset", "paper"});
  ASSERT_TRUE(succeeded(r));
  EXPECT_EQ(scratch.files(), (std::set<std::string>{"a.png", "b.png", "out.flo", "vis.png"}));
  const cv::Mat flow = readFlow(scratch.path("out.flo"));
  ASSERT_FALSE(flow.empty()) << "OpenCV cannot read out.flo";
  EXPECT_EQ(flow.type(), CV_32FC2);
  EXPECT_EQ(flow.size(), cv::Size(kWidth, kHeight));
  EXPECT_TRUE(cv::checkRange(flow)) << "out.flo holds NaN or infinity";
  const cv::Mat vis = cv::imread(scratch.path("vis.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(vis.empty()) << "vis.png is not an image";
  EXPECT_EQ(vis.channels(), 3);
  EXPECT_EQ(vis.size(), cv::Size(kWidth, kHeight));
}

TEST(CliFlow, GpuPaperAgreesWithCpuPaper) {
  Scratch scratch;
  writeShiftedPair(scratch);
  const Result gpu = scratch.run(
      {"flow", "a.png", "b.png", "-o", "gpu.flo", "--png", "vis.png", "--backend", "gpu", "--preset", "paper"});
  ASSERT_TRUE(succeeded(gpu));
  const Result cpu = scratch.run({"flow", "a.png", "b.png", "-o", "cpu.flo", "--backend", "cpu", "--preset", "paper"});
  ASSERT_TRUE(succeeded(cpu));
  EXPECT_EQ(scratch.files(), (std::set<std::string>{"a.png", "b.png", "cpu.flo", "gpu.flo", "vis.png"}));
  const cv::Mat g = readFlow(scratch.path("gpu.flo")), c = readFlow(scratch.path("cpu.flo"));
  ASSERT_FALSE(g.empty());
  ASSERT_FALSE(c.empty());
  ASSERT_EQ(g.size(), cv::Size(kWidth, kHeight));
  ASSERT_EQ(c.size(), g.size());
  const cv::Mat vis = cv::imread(scratch.path("vis.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(vis.empty());
  EXPECT_EQ(vis.channels(), 3);
  // The same parity bound flowcmp holds the GPU to.
  EXPECT_LE(cv::norm(g, c, cv::NORM_INF), 1e-3);
}

TEST(CliFlow, DefaultPresetOnGpuRecoversTheShift) {
  Scratch scratch;
  writeShiftedPair(scratch);
  // No --preset, no --backend: the facsimile preset on the GPU.
  const Result r = scratch.run({"flow", "a.png", "b.png", "-o", "out.flo", "--png", "vis.png"});
  ASSERT_TRUE(succeeded(r));
  EXPECT_EQ(scratch.files(), (std::set<std::string>{"a.png", "b.png", "out.flo", "vis.png"}));
  const cv::Mat flow = readFlow(scratch.path("out.flo"));
  ASSERT_FALSE(flow.empty());
  ASSERT_EQ(flow.size(), cv::Size(kWidth, kHeight));
  ASSERT_TRUE(cv::checkRange(flow));
  constexpr int kBorder = 8;  // reflected borders do not move with the shift
  const cv::Scalar mean = cv::mean(flow(cv::Rect(kBorder, kBorder, kWidth - 2 * kBorder, kHeight - 2 * kBorder)));
  EXPECT_NEAR(mean[0], kShiftX, 0.5);
  EXPECT_NEAR(mean[1], kShiftY, 0.5);
  const cv::Mat vis = cv::imread(scratch.path("vis.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(vis.empty());
  EXPECT_EQ(vis.channels(), 3);
  EXPECT_EQ(vis.size(), cv::Size(kWidth, kHeight));
}

// --- flowcmp --------------------------------------------------------------------

TEST(CliFlowcmp, JsonOnTheBuiltInPair) {
  Scratch scratch;
  const Result r = scratch.run({"flowcmp", "--json"});  // the default (facsimile) preset
  ASSERT_TRUE(succeeded(r));
  const nlohmann::json j = parseComparison(r, "facsimile");
  EXPECT_EQ(keysOf(j), (std::set<std::string>{"width", "height", "preset", "stages", "flow", "time_ms", "epe"}));
  EXPECT_EQ(member(j, "width"), 440);
  EXPECT_EQ(member(j, "height"), 330);
  expectEpe(j, 0.5);  // the built-in pair knows its truth
  EXPECT_TRUE(scratch.files().empty());
}

TEST(CliFlowcmp, JsonWithGroundTruthReportsEpe) {
  Scratch scratch;
  writeShiftedPair(scratch);
  writeTruth(scratch.path("t.flo"), kWidth, kHeight, static_cast<float>(kShiftX), static_cast<float>(kShiftY));
  const Result r = scratch.run({"flowcmp", "a.png", "b.png", "--gt", "t.flo", "--json"});
  ASSERT_TRUE(succeeded(r));
  const nlohmann::json j = parseComparison(r, "facsimile");
  EXPECT_EQ(keysOf(j), (std::set<std::string>{"width", "height", "preset", "stages", "flow", "time_ms", "epe"}));
  EXPECT_EQ(member(j, "width"), kWidth);
  EXPECT_EQ(member(j, "height"), kHeight);
  expectEpe(j, 0.5);  // against the true shift; against zero it would be about 1.5 px
  EXPECT_EQ(scratch.files(), (std::set<std::string>{"a.png", "b.png", "t.flo"}));
}

TEST(CliFlowcmp, JsonWithoutGroundTruthHasNoEpe) {
  Scratch scratch;
  const std::string first = opencvData("rubberwhale1.png", "image"), second = opencvData("rubberwhale2.png", "image");
  const cv::Mat image = cv::imread(first, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const Result r = scratch.run({"flowcmp", first, second, "--preset", "paper", "--json"});
  ASSERT_TRUE(succeeded(r));
  const nlohmann::json j = parseComparison(r, "paper");
  EXPECT_EQ(keysOf(j), (std::set<std::string>{"width", "height", "preset", "stages", "flow", "time_ms"}));
  EXPECT_EQ(member(j, "width"), image.cols);
  EXPECT_EQ(member(j, "height"), image.rows);
  EXPECT_TRUE(scratch.files().empty());
}

TEST(CliFlowcmp, TablePrints) {
  Scratch scratch;
  const Result r = scratch.run({"flowcmp", "--preset", "paper"});
  ASSERT_TRUE(succeeded(r));
  EXPECT_FALSE(nlohmann::json::accept(r.out)) << "expected the table, got JSON";
  for (const char* line :
       {"size 440x330, preset paper", "device: llvmpipe", "GPU vs CPU", "band-pass", "correlation", "propagation",
        "final flow (px)", "facsimile CPU", "facsimile GPU", "OpenCV DIS medium", "OpenCV Farneback", "EPE px"})
    EXPECT_NE(r.out.find(line), std::string::npos) << "the table lacks '" << line << "'\n" << r;
  EXPECT_TRUE(scratch.files().empty());
}

// --- info and --device ----------------------------------------------------------

TEST(CliInfo, ListsLavapipeAndItsSubgroupSize) {
  Scratch scratch;
  const Result r = scratch.run({"info"});
  ASSERT_TRUE(succeeded(r));
  EXPECT_NE(r.out.find("llvmpipe"), std::string::npos) << r;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("chosen: [0-9]+ \\(llvmpipe[^\n]*subgroup size ([0-9]+)")))
      << "no 'chosen: ... llvmpipe ... subgroup size N' line\n"
      << r;
  // The same device as this test binary's own context, so the same subgroup size.
  EXPECT_EQ(std::stoul(m[1].str()), facsimile::testing::gpuContext().info().subgroupSize);
  EXPECT_GT(std::stoul(m[1].str()), 0u);
  EXPECT_TRUE(scratch.files().empty());
}

TEST(CliInfo, DeviceIndexOutOfRangeIsRefused) {
  Scratch scratch;
  expectRefusal(scratch, {"--device", "99", "info"}, kBadInput, {"99", "llvmpipe"});
}

TEST(CliInfo, UnknownDeviceNameIsRefused) {
  Scratch scratch;
  expectRefusal(scratch, {"--device", "no-such-gpu", "info"}, kBadInput, {"no-such-gpu", "llvmpipe"});
}

// --- bad input to flow -------------------------------------------------------------

// flow with both outputs asked for, so a refusal must leave neither.
std::vector<std::string> flowArgs(const std::string& first, const std::string& second,
                                  std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"flow", first, second, "-o", "out.flo", "--png", "vis.png"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(CliBadInput, MissingFile) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("missing.png", "b.png"), kBadInput, {"missing.png"});
  expectRefusal(scratch, flowArgs("a.png", "missing.png"), kBadInput, {"missing.png"});
}

TEST(CliBadInput, DirectoryAsInput) {
  Scratch scratch;
  writeShiftedPair(scratch);
  fs::create_directory(scratch.path("frames"));
  expectRefusal(scratch, flowArgs("frames", "b.png"), kBadInput, {"frames", "directory"});
}

TEST(CliBadInput, TextFileNamedPng) {
  Scratch scratch;
  writeShiftedPair(scratch);
  writeBytes(scratch.path("x.png"), "this is not a picture\n");
  expectRefusal(scratch, flowArgs("a.png", "x.png"), kBadInput, {"x.png"});
}

// A PNG cut short or damaged is refused in one line: libpng printed "libpng error:
// Read Error" beside ours (io/png_chunks.h).
TEST(CliBadInput, PngCutShortDamagedOrEmpty) {
  Scratch scratch;
  writeShiftedPair(scratch);
  const std::string whole = readAll(scratch.path("b.png"));
  writeBytes(scratch.path("cut.png"), whole.substr(0, whole.size() / 2));
  std::string damaged = whole;
  damaged[damaged.size() / 2] ^= 0x5a;  // inside the image data
  writeBytes(scratch.path("damaged.png"), damaged);
  writeBytes(scratch.path("empty.png"), "");
  expectRefusal(scratch, flowArgs("a.png", "cut.png"), kBadInput, {"'cut.png'", "the PNG is cut short"});
  expectRefusal(scratch, flowArgs("a.png", "damaged.png"), kBadInput, {"'damaged.png'", "damaged", "fails its CRC"});
  expectRefusal(scratch, flowArgs("empty.png", "b.png"), kBadInput, {"'empty.png'", "is empty"});
}

TEST(CliBadInput, ImagesOfDifferentSizes) {
  Scratch scratch;
  writeShiftedPair(scratch);
  const std::string real = opencvData("rubberwhale1.png", "image");
  expectRefusal(scratch, flowArgs(real, "a.png"), kBadInput, {"rubberwhale1.png", "a.png", "differ in size"});
}

TEST(CliBadInput, ImageTooSmall) {
  Scratch scratch;
  const cv::Mat tiny = texture(8, 8, 3);
  writePng(scratch.path("tiny1.png"), tiny);
  writePng(scratch.path("tiny2.png"), shifted(tiny, 1, 0));
  expectRefusal(scratch, flowArgs("tiny1.png", "tiny2.png", {"--backend", "cpu", "--preset", "paper"}), kBadInput,
                {"tiny1.png", "too small"});
  expectRefusal(scratch, flowArgs("tiny1.png", "tiny2.png"), kBadInput, {"tiny1.png", "too small"});
}

TEST(CliBadInput, UnknownPreset) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("a.png", "b.png", {"--preset", "nope"}), kBadInput, {"'nope'", "paper"});
}

TEST(CliBadInput, SetUnknownParameter) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("a.png", "b.png", {"--set", "bogus=1"}), kBadInput, {"'bogus'"});
}

TEST(CliBadInput, SetValueOutOfRange) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("a.png", "b.png", {"--set", "n=99"}), kBadInput, {"parameter n", "out of range"});
}

TEST(CliBadInput, SetValueNotANumber) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("a.png", "b.png", {"--set", "k=abc"}), kBadInput, {"k=abc"});
}

// Every command's --help in the user's words: the options' own types and choices, not
// CLI11's (ENUM, a validator's maps, a negated flag's {false}).
TEST(CliHelp, EveryCommandsHelpIsClean) {
  Scratch scratch;
  for (const std::vector<std::string>& command :
       std::vector<std::vector<std::string>>{{},
                                             {"info"},
                                             {"flow"},
                                             {"flowcmp"},
                                             {"bench"},
                                             {"bench", "flow"},
                                             {"bench", "regions"},
                                             {"bench", "face"},
                                             {"bench", "track"},
                                             {"track"},
                                             {"show"},
                                             {"fit"},
                                             {"face"},
                                             {"face", "generate"},
                                             {"face", "aus"},
                                             {"face", "figures"},
                                             {"render"},
                                             {"synth"},
                                             {"demo"},
                                             {"view"}}) {
    std::vector<std::string> args = command;
    args.push_back("--help");
    const Result r = scratch.run(args);
    SCOPED_TRACE(r.command);
    ASSERT_TRUE(succeeded(r)) << r;
    EXPECT_NE(r.out.find("Usage:"), std::string::npos) << r.out;
    for (const char* internal : {"ENUM", "{false}", "{true}", " AND ", "->", " OR "})
      EXPECT_EQ(r.out.find(internal), std::string::npos) << internal << " in:\n" << r.out;
  }
}

// `face generate` and `face figures` make their folder, as `track`, `synth` and `demo`
// do theirs.
TEST(CliFace, OutputFoldersAreMadeIfMissing) {
  Scratch scratch;
  ASSERT_TRUE(succeeded(scratch.run({"face", "generate", "-o", "made/face"}))) << "face generate";
  EXPECT_TRUE(fs::exists(scratch.path("made/face/generic_face.obj")));
  EXPECT_TRUE(fs::exists(scratch.path("made/face/generic_face.json")));
  EXPECT_FALSE(fs::exists(scratch.path("made/face/.facsimile.lock")));
  ASSERT_TRUE(succeeded(scratch.run({"face", "figures", "-o", "made/figures"}))) << "face figures";
  EXPECT_TRUE(fs::exists(scratch.path("made/figures/expressions.png")));
}

TEST(CliHelp, VersionPrintsTheProjectsVersion) {
  Scratch scratch;
  const Result r = scratch.run({"--version"});
  ASSERT_TRUE(succeeded(r)) << r;
  EXPECT_TRUE(std::regex_match(r.out, std::regex("facsimile [0-9]+\\.[0-9]+\\.[0-9]+\n"))) << r.out;
}

// CLI11 names what is missing before what it did not expect ("A subcommand is
// required" for `facsimile nonsense`): the unknown word is named first.
TEST(CliBadInput, UnknownCommandsAndOptionsAreNamed) {
  Scratch scratch;
  expectRefusal(scratch, {"nonsense"}, kBadCommandLine, {"'nonsense' is not a command", "track", "demo"});
  expectRefusal(scratch, {"bench", "nonsense"}, kBadCommandLine, {"'nonsense' is not a command of 'bench'", "regions"});
  expectRefusal(scratch, {"--bogus"}, kBadCommandLine, {"'--bogus' is not an option"});
  expectRefusal(scratch, {"flow", "--bogus"}, kBadCommandLine, {"'--bogus' is not an option of 'flow'"});
  expectRefusal(scratch, {"bench", "flow", "--bogus"}, kBadCommandLine, {"'--bogus' is not an option of 'bench flow'"});
  expectRefusal(scratch, {}, kBadCommandLine, {"a command is needed", "track"});
  expectRefusal(scratch, {"face"}, kBadCommandLine, {"'face' needs a command", "generate"});
  // What is missing is still named where nothing unexpected was given.
  expectRefusal(scratch, {"flow", "a.png", "b.png"}, kBadCommandLine, {"--output is required"});
}

TEST(CliBadInput, UnknownBackendIsACommandLineError) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("a.png", "b.png", {"--backend", "tpu"}), kBadCommandLine, {"--backend", "tpu"});
}

TEST(CliBadInput, OutputFolderMissing) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, {"flow", "a.png", "b.png", "-o", "nodir/out.flo", "--png", "vis.png"}, kBadInput,
                {"nodir/out.flo", "nodir"});
  expectRefusal(scratch, {"flow", "a.png", "b.png", "-o", "out.flo", "--png", "nodir/vis.png"}, kBadInput,
                {"nodir/vis.png", "nodir"});
}

// Regression: the .flo was written before the PNG was encoded, so a --png whose
// extension OpenCV cannot encode left out.flo behind (and OpenCV's multi-line
// message made a two-line error).
TEST(CliBadInput, UnencodablePngExtensionLeavesNoFlo) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(
      scratch, {"flow", "a.png", "b.png", "-o", "out.flo", "--png", "vis.xyz", "--backend", "cpu", "--preset", "paper"},
      kBadInput, {"vis.xyz"});
}

// Regression: the .flo was written before the PNG, and a failed PNG rename was reported
// as "(Success)": a --png naming an existing folder left out.flo behind, with no reason.
TEST(CliBadInput, PngPathIsAFolderLeavesNoFlo) {
  Scratch scratch;
  writeShiftedPair(scratch);
  fs::create_directories(scratch.path("vis.png") / "child");
  expectRefusal(
      scratch, {"flow", "a.png", "b.png", "-o", "out.flo", "--png", "vis.png", "--backend", "cpu", "--preset", "paper"},
      kBadInput, {"'vis.png'", "could not be written (it is a folder)"});
}

// The other order: the .flo failing after the PNG was written takes the PNG away again.
TEST(CliBadInput, FloPathIsAFolderLeavesNoPng) {
  Scratch scratch;
  writeShiftedPair(scratch);
  fs::create_directories(scratch.path("out.flo") / "child");
  expectRefusal(
      scratch, {"flow", "a.png", "b.png", "-o", "out.flo", "--png", "vis.png", "--backend", "cpu", "--preset", "paper"},
      kBadInput, {"'out.flo'", "could not be written (it is a folder)"});
}

// One file cannot be both outputs; refused before any work.
// An output that is an input is refused before the flow, and the input is left as it
// was (issue 21: `flow A A -o A` wrote the .flo over its own frame).
TEST(CliBadInput, AnOutputThatIsAnInput) {
  Scratch scratch;
  writeShiftedPair(scratch);
  const std::string before = readAll(scratch.path("a.png"));
  expectRefusal(scratch, {"flow", "a.png", "a.png", "-o", "a.png", "--backend", "cpu"}, kBadInput,
                {"'a.png' (--output)", "input"});
  expectRefusal(scratch, {"flow", "a.png", "b.png", "-o", "out.flo", "--png", "./b.png", "--backend", "cpu"},
                kBadInput, {"(--png)", "input"});
  EXPECT_EQ(readAll(scratch.path("a.png")), before);
}

TEST(CliBadInput, SameFileForFloAndPng) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, {"flow", "a.png", "b.png", "-o", "both.png", "--png", "./both.png", "--backend", "cpu"},
                kBadInput, {"both.png", "--png"});
}

// Regression: a NaN pixel in a float image was handed to the flow, and the CPU backend
// crashed on it (SIGSEGV). Float TIFF and PFM can hold NaN and infinities.
TEST(CliBadInput, NonFinitePixelsAreRefusedOnBothBackends) {
  Scratch scratch;
  writeShiftedPair(scratch);
  cv::Mat image = texture(kWidth, kHeight, 11) / 255.0;  // floats in 0..1
  image.at<float>(40, 50) = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(cv::imwrite(scratch.path("nan.tiff").string(), image));
  image.at<float>(40, 50) = std::numeric_limits<float>::infinity();
  ASSERT_TRUE(cv::imwrite(scratch.path("inf.pfm").string(), image));
  for (const std::string backend : {"cpu", "gpu"}) {
    SCOPED_TRACE("--backend " + backend);
    expectRefusal(scratch, flowArgs("nan.tiff", "b.png", {"--backend", backend}), kBadInput,
                  {"'nan.tiff'", "NaN or infinite"});
    expectRefusal(scratch, flowArgs("a.png", "inf.pfm", {"--backend", backend}), kBadInput,
                  {"'inf.pfm'", "NaN or infinite"});
  }
}

// --- bad input to flowcmp -----------------------------------------------------------

// flowcmp on the small pair with the fast preset, so a missed check would cost little.
std::vector<std::string> compareArgs(const std::string& truth) {
  return {"flowcmp", "a.png", "b.png", "--gt", truth, "--preset", "paper", "--json"};
}

TEST(CliBadTruth, WrongMagic) {
  Scratch scratch;
  writeShiftedPair(scratch);
  writeBytes(scratch.path("t.flo"), "PIEX" + le32(kWidth) + le32(kHeight) + std::string(kWidth * kHeight * 8, '\0'));
  expectRefusal(scratch, compareArgs("t.flo"), kBadInput, {"t.flo", "magic"});
}

TEST(CliBadTruth, TruncatedData) {
  Scratch scratch;
  writeShiftedPair(scratch);
  writeBytes(scratch.path("t.flo"), floHeader(kWidth, kHeight) + std::string(100, '\0'));
  expectRefusal(scratch, compareArgs("t.flo"), kBadInput, {"t.flo", "truncated"});
}

TEST(CliBadTruth, AbsurdDimensionsDoNotAllocate) {
  Scratch scratch;
  writeShiftedPair(scratch);
  // 512 MiB of address space is plenty for the CLI up to the .flo check (it loads no
  // Vulkan driver before it), and too little for the field a header claims.
  RunOptions limited;
  limited.addressSpaceBytes = rlim_t{512} << 20;
  writeBytes(scratch.path("huge.flo"), floHeader(1u << 30, 1u << 30));
  expectRefusal(scratch, compareArgs("huge.flo"), kBadInput, {"huge.flo"}, limited);
  // 32768×8192 is within the format's limits (a 2 GiB field): the 12-byte file must
  // be found truncated before anything is allocated for it.
  writeBytes(scratch.path("big.flo"), floHeader(32768, 8192));
  expectRefusal(scratch, compareArgs("big.flo"), kBadInput, {"big.flo", "truncated"}, limited);
  writeBytes(scratch.path("negative.flo"), floHeader(0xffffffffu, 16));
  expectRefusal(scratch, compareArgs("negative.flo"), kBadInput, {"negative.flo"}, limited);
}

TEST(CliBadTruth, WrongSizeForTheImages) {
  Scratch scratch;
  writeShiftedPair(scratch);
  writeTruth(scratch.path("t.flo"), 40, 30, 1.0f, 0.0f);
  expectRefusal(scratch, compareArgs("t.flo"), kBadInput, {"t.flo", "40x30"});
}

TEST(CliBadTruth, OnlyOneImage) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, {"flowcmp", "a.png", "--preset", "paper"}, kBadCommandLine, {"requires B"});
}

// --- bad input to bench ---------------------------------------------------------------

TEST(CliBench, BadSizeOrRepeat) {
  Scratch scratch;
  expectRefusal(scratch, {"bench", "flow", "--size", "0x5", "--no-cpu"}, kBadInput, {"--size", "0x5"});
  expectRefusal(scratch, {"bench", "flow", "--size", "abc", "--no-cpu"}, kBadInput, {"--size", "abc"});
  expectRefusal(scratch, {"bench", "flow", "--size", "64x64", "--repeat", "0", "--no-cpu"}, kBadInput, {"--repeat"});
  expectRefusal(scratch, {"bench", "track", "--repeat", "0"}, kBadInput, {"--repeat 0"});
  expectRefusal(scratch, {"bench", "track", "--frames", "1"}, kBadInput, {"--frames 1"});
  expectRefusal(scratch, {"bench", "track", "--sizes", "440x330,abc"}, kBadInput, {"--sizes", "abc"});
}

// demo's face sizes are named; another name is refused before anything is rendered.
TEST(CliDemo, UnknownFaceSizeRefused) {
  Scratch scratch;
  expectRefusal(scratch, {"demo", "-o", "out", "--sizes", "default,tiny"}, kBadInput, {"--sizes", "tiny"});
  EXPECT_TRUE(scratch.files().empty()) << "a refused demo writes nothing";
}

// A short bench track at two sizes: the stage table side by side, the ratio to the
// first size, and every run's fps.
TEST(CliBench, TrackReportsTheMedianRunAndItsStagesPerSize) {
  Scratch scratch;
  const Result r = scratch.run({"bench", "track", "--frames", "4", "--repeat", "3", "--sizes", "440x330,640x480"});
  ASSERT_TRUE(succeeded(r)) << r;
  for (const char* text : {"bench track: surprise, 4 frames", "440x330", "640x480", "decode", "flow", "render",
                           "encode", "vs first", "peak MiB", "440x330: every run's fps:", "640x480: every run's fps:",
                           "640x480 at "})
    EXPECT_NE(r.out.find(text), std::string::npos) << "no '" << text << "'\n" << r;
  EXPECT_TRUE(scratch.files().empty()) << "bench track works in a temporary folder";
}

// Regression: bench checked the frame size per preset, after timing OpenCV and
// printing the header (and the paper rows): 16×16 printed half a table and then an
// error, 8×8 let OpenCV's DIS throw its own two-line message naming no input.
TEST(CliBench, FramesTooSmallAreRefusedBeforeAnythingRuns) {
  Scratch scratch;
  expectRefusal(scratch, {"bench", "flow", "--size", "16x16", "--repeat", "1", "--no-cpu"}, kBadInput,
                {"16x16", "too small"});
  expectRefusal(scratch, {"bench", "flow", "--size", "8x8", "--repeat", "1", "--no-cpu"}, kBadInput,
                {"8x8", "too small"});
}

TEST(CliBench, SmallRunPrintsBothPresets) {
  Scratch scratch;
  const Result r = scratch.run({"bench", "flow", "--size", "96x96", "--repeat", "1", "--no-cpu"});
  ASSERT_TRUE(succeeded(r));
  for (const char* text : {"bench flow: 96x96", "paper      gpu", "facsimile  gpu", "DIS-med", "Farneb.",
                           "step flow chained"})
    EXPECT_NE(r.out.find(text), std::string::npos) << "no '" << text << "'\n" << r;
  for (const char* row : {"paper      cpu", "facsimile  cpu"})
    EXPECT_EQ(r.out.find(row), std::string::npos) << "--no-cpu still ran the CPU\n" << r;
  EXPECT_TRUE(scratch.files().empty());
}

// --- no Vulkan at all -------------------------------------------------------------------

TEST(CliNoVulkan, InfoSaysHowToInstallLavapipe) {
  Scratch scratch;
  expectRefusal(scratch, {"info"}, kBadInput, {"Vulkan", "mesa-vulkan-drivers"}, {withoutVulkan()});
}

TEST(CliNoVulkan, GpuFlowSaysHowToInstallLavapipe) {
  Scratch scratch;
  writeShiftedPair(scratch);
  expectRefusal(scratch, flowArgs("a.png", "b.png", {"--backend", "gpu", "--preset", "paper"}), kBadInput,
                {"Vulkan", "mesa-vulkan-drivers"}, {withoutVulkan()});
}

TEST(CliNoVulkan, CpuFlowStillWorks) {
  Scratch scratch;
  writeShiftedPair(scratch);
  const Result r =
      scratch.run(flowArgs("a.png", "b.png", {"--backend", "cpu", "--preset", "paper"}), {withoutVulkan()});
  ASSERT_TRUE(succeeded(r));
  EXPECT_EQ(scratch.files(), (std::set<std::string>{"a.png", "b.png", "out.flo", "vis.png"}));
  const cv::Mat flow = readFlow(scratch.path("out.flo"));
  ASSERT_FALSE(flow.empty());
  EXPECT_EQ(flow.size(), cv::Size(kWidth, kHeight));
}

}  // namespace
}  // namespace facsimile::cli
