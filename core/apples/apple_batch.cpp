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

namespace {
BatchResult erased(const AppleBatchResult& r) {
  BatchResult out;
  for (const auto& f : r.frames)
    out.frames.push_back({f.name, f.results, f.evaluation ? std::optional<Evaluation>(*f.evaluation) : std::nullopt});
  if (r.total) out.total = *r.total;
  return out;
}
}  // namespace

nlohmann::json AppleBatchResult::toJson() const { return batchJson(appleInterface(), erased(*this)); }

// The generic batch (framework/pipeline_interface.h) on frames in memory.
AppleBatchResult runAppleBatch(const std::vector<AppleBatchInput>& inputs, const ParamSet& params, int repeat,
                               const AppleEvalOptions& evalOptions, const CancelToken& cancel) {
  auto frames = appleFrameSet(inputs, evalOptions);
  const BatchResult r = runBatch(appleInterface(), *frames, params, repeat, evalOptions.matchRadius, cancel);
  AppleBatchResult out;
  for (const auto& f : r.frames)
    out.frames.push_back({f.name, f.results,
                          f.evaluation ? std::optional(std::any_cast<const AppleEvaluation&>(*f.evaluation)) : std::nullopt});
  if (r.total) out.total = std::any_cast<const AppleEvaluation&>(*r.total);
  return out;
}

}  // namespace orchard::apples
