#include "apples/apple_batch.h"

#include <algorithm>

#include "apples/apple_interface.h"

#include "framework/errors.h"

namespace orchard::apples {

void AppleFrameInput::applyTo(AppleFrame& frame) const {
  if (rgbd) frame.setRgbd(rgbd);
  else if (cloud) frame.setCloud(cloud);
  else throw Error("apple batch: a frame has neither images nor a cloud");
}

std::vector<DetectedApple> detectedApples(const AppleFrame& frame) {
  std::vector<DetectedApple> out;
  for (const auto& a : frame.apples) out.push_back({a.centre, a.diameter, a.u, a.v});
  return out;
}

// The generic batch (framework/pipeline_interface.h) on frames in memory.
AppleBatchResult runAppleBatch(const std::vector<AppleBatchInput>& inputs, const ParamSet& params, int repeat,
                               const AppleEvalOptions& evalOptions, const CancelToken& cancel) {
  auto frames = appleFrameSet(inputs, evalOptions);
  const PipelineInterface& pipeline = appleInterface();
  return typedBatch<AppleEvaluation>(pipeline, runBatch(pipeline, *frames, params, repeat, evalOptions.matchRadius, cancel));
}

}  // namespace orchard::apples
