// The command table: every command of orchardlab-cli, added once.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_common.h"
#include "framework/errors.h"
#include "framework/provenance.h"

namespace orchard::cli {

int runCommandLine(int argc, char** argv) {
  CLI::App app{"OrchardLab command line: run perception pipelines, make synthetic scenes, evaluate."};
  app.require_subcommand(1);
  app.set_version_flag("--version", orchard::orchardVersion() + " (" + orchard::orchardGitCommit() + ")");
  addRunCommands(app);
  addToolCommands(app);
  addSynthCommands(app);
  addDatasetCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const orchard::Error& e) {
    std::cerr << "orchardlab-cli: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "orchardlab-cli: error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

}  // namespace orchard::cli
