// orchardlab-cli with the test's toy pipeline registered: the same command
// table, one more pipeline.
#include "cli_common.h"
#include "core/toy/toy_pipeline.h"

int main(int argc, char** argv) {
  orchard::toy::registerToyPipeline();
  return orchard::cli::runCommandLine(argc, argv);
}
