#include "trunks/trunk_batch.h"

#include <algorithm>

#include "trunks/trunk_interface.h"
#include "framework/cloud.h"

namespace orchard::trunks {

std::vector<DetectedTrunk> acceptedTrunks(const std::vector<TrunkDetection>& detections) {
  std::vector<DetectedTrunk> out;
  for (const auto& d : detections)
    if (d.accepted) out.push_back({d.x, d.y});
  return out;
}

std::vector<DetectedTrunk> acceptedTrunks(const TrunkFrame& frame) { return acceptedTrunks(frame.selection.detections); }

// The generic batch (framework/pipeline_interface.h) on frames in memory.
TrunkBatchResult runTrunkBatch(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                               int repeat, const TrunkEvalOptions& evalOptions, const CancelToken& cancel) {
  auto frames = trunkFrameSet(inputs, evalOptions);
  const PipelineInterface& pipeline = trunkInterface();
  return typedBatch<TrunkEvaluation>(pipeline, runBatch(pipeline, *frames, params, repeat, evalOptions.matchRadius, cancel));
}

}  // namespace orchard::trunks
