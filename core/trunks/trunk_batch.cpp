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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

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
    std::vector<RunReport> runs;
    for (int r = 0; r < std::max(1, repeat); ++r) {
      frame.cache.inputChanged();
      runs.push_back(pipeline.run(params, frame, cancel));
    }
    RunReport summary = runs.back();
    for (std::size_t s = 0; s < summary.stages.size(); ++s) {
      std::vector<double> ms;
      for (const auto& run : runs) ms.push_back(run.stages[s].ms);
      summary.stages[s].ms = median(ms);
    }
    std::vector<double> totals;
    for (const auto& run : runs) totals.push_back(run.totalMs());
    TrunkFrameOutcome outcome{in.name, trunkResultsJson(frame, summary), std::nullopt};
    outcome.results["timings_ms"]["total"] = median(totals);  // median of totals, not sum of medians
    outcome.results["repeat"] = std::max(1, repeat);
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
