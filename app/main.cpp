// facsimile — Singh optical flow on Vulkan compute, and the face engine built on it.
// This file only wires the subcommands and turns errors into one line and an exit code:
//   0 success, 1 bad input or failed operation, 2 bad command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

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
// A bad command line in the user's words. CLI11 reports what is missing before what it
// did not expect, so `facsimile nonsense` would say "A subcommand is required" and
// `facsimile flow --bogus` "A is required": the word it did not expect comes first.
std::string usageError(const CLI::App& app, const CLI::ParseError& e) {
  const CLI::App* command = &app;  // the deepest command given
  while (!command->get_subcommands().empty()) command = command->get_subcommands().front();
  std::string path;  // "bench flow"
  for (const CLI::App* c = command; c != &app; c = c->get_parent())
    path = c->get_name() + (path.empty() ? "" : " " + path);
  const std::string where = path.empty() ? "" : " of '" + path + "'";
  std::string commands;
  for (const CLI::App* sub : command->get_subcommands({}))
    commands += (commands.empty() ? "" : ", ") + sub->get_name();
  const std::vector<std::string> extra = app.remaining();
  if (!extra.empty() && extra.front().rfind('-', 0) == 0) return "'" + extra.front() + "' is not an option" + where;
  if (command->get_require_subcommand_min() > 0) {
    if (!extra.empty()) return "'" + extra.front() + "' is not a command" + where + " (" + commands + ")";
    if (dynamic_cast<const CLI::RequiredError*>(&e))
      return (path.empty() ? "a command is needed" : "'" + path + "' needs a command") + ": " + commands;
  }
  return e.what();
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
    std::fprintf(stderr, "facsimile: %s (see --help)\n", oneLine(usageError(app, e)).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facsimile: %s\n", oneLine(e.what()).c_str());
    return 1;
  }
  return 0;
}
