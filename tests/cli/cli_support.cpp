#include "cli/cli_support.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

extern char** environ;

// Whether this is the sanitized build (scripts/sanitize.sh): clang says so through
// __has_feature, GCC through __SANITIZE_ADDRESS__.
#if defined(__SANITIZE_ADDRESS__)
#define FACSIMILE_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FACSIMILE_ADDRESS_SANITIZER 1
#endif
#endif
#ifndef FACSIMILE_ADDRESS_SANITIZER
#define FACSIMILE_ADDRESS_SANITIZER 0
#endif

namespace facsimile::testing::cli {
Environment::Environment() {
  for (char** entry = environ; *entry; ++entry) {
    const std::string_view text(*entry);
    const auto eq = text.find('=');
    if (eq != std::string_view::npos) vars_[std::string(text.substr(0, eq))] = std::string(text.substr(eq + 1));
  }
  set("FACSIMILE_VALIDATE", "1");
}

Environment& Environment::set(const std::string& name, const std::string& value) {
  vars_[name] = value;
  return *this;
}

Environment& Environment::unset(const std::string& name) {
  vars_.erase(name);
  return *this;
}

std::vector<std::string> Environment::entries() const {
  std::vector<std::string> out;
  for (const auto& [name, value] : vars_) out.push_back(name + "=" + value);
  return out;
}

std::ostream& operator<<(std::ostream& os, const Result& r) {
  os << "command: " << r.command << "\n";
  if (r.timedOut) os << "timed out, killed\n";
  if (r.exited)
    os << "exit code " << r.exitCode << "\n";
  else
    os << "killed by signal " << r.signal << "\n";
  return os << "stdout:\n" << r.out << "\nstderr:\n" << r.err << "\n";
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

Scratch::Scratch(const std::string& prefix) {
  std::string pattern = (fs::path(::testing::TempDir()) / (prefix + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  root_ = pattern;
  fs::create_directory(root_ / "work");
  fs::create_directory(root_ / "io");
}

Scratch::~Scratch() {
  std::error_code ec;
  fs::remove_all(root_, ec);
}

std::set<std::string> Scratch::files() const {
  std::set<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir()))
    names.insert(fs::relative(entry.path(), dir()).string());
  return names;
}

Result Scratch::run(const std::vector<std::string>& args, const RunOptions& options) const {
  Result r;
  std::vector<std::string> argStrings{FACSIMILE_CLI};
  argStrings.insert(argStrings.end(), args.begin(), args.end());
  for (const auto& a : argStrings) r.command += (r.command.empty() ? "" : " ") + a;
  std::vector<std::string> envStrings = options.env.entries();
  rlim_t limit = options.addressSpaceBytes;
#if FACSIMILE_ADDRESS_SANITIZER
  // AddressSanitizer reserves terabytes of address space for its shadow at start, so a
  // child under RLIMIT_AS could not start at all. The limit becomes ASan's largest
  // allocation instead, beyond which it reports (exit 86), which is what the tests
  // that set one look for: nothing allocated for what a file only claims.
  if (limit != 0) {
    const std::string cap = "max_allocation_size_mb=" + std::to_string(limit >> 20);
    auto asan = std::find_if(envStrings.begin(), envStrings.end(),
                             [](const std::string& e) { return e.rfind("ASAN_OPTIONS=", 0) == 0; });
    if (asan == envStrings.end()) envStrings.push_back("ASAN_OPTIONS=" + cap);
    else *asan += ":" + cap;
    limit = 0;
  }
#endif
  // Everything the child needs is built before fork: after it, only system calls.
  std::vector<char*> argv, envp;
  for (const auto& a : argStrings) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : envStrings) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const std::string cwd = dir().string();
  const fs::path outPath = root_ / "io" / "stdout", errPath = root_ / "io" / "stderr";
  const int inFd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const int outFd = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int errFd = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (inFd < 0 || outFd < 0 || errFd < 0) throw std::runtime_error("cannot open the child's stdio files");

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    if (::dup2(inFd, 0) < 0 || ::dup2(outFd, 1) < 0 || ::dup2(errFd, 2) < 0) ::_exit(126);
    if (limit != 0) {
      const rlimit lim{limit, limit};
      if (::setrlimit(RLIMIT_AS, &lim) != 0) ::_exit(126);
    }
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(inFd);
  ::close(outFd);
  ::close(errFd);

  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + options.timeout;
  bool signalled = false;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (options.signalOnProgress != 0 && !signalled && readAll(errPath).find("track: ") != std::string::npos) {
      ::kill(pid, options.signalOnProgress);
      signalled = true;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      r.timedOut = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.exited = WIFEXITED(status);
  if (r.exited) r.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = readAll(outPath);
  r.err = readAll(errPath);
  return r;
}

::testing::AssertionResult failedWith(const Result& r, int code, const std::vector<std::string>& mentions, bool quiet) {
  if (r.timedOut || !r.exited) return ::testing::AssertionFailure() << "did not exit normally\n" << r;
  if (r.exitCode != code) return ::testing::AssertionFailure() << "expected exit code " << code << "\n" << r;
  if (quiet && !r.out.empty()) return ::testing::AssertionFailure() << "printed on stdout before failing\n" << r;
  const std::string_view prefix = "facsimile: ";
  if (r.err.size() < prefix.size() + 1 || !r.err.starts_with(prefix) || r.err.back() != '\n' ||
      r.err.find('\n') != r.err.size() - 1)
    return ::testing::AssertionFailure() << "stderr is not one line starting 'facsimile: '\n" << r;
  for (const auto& m : mentions)
    if (r.err.find(m) == std::string::npos)
      return ::testing::AssertionFailure() << "the message does not mention '" << m << "'\n" << r;
  return ::testing::AssertionSuccess();
}

void expectRefusal(const Scratch& scratch, const std::vector<std::string>& args, int code,
                   const std::vector<std::string>& mentions, const RunOptions& options) {
  const std::set<std::string> before = scratch.files();
  const Result r = scratch.run(args, options);
  EXPECT_TRUE(failedWith(r, code, mentions, true));
  EXPECT_EQ(scratch.files(), before) << "files were left behind by: " << r.command;
}

::testing::AssertionResult succeeded(const Result& r) {
  if (r.exited && r.exitCode == 0 && r.err.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected exit 0 and an empty stderr\n" << r;
}

cv::Mat texture(int width, int height, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat fine(height, width, CV_32F), coarse(height, width, CV_32F);
  rng.fill(fine, cv::RNG::UNIFORM, 0.0, 1.0);
  rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(fine, fine, cv::Size(), 1.2);
  cv::GaussianBlur(coarse, coarse, cv::Size(), 4.0);
  cv::Mat sum = fine + 2.0 * coarse;
  cv::normalize(sum, sum, 20.0, 235.0, cv::NORM_MINMAX);
  return sum;
}

cv::Mat shifted(const cv::Mat& image, double dx, double dy) {
  const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(image, out, m, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

void writePng(const fs::path& path, const cv::Mat& image) {
  cv::Mat bytes;
  image.convertTo(bytes, CV_8U);
  ASSERT_TRUE(cv::imwrite(path.string(), bytes)) << "cannot write " << path;
}

std::string opencvData(const std::string& name, std::string_view kind) {
  const std::string path = std::string(FACSIMILE_TEST_IMAGES) + "/" + name;
  if (!fs::exists(path))
    ADD_FAILURE() << "test " << kind << " " << path << " is missing: install opencv-doc (scripts/setup.sh)";
  return path;
}

}  // namespace facsimile::testing::cli
