#pragma once
// Running the apple pipeline over several frames with optional ground truth:
// typed results for tests and benchmarks, over the generic batch that the CLI
// and the GUI run (framework/pipeline_interface.h). Qt-free.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apples/apple_eval.h"
#include "apples/apple_pipeline.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"

namespace orchard::apples {

// A frame's input: the images (preferred: the cloud is built from them) or a cloud.
struct AppleFrameInput {
  std::shared_ptr<const RgbdFrame> rgbd;
  std::shared_ptr<const PointCloud> cloud;
  void applyTo(AppleFrame& frame) const;  // Error when neither is set
};

struct AppleBatchInput {
  std::string name;  // file name, for reports
  AppleFrameInput frame;
  std::optional<AppleTruthList> truth;
  bool truthExhaustive = true;  // false: only some fruits are labelled (FPR undefined)
};

using AppleBatchResult = TypedBatchResult<AppleEvaluation>;

std::vector<DetectedApple> detectedApples(const AppleFrame& frame);

// repeat >= 1 runs the whole pipeline that many times per frame (cache cleared
// each time) and reports each stage's median time.
AppleBatchResult runAppleBatch(const std::vector<AppleBatchInput>& inputs, const ParamSet& params, int repeat,
                               const AppleEvalOptions& evalOptions, const CancelToken& cancel = {});

}  // namespace orchard::apples
