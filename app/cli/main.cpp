// orchardlab-cli: the pipelines, presets and evaluation of OrchardLab in batch.
// Every command runs the same core code as the GUI.
#include "cli_common.h"
#include "framework/memory_policy.h"

int main(int argc, char** argv) {
  orchard::keepFreedMemoryForReuse();
  return orchard::cli::runCommandLine(argc, argv);
}
