// facsimile — Singh optical flow on Vulkan compute, and the face engine built on it.
// This file only wires the subcommands and turns errors into one line and an exit code:
//   0 success, 1 bad input or failed operation, 2 bad command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "app/commands.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "io/library_logs.h"

namespace {
// Errors reach the user as one line, whatever a library put into the message.
std::string oneLine(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}
}  // namespace

int main(int argc, char** argv) {
  facsimile::io::quietVideoLibraries();  // errors reach the user as our one line
  CLI::App app{"facsimile: a face in a video drives a 3D face (Park, Shim & Byun 2000)"};
  app.set_version_flag("--version", "facsimile " FACSIMILE_VERSION);
  // Without a subcommand the help (or the version) is all there is to do.
  app.require_subcommand(1);
  app.fallthrough();  // --device may come before or after the subcommand
  app.add_option("--device", facsimile::app::deviceOption(),
                 "Vulkan device by index or name part (default: lavapipe); see 'facsimile info'");
  facsimile::app::registerInfo(app);
  facsimile::app::registerFlow(app);
  facsimile::app::registerFlowCompare(app);
  facsimile::app::registerBench(app);
  facsimile::app::registerTrack(app);
  facsimile::app::registerShow(app);
  facsimile::app::registerFit(app);
  facsimile::app::registerFace(app);
  facsimile::app::registerRender(app);
  facsimile::app::registerSynth(app);
  facsimile::app::registerDemo(app);
  facsimile::app::registerView(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "facsimile: %s (see --help)\n", oneLine(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facsimile: %s\n", oneLine(e.what()).c_str());
    return 1;
  }
  return 0;
}
