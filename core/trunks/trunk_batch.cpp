#include "trunks/trunk_batch.h"

#include <algorithm>

#include "framework/cloud.h"

namespace orchard::trunks {

std::vector<DetectedTrunk> acceptedTrunks(const std::vector<TrunkDetection>& detections) {
  std::vector<DetectedTrunk> out;
  for (const auto& d : detections)
    if (d.accepted) out.push_back({d.x, d.y});
  return out;
}

std::vector<DetectedTrunk> acceptedTrunks(const TrunkFrame& frame) { return acceptedTrunks(frame.selection.detections); }

namespace {

nlohmann::json evaluationObject(const TrunkEvaluation& e) { return nlohmann::json::parse(evaluationJson(e)); }

}  // namespace

nlohmann::json TrunkBatchResult::toJson() const {
  nlohmann::json framesJ = nlohmann::json::array();
  for (const auto& f : frames) {
    nlohmann::json j = f.results;
    j["file"] = f.name;
    if (f.evaluation) j["evaluation"] = evaluationObject(*f.evaluation);
    framesJ.push_back(std::move(j));
  }
  nlohmann::json out = {{"frames", framesJ}};
  if (total) out["evaluation"] = evaluationObject(*total);
  return out;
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
