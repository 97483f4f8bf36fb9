// Progress of a long loop on stderr (issue 5: `track`'s progress bar): on a terminal
// one line redrawn in place — a bar, frames done of the total, fps, time left — at
// most ten times a second; elsewhere (a log, a pipe, a test) plain lines, one each
// time another tenth of the total is done or, when the total is not known or the
// run is slow, every kPlainInterval seconds, so a log is not flooded nor left silent.
#pragma once

#include <cstdio>
#include <string>

namespace facsimile::app {

class Progress {
 public:
  static constexpr double kRedrawInterval = 0.1;  // s, terminal
  static constexpr double kPlainInterval = 5.0;   // s, plain lines at the latest

  // `total` frames expected, <= 0 when not known; `label` starts each plain line.
  Progress(std::FILE* out, bool terminal, int total, std::string label);
  // Whether stderr is a terminal (isatty).
  static bool stderrIsTerminal();

  // `frames` done after `seconds` since the start.
  void update(int frames, double seconds);
  // The end: a terminal's bar is cleared (the caller prints its summary), a plain
  // log gets its last line if the updates did not already end on it.
  void finish(int frames, double seconds);
  // Before someone else prints a line while the bar is up (terminal only): clears
  // it; the next update draws it again.
  void clear();

 private:
  [[nodiscard]] std::string text(int frames, double seconds, bool bar) const;

  std::FILE* out_;
  bool terminal_;
  int total_;
  std::string label_;
  double lastDrawn_ = -1e9;
  int lastTenth_ = 0;     // plain: the tenths of the total printed so far
  int lastPrinted_ = -1;  // plain: the frame count of the last line
  bool drawn_ = false;    // terminal: a bar is on the line
};

}  // namespace facsimile::app
