#pragma once
// The apple pipeline behind the generic pipeline interface (registered in
// registry/pipelines.cpp).
#include <memory>
#include <vector>

#include "apples/apple_batch.h"
#include "framework/pipeline_interface.h"

namespace orchard::apples {

std::unique_ptr<PipelineInterface> makeApplePipelineInterface();

// Frames already in memory (the demo, tests) as a FrameSet; `options` give
// the kinds ignored and whether truths are exhaustive (the match radius is
// each evaluate()'s).
std::unique_ptr<FrameSet> appleFrameSet(std::vector<AppleBatchInput> inputs, const AppleEvalOptions& options = {});
// The apple pipeline's interface (the one the registry lists).
const PipelineInterface& appleInterface();

}  // namespace orchard::apples
