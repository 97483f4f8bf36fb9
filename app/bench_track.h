// facsimile bench track [--sequence S] [--frames N] [--keep DIR] [flow options]: the
// whole track pipeline's fps on a 440×330 synthetic sequence and the ms per frame of
// each stage (decode, flow, fit, AU, deform, render, encode, write) — issue 5's
// real-time target, 30 fps on a 2-core CPU through lavapipe.
#pragma once

#include <CLI/CLI.hpp>

namespace facsimile::app {

void addTrackBench(CLI::App& bench);

}  // namespace facsimile::app
