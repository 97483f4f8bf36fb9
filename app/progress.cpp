#include "app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace facsimile::app {

Progress::Progress(std::FILE* out, bool terminal, int total, std::string label)
    : out_(out), terminal_(terminal), total_(total), label_(std::move(label)) {
  // Plain lines count their interval from the start; a bar draws at once.
  if (!terminal_) lastDrawn_ = 0.0;
}

bool Progress::stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string Progress::text(int frames, double seconds, bool bar) const {
  const double fps = seconds > 0.0 ? frames / seconds : 0.0;
  char buffer[160];
  std::string out;
  if (total_ > 0) {
    const double share = std::clamp(static_cast<double>(frames) / total_, 0.0, 1.0);
    if (bar) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(std::lround(share * kWidth));
      out.push_back('[');
      out.append(filled, '#').append(kWidth - filled, '.').append("] ");
    }
    std::snprintf(buffer, sizeof buffer, "%d/%d frames (%d%%), %.1f fps", frames, total_,
                  static_cast<int>(std::floor(100.0 * share)), fps);
    out += buffer;
    if (frames < total_ && fps > 0.0) {
      std::snprintf(buffer, sizeof buffer, ", ETA %.1f s", (total_ - frames) / fps);
      out += buffer;
    }
  } else {
    std::snprintf(buffer, sizeof buffer, "%d frames, %.1f fps", frames, fps);
    out += buffer;
  }
  if (!bar || frames >= total_) {
    std::snprintf(buffer, sizeof buffer, ", %.1f s", seconds);
    out += buffer;
  }
  return out;
}

void Progress::update(int frames, double seconds) {
  if (terminal_) {
    if (seconds - lastDrawn_ < kRedrawInterval && !(total_ > 0 && frames >= total_)) return;
    lastDrawn_ = seconds;
    // \r back to the start, \033[K clears what a longer line before left.
    std::fprintf(out_, "\r%s: %s\033[K", label_.c_str(), text(frames, seconds, true).c_str());
    std::fflush(out_);
    drawn_ = true;
    return;
  }
  const int tenth = total_ > 0 ? std::min(10, frames * 10 / total_) : 0;
  if (tenth > lastTenth_ || seconds - lastDrawn_ >= kPlainInterval) {
    lastTenth_ = std::max(lastTenth_, tenth);
    lastDrawn_ = seconds;
    lastPrinted_ = frames;
    std::fprintf(out_, "%s: %s\n", label_.c_str(), text(frames, seconds, false).c_str());
    std::fflush(out_);
  }
}

void Progress::finish(int frames, double seconds) {
  if (terminal_) {
    clear();
    return;
  }
  if (lastPrinted_ != frames) {
    lastPrinted_ = frames;
    std::fprintf(out_, "%s: %s\n", label_.c_str(), text(frames, seconds, false).c_str());
    std::fflush(out_);
  }
}

void Progress::clear() {
  if (!terminal_ || !drawn_) return;
  std::fprintf(out_, "\r\033[K");
  std::fflush(out_);
  drawn_ = false;
  lastDrawn_ = -1e9;
}

}  // namespace facsimile::app
