// pcannotate: the headless command-line tool. Each sub-command is a thin call into the core
// modules, the same functions the GUI calls.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "io/common/temporary_files.h"

int main(int argc, char** argv) {
  pcan::io::removeTemporariesOnInterrupt();  // Ctrl-C leaves no half-written file behind
  CLI::App app{"pcannotate: load, inspect and convert point clouds for annotation"};
  app.require_subcommand(1);
  int exitCode = 0;
  pcan::cli::addInfoCommand(app, exitCode);
  pcan::cli::addConvertCommand(app, exitCode);
  pcan::cli::addNormalsCommands(app, exitCode);
  pcan::cli::addSimulateCommand(app, exitCode);
  pcan::cli::addSelectCommand(app, exitCode);
  pcan::cli::addAnnotateCommands(app, exitCode);
  pcan::cli::addLabelsCommand(app, exitCode);
  pcan::cli::addSegmentCommand(app, exitCode);
  pcan::cli::addRenderCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pcannotate: internal error: %s\n", e.what());
    return 70;
  }
  return exitCode;
}
