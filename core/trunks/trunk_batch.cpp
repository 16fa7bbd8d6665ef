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

namespace {
BatchResult erased(const TrunkBatchResult& r) {
  BatchResult out;
  for (const auto& f : r.frames)
    out.frames.push_back({f.name, f.results, f.evaluation ? std::optional<Evaluation>(*f.evaluation) : std::nullopt});
  if (r.total) out.total = *r.total;
  return out;
}
}  // namespace

nlohmann::json TrunkBatchResult::toJson() const { return batchJson(trunkInterface(), erased(*this)); }

// The generic batch (framework/pipeline_interface.h) on frames in memory.
TrunkBatchResult runTrunkBatch(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                               int repeat, const TrunkEvalOptions& evalOptions, const CancelToken& cancel) {
  auto frames = trunkFrameSet(inputs, evalOptions);
  const BatchResult r = runBatch(trunkInterface(), *frames, params, repeat, evalOptions.matchRadius, cancel);
  TrunkBatchResult out;
  for (const auto& f : r.frames)
    out.frames.push_back({f.name, f.results,
                          f.evaluation ? std::optional(std::any_cast<const TrunkEvaluation&>(*f.evaluation)) : std::nullopt});
  if (r.total) out.total = std::any_cast<const TrunkEvaluation&>(*r.total);
  return out;
}

}  // namespace orchard::trunks
