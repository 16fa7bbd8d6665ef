#include "apples/apple_batch.h"

#include <algorithm>

#include "framework/batch_json.h"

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

nlohmann::json AppleBatchResult::toJson() const {
  return batchResultJson(frames, total, [](const auto& e) { return appleEvaluationJson(e); });
}

AppleBatchResult runAppleBatch(const std::vector<AppleBatchInput>& inputs, const ParamSet& params, int repeat,
                               const AppleEvalOptions& evalOptions, const CancelToken& cancel,
                               const AppleFrameCallback& onFrame) {
  const ApplePipeline& pipeline = applePipeline();
  AppleBatchResult out;
  for (const auto& in : inputs) {
    AppleFrame frame;
    in.frame.applyTo(frame);
    const RepeatedRun timed = pipeline.runRepeated(params, frame, repeat, cancel);
    AppleFrameOutcome outcome{in.name, appleResultsJson(frame, timed.report), std::nullopt};
    outcome.results["timings_ms"]["total"] = timed.medianTotalMs;
    outcome.results["repeat"] = timed.repeat;
    if (in.truth) {
      AppleEvalOptions o = evalOptions;
      o.exhaustiveTruth = evalOptions.exhaustiveTruth && in.truthExhaustive;
      outcome.evaluation = evaluateApples(detectedApples(frame), *in.truth, o);
      if (out.total) out.total->accumulate(*outcome.evaluation);
      else out.total = outcome.evaluation;
    }
    if (onFrame) onFrame(in, frame);
    out.frames.push_back(std::move(outcome));
  }
  if (out.total) {  // the total keeps no per-frame indices
    out.total->matches.clear();
    out.total->falsePositiveIndices.clear();
    out.total->missed.clear();
  }
  return out;
}

}  // namespace orchard::apples
