#include "app/stop_signals.h"

#include <csignal>

namespace facsimile::app {

namespace {

volatile std::sig_atomic_t arrived = 0;  // the signal's number, 0 before one
struct sigaction previousInt {}, previousTerm {};

void onSignal(int signal) { arrived = signal; }

}  // namespace

StopSignals::StopSignals() {
  arrived = 0;
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  // Once: the handler goes back to the default as it runs, so the next signal kills.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &previousInt);
  sigaction(SIGTERM, &action, &previousTerm);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previousInt, nullptr);
  sigaction(SIGTERM, &previousTerm, nullptr);
}

std::string StopSignals::requested() {
  const int signal = arrived;
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "";
}

}  // namespace facsimile::app
