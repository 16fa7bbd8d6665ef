#pragma once
// The trunk pipeline behind the generic pipeline interface (registered in
// registry/pipelines.cpp).
#include <memory>
#include <vector>

#include "framework/pipeline_interface.h"
#include "trunks/trunk_batch.h"

namespace orchard::trunks {

std::unique_ptr<PipelineInterface> makeTrunkPipelineInterface();

// Frames already in memory (the demo, tests) as a FrameSet; `options` give
// the range bands (the match radius is each evaluate()'s).
std::unique_ptr<FrameSet> trunkFrameSet(std::vector<TrunkBatchInput> inputs, const TrunkEvalOptions& options = {});
// The trunk pipeline's interface (the one the registry lists).
const PipelineInterface& trunkInterface();

}  // namespace orchard::trunks
