// .flo reading and writing: bit-exact round trips, interchange with OpenCV in both
// directions, and an InputError naming the file for every kind of bad file. Also the
// rest of the file I/O under it: the atomic writer .flo and PNG outputs share, and
// image loading's refusals.
#include "flow/flow_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/video.hpp>
#include <random>
#include <span>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace facsimile::flow {
namespace {

namespace fs = std::filesystem;

constexpr float kInf = std::numeric_limits<float>::infinity();

// Any float bit pattern but NaN (whose payloads the format need not keep), so the
// round trip sees denormals, -0, huge and tiny values and the infinities.
ImageF randomField(int width, int height, std::uint32_t seed) {
  std::mt19937 rng(seed);
  ImageF flow(width, height, 2);
  for (float& value : flow.data) {
    do value = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    while (std::isnan(value));
  }
  return flow;
}

// Index of the first element whose bits differ, or -1.
long firstBitDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) return static_cast<long>(i);
  return -1;
}

std::string le32(std::uint32_t word) {
  std::string bytes(4, '\0');
  for (int i = 0; i < 4; ++i) bytes[i] = static_cast<char>((word >> (8 * i)) & 0xffu);
  return bytes;
}

std::string header(std::int32_t width, std::int32_t height) {
  return "PIEH" + le32(static_cast<std::uint32_t>(width)) + le32(static_cast<std::uint32_t>(height));
}

class FlowIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Per process and per test, so parallel runs from other build trees never meet.
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("facsimile_flow_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string writeBytes(const std::string& name, const std::string& bytes) const {
    std::ofstream out(path(name), std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path(name);
  }

  std::string readAll(const std::string& file) const {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  // Names of everything in the test directory, to catch left-over temporary files.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

// The error must be an InputError that names the file and says what was wrong.
void expectInputError(const std::function<void()>& action, const std::string& file, const std::string& problem) {
  try {
    action();
    ADD_FAILURE() << "no error for '" << file << "' (expected: " << problem << ")";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'" + file + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  }
}

TEST_F(FlowIoTest, RoundTripIsBitExactForAllSizes) {
  const int sizes[][2] = {{1, 1}, {2, 3}, {7, 5}, {33, 17}, {64, 1}, {1, 63}, {160, 120}};
  std::uint32_t seed = 1;
  for (const auto& size : sizes) {
    const ImageF flow = randomField(size[0], size[1], seed++);
    writeFlo(path("f.flo"), flow);
    const ImageF back = readFlo(path("f.flo"));
    ASSERT_TRUE(back.sameShape(flow)) << size[0] << "x" << size[1];
    EXPECT_EQ(firstBitDifference(back.data, flow.data), -1) << size[0] << "x" << size[1];
  }
}

TEST_F(FlowIoTest, RoundTripKeepsInfinitiesAndSignedZeros) {
  ImageF flow(3, 2, 2);
  flow.data = {kInf, -kInf, -0.0f, 0.0f, std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::max(),
               1.5f, -kInf, kInf,  kInf, std::numeric_limits<float>::min(),        -1e-30f};
  writeFlo(path("inf.flo"), flow);
  EXPECT_EQ(firstBitDifference(readFlo(path("inf.flo")).data, flow.data), -1);
}

// The exact bytes, so a reader and writer that agreed on a wrong layout would fail.
TEST_F(FlowIoTest, WritesMiddleburyLayout) {
  ImageF flow(2, 1, 2);
  flow.data = {1.0f, -2.0f, 0.5f, kInf};
  writeFlo(path("layout.flo"), flow);
  std::ifstream in(path("layout.flo"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string expected = header(2, 1);
  for (float value : flow.data) expected += le32(std::bit_cast<std::uint32_t>(value));
  EXPECT_EQ(bytes, expected);
  // The magic is the float 202021.25 by definition of the format.
  EXPECT_EQ(le32(std::bit_cast<std::uint32_t>(202021.25f)), "PIEH");
}

TEST_F(FlowIoTest, ReadsFilesWrittenByOpenCv) {
  const ImageF field = randomField(13, 7, 42);
  cv::Mat mat(7, 13, CV_32FC2);
  std::memcpy(mat.data, field.data.data(), field.bytes());
  ASSERT_TRUE(cv::writeOpticalFlow(path("cv.flo"), mat));
  const ImageF flow = readFlo(path("cv.flo"));
  ASSERT_EQ(flow.width, 13);
  ASSERT_EQ(flow.height, 7);
  ASSERT_EQ(flow.channels, 2);
  EXPECT_EQ(firstBitDifference(flow.data, field.data), -1);
}

TEST_F(FlowIoTest, OpenCvReadsOurFiles) {
  const ImageF flow = randomField(9, 11, 7);
  writeFlo(path("ours.flo"), flow);
  const cv::Mat mat = cv::readOpticalFlow(path("ours.flo"));
  ASSERT_EQ(mat.type(), CV_32FC2);
  ASSERT_EQ(mat.cols, 9);
  ASSERT_EQ(mat.rows, 11);
  ASSERT_TRUE(mat.isContinuous());
  const auto* first = reinterpret_cast<const float*>(mat.data);
  const std::vector<float> values(first, first + 9 * 11 * 2);
  EXPECT_EQ(firstBitDifference(values, flow.data), -1);
}

TEST_F(FlowIoTest, RejectsMissingFileAndDirectory) {
  const std::string missing = path("missing.flo");
  expectInputError([&] { readFlo(missing); }, missing, "no such file");
  expectInputError([&] { readFlo(dir_.string()); }, dir_.string(), "directory");
}

TEST_F(FlowIoTest, RejectsBadMagic) {
  const std::string file = writeBytes("magic.flo", "PIEX" + le32(1) + le32(1) + std::string(8, '\0'));
  expectInputError([&] { readFlo(file); }, file, "not a .flo file (bad magic)");
  const std::string png = writeBytes("image.flo", "\x89PNG\r\n\x1a\n and then some more bytes");
  expectInputError([&] { readFlo(png); }, png, "bad magic");
}

TEST_F(FlowIoTest, RejectsTruncatedHeader) {
  for (const std::string& bytes : {std::string(), std::string("PI"), header(4, 3).substr(0, 8)}) {
    const std::string file = writeBytes("short.flo", bytes);
    expectInputError([&] { readFlo(file); }, file, "truncated");
  }
}

TEST_F(FlowIoTest, RejectsNonPositiveSizes) {
  const std::pair<int, int> sizes[] = {{0, 3}, {3, 0}, {-1, 3}, {3, -5}};
  for (const auto& [w, h] : sizes) {
    const std::string file = writeBytes("size.flo", header(w, h));
    expectInputError([&] { readFlo(file); }, file, "invalid .flo size");
  }
}

// A header-only file with an absurd size must be refused for its size, before the
// size-vs-file check and before anything is allocated.
TEST_F(FlowIoTest, RejectsAbsurdSizes) {
  const std::pair<int, int> sizes[] = {{32769, 1}, {1, 40000}, {20000, 20000}, {0x7fffffff, 0x7fffffff}};
  for (const auto& [w, h] : sizes) {
    const std::string file = writeBytes("huge.flo", header(w, h));
    expectInputError([&] { readFlo(file); }, file, "implausible .flo size");
  }
  // 32768 x 8192 is exactly 2^28 pixels: allowed by size, so refused only as truncated.
  const std::string edge = writeBytes("edge.flo", header(32768, 8192));
  expectInputError([&] { readFlo(edge); }, edge, "truncated");
}

TEST_F(FlowIoTest, RejectsTruncatedData) {
  const std::string file = writeBytes("cut.flo", header(4, 3) + std::string(4 * 3 * 8 - 1, '\0'));
  expectInputError([&] { readFlo(file); }, file, "truncated");
}

TEST_F(FlowIoTest, RejectsTrailingGarbage) {
  const std::string file = writeBytes("long.flo", header(4, 3) + std::string(4 * 3 * 8 + 1, '\0'));
  expectInputError([&] { readFlo(file); }, file, "trailing");
  // One byte fewer is a valid all-zero field.
  const ImageF flow = readFlo(writeBytes("ok.flo", header(4, 3) + std::string(4 * 3 * 8, '\0')));
  EXPECT_EQ(flow.width, 4);
  EXPECT_EQ(flow.height, 3);
}

TEST_F(FlowIoTest, WriteRejectsWrongChannelsAndKeepsExistingFile) {
  const ImageF good = randomField(5, 4, 3);
  writeFlo(path("keep.flo"), good);
  const std::string file = path("keep.flo");
  expectInputError([&] { writeFlo(file, ImageF(5, 4, 3)); }, file, "2-channel");
  expectInputError([&] { writeFlo(file, ImageF()); }, file, "2-channel");
  expectInputError([&] { writeFlo(file, ImageF(0, 4, 2)); }, file, "empty");
  EXPECT_EQ(firstBitDifference(readFlo(file).data, good.data), -1);
}

std::string reasonFor(int error) { return std::generic_category().message(error); }

TEST_F(FlowIoTest, WriteFailuresNameThePathAndLeaveNothingBehind) {
  const std::string noDir = path("no/such/dir/f.flo");
  expectInputError([&] { writeFlo(noDir, ImageF(2, 2, 2)); }, noDir, "could not be written (" + reasonFor(ENOENT));
  // A directory under the final name: the temporary is written, the rename fails,
  // and the temporary must be cleaned up.
  fs::create_directories(dir_ / "taken.flo" / "child");
  const std::string taken = path("taken.flo");
  expectInputError([&] { writeFlo(taken, ImageF(2, 2, 2)); }, taken, "could not be written (" + reasonFor(EISDIR));
  EXPECT_EQ(entries(), std::vector<std::string>{"taken.flo"});
}

TEST_F(FlowIoTest, OverwritesWithoutLeftovers) {
  writeFlo(path("f.flo"), randomField(8, 8, 10));
  const ImageF second = randomField(3, 5, 11);
  writeFlo(path("f.flo"), second);
  EXPECT_EQ(firstBitDifference(readFlo(path("f.flo")).data, second.data), -1);
  EXPECT_EQ(entries(), std::vector<std::string>{"f.flo"});
}

// Regression: every write used the one temporary name ".tmp-<name>", so a user's file
// of that name was truncated and renamed over the output.
TEST_F(FlowIoTest, WriteLeavesFilesWithTemporaryLikeNamesAlone) {
  writeBytes(".tmp-f.flo", "mine");
  writeFlo(path("f.flo"), randomField(3, 3, 5));
  EXPECT_EQ(entries(), (std::vector<std::string>{".tmp-f.flo", "f.flo"}));
  EXPECT_EQ(readAll(path(".tmp-f.flo")), "mine");
}

// Regression: with one shared temporary name, writes of the same file from two threads
// renamed each other's half-written temporary into place, or failed on a temporary
// the other had already renamed; a reader then saw a truncated field.
TEST_F(FlowIoTest, ConcurrentWritesOfOneFileNeverMix) {
  constexpr int kWriters = 6, kWrites = 20;
  std::vector<ImageF> fields;
  for (int i = 0; i < kWriters; ++i) fields.push_back(randomField(64, 48, 100 + i));
  const std::string file = path("f.flo");
  writeFlo(file, fields[0]);
  auto isOneOfTheFields = [&](const ImageF& flow) {
    return std::any_of(fields.begin(), fields.end(),
                       [&](const ImageF& field) { return firstBitDifference(flow.data, field.data) == -1; });
  };

  std::vector<std::string> failures(kWriters + 1);
  std::atomic<int> writing{kWriters};
  std::vector<std::thread> threads;
  for (int t = 0; t < kWriters; ++t) {
    threads.emplace_back([&, t] {
      for (int w = 0; w < kWrites && failures[t].empty(); ++w) {
        try {
          writeFlo(file, fields[t]);
        } catch (const std::exception& e) {
          failures[t] = e.what();
        }
      }
      --writing;
    });
  }
  threads.emplace_back([&] {
    while (writing > 0 && failures[kWriters].empty()) {
      try {
        if (!isOneOfTheFields(readFlo(file))) failures[kWriters] = "read a field no writer wrote";
      } catch (const std::exception& e) {
        failures[kWriters] = std::string("reading: ") + e.what();
      }
    }
  });
  for (auto& thread : threads) thread.join();
  for (const std::string& failure : failures) EXPECT_EQ(failure, "");
  EXPECT_TRUE(isOneOfTheFields(readFlo(file)));
  EXPECT_EQ(entries(), std::vector<std::string>{"f.flo"});
}

// --- the atomic writer under writeFlo and io::saveImage ----------------------------

TEST_F(FlowIoTest, AtomicWriteCreatesAndReplaces) {
  const std::string file = path("out.bin");
  const std::string small = "first contents", large(300000, 'x');
  io::writeFileAtomically(file, small);
  EXPECT_EQ(readAll(file), small);
  io::writeFileAtomically(file, large);
  EXPECT_EQ(readAll(file), large);
  io::writeFileAtomically(file, {});
  EXPECT_TRUE(fs::exists(file));
  EXPECT_EQ(readAll(file), "");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.bin"});
}

TEST_F(FlowIoTest, AtomicWriteFailuresGiveTheSystemsReason) {
  const std::string noDir = path("no/such/out.bin");
  expectInputError([&] { io::writeFileAtomically(noDir, std::string("x")); }, noDir,
                   "could not be written (" + reasonFor(ENOENT) + ")");
  fs::create_directories(dir_ / "taken" / "child");
  const std::string taken = path("taken");
  expectInputError([&] { io::writeFileAtomically(taken, std::string("x")); }, taken,
                   "could not be written (" + reasonFor(EISDIR) + ")");
  // A name that ends in a separator names a folder, not a file.
  const std::string folder = (dir_ / "").string();
  expectInputError([&] { io::writeFileAtomically(folder, std::string("x")); }, folder,
                   "could not be written (not a file name)");
  EXPECT_EQ(entries(), std::vector<std::string>{"taken"});
}

// Lowers RLIMIT_FSIZE for one scope, with SIGXFSZ ignored, so that growing a file past
// `bytes` fails with EFBIG (as a full disk fails with ENOSPC) instead of killing us.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    active_ = ::getrlimit(RLIMIT_FSIZE, &saved_) == 0;
    rlimit lowered = saved_;
    lowered.rlim_cur = std::min(saved_.rlim_cur, bytes);
    active_ = active_ && ::setrlimit(RLIMIT_FSIZE, &lowered) == 0;
  }
  ~FileSizeLimit() {
    if (active_) ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previousHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  [[nodiscard]] bool active() const { return active_; }

 private:
  rlimit saved_{};
  bool active_ = false;
  void (*previousHandler_)(int) = SIG_DFL;
};

TEST_F(FlowIoTest, AtomicWriteFailingMidwayKeepsTheOldFileAndNoTemporary) {
  const std::string file = path("keep.bin");
  io::writeFileAtomically(file, std::string("old"));
  std::string message;
  {
    const FileSizeLimit limit(1024);
    ASSERT_TRUE(limit.active()) << "cannot lower RLIMIT_FSIZE";
    try {
      io::writeFileAtomically(file, std::string(4096, 'n'));
    } catch (const InputError& e) {
      message = e.what();
    }
  }
  EXPECT_EQ(message, "'" + file + "': could not be written (" + reasonFor(EFBIG) + ")");
  EXPECT_EQ(readAll(file), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"keep.bin"});
}

// Regression: saveImage reused its error_code for removing the temporary, so a failed
// rename was reported as "could not be written (Success)".
TEST_F(FlowIoTest, SaveImageOntoAFolderGivesTheRealReason) {
  fs::create_directories(dir_ / "taken.png" / "child");
  const std::string taken = path("taken.png");
  expectInputError([&] { io::saveImage(taken, ImageF(4, 4, 3, 128.0f)); }, taken,
                   "could not be written (" + reasonFor(EISDIR) + ")");
  EXPECT_EQ(entries(), std::vector<std::string>{"taken.png"});
}

TEST_F(FlowIoTest, SaveImageWritesWhatOpenCvReads) {
  ImageF image(5, 3, 3, 0.0f);
  for (size_t i = 0; i < image.data.size(); ++i) image.data[i] = static_cast<float>(17 * i % 256);
  io::saveImage(path("out.png"), image);
  const cv::Mat back = cv::imread(path("out.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC3);
  ASSERT_EQ(back.cols, 5);
  ASSERT_EQ(back.rows, 3);
  for (size_t i = 0; i < image.data.size(); ++i) EXPECT_EQ(back.data[i], image.data[i]) << i;
  EXPECT_EQ(entries(), std::vector<std::string>{"out.png"});
}

// --- io::loadGray's refusals --------------------------------------------------------

// Regression: a NaN pixel in a float image was loaded as it was, and crashed the CPU
// flow backend (a NaN index).
TEST_F(FlowIoTest, LoadGrayRejectsNonFinitePixels) {
  cv::Mat image(6, 8, CV_32F, cv::Scalar(0.5));
  ASSERT_TRUE(cv::imwrite(path("fine.tiff"), image));
  const ImageF fine = io::loadGray(path("fine.tiff"));
  EXPECT_EQ(fine.at(7, 5), 127.5f);  // floats of at most 1 are read as 0..1

  const float kNan = std::numeric_limits<float>::quiet_NaN();
  const std::pair<const char*, float> cases[] = {
      {"nan.tiff", kNan}, {"nan.pfm", kNan}, {"inf.pfm", kInf}, {"minus-inf.tiff", -kInf}};
  for (const auto& [name, value] : cases) {
    image.at<float>(2, 5) = value;
    const std::string file = path(name);  // a structured binding clang 14 cannot capture
    ASSERT_TRUE(cv::imwrite(file, image)) << name;
    expectInputError([&] { io::loadGray(file); }, file, "has NaN or infinite pixels");
  }
}

// A finite double that no float can hold would become an infinity on loading.
TEST_F(FlowIoTest, LoadGrayRejectsValuesBeyondFloat) {
  cv::Mat image(6, 8, CV_64F, cv::Scalar(0.5));
  image.at<double>(1, 1) = 1e300;
  ASSERT_TRUE(cv::imwrite(path("huge.tiff"), image));
  expectInputError([&] { io::loadGray(path("huge.tiff")); }, path("huge.tiff"), "beyond the range of 32-bit floats");
}

}  // namespace
}  // namespace facsimile::flow
