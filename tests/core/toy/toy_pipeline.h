#pragma once
// A third pipeline made only for the tests: one stage, one parameter. A
// frame is a text file NAME.toy of numbers; the stage keeps those above
// `threshold`; the ground truth is the sidecar's trunks, whose x are the
// numbers that should be kept. It is registered by the tests alone, to show
// that the CLI, datasets and the GUI's parameter panel need no change for a
// new pipeline (README "Adding a pipeline").
#include <memory>

#include "framework/pipeline_interface.h"

namespace orchard::toy {

std::unique_ptr<PipelineInterface> makeToyPipeline();
// Registers it once (later calls do nothing).
void registerToyPipeline();

}  // namespace orchard::toy
