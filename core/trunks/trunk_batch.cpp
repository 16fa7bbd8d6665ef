#include "trunks/trunk_batch.h"

#include <algorithm>

#include "framework/batch_json.h"
#include "framework/cloud.h"

namespace orchard::trunks {

std::vector<DetectedTrunk> acceptedTrunks(const std::vector<TrunkDetection>& detections) {
  std::vector<DetectedTrunk> out;
  for (const auto& d : detections)
    if (d.accepted) out.push_back({d.x, d.y});
  return out;
}

std::vector<DetectedTrunk> acceptedTrunks(const TrunkFrame& frame) { return acceptedTrunks(frame.selection.detections); }

nlohmann::json TrunkBatchResult::toJson() const {
  return batchResultJson(frames, total, [](const auto& e) { return evaluationJson(e); });
}

TrunkBatchResult runTrunkBatch(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                               int repeat, const TrunkEvalOptions& evalOptions, const CancelToken& cancel) {
  const TrunkPipeline& pipeline = trunkPipeline();
  TrunkBatchResult out;
  for (const auto& in : inputs) {
    TrunkFrame frame;
    frame.setCloud(in.cloud);
    const RepeatedRun timed = pipeline.runRepeated(params, frame, repeat, cancel);
    TrunkFrameOutcome outcome{in.name, trunkResultsJson(frame, timed.report), std::nullopt};
    outcome.results["timings_ms"]["total"] = timed.medianTotalMs;
    outcome.results["repeat"] = timed.repeat;
    if (in.truth) {
      outcome.evaluation = evaluateTrunks(acceptedTrunks(frame), *in.truth, evalOptions);
      if (out.total) out.total->accumulate(*outcome.evaluation);
      else out.total = outcome.evaluation;
    }
    out.frames.push_back(std::move(outcome));
  }
  return out;
}

}  // namespace orchard::trunks
