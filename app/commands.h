// The CLI's subcommands. Each registers its options on a CLI11 subcommand and runs
// when that subcommand is chosen; all user-facing errors are thrown as
// facsimile::InputError / Error and printed on one line by main().
#pragma once

#include <CLI/CLI.hpp>

namespace facsimile::app {

void registerInfo(CLI::App& app);
void registerFlow(CLI::App& app);
void registerFlowCompare(CLI::App& app);
void registerBench(CLI::App& app);
void registerTrack(CLI::App& app);
void registerShow(CLI::App& app);
void registerFit(CLI::App& app);
void registerFace(CLI::App& app);
void registerRender(CLI::App& app);
void registerSynth(CLI::App& app);
void registerDemo(CLI::App& app);
void registerView(CLI::App& app);

}  // namespace facsimile::app
