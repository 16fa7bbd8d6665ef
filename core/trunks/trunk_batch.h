#pragma once
// Running the trunk pipeline over several frames with optional ground truth,
// typed results for tests and benchmarks, over the generic batch that the CLI
// and the GUI run (framework/pipeline_interface.h). Qt-free.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trunks/trunk_eval.h"
#include "framework/params.h"
#include "framework/pipeline_interface.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::trunks {

struct TrunkBatchInput {
  std::string name;  // file name, for reports
  std::shared_ptr<const PointCloud> cloud;
  std::optional<FrameTruth> truth;
};

using TrunkBatchResult = TypedBatchResult<TrunkEvaluation>;

// Accepted detections, for scoring.
std::vector<DetectedTrunk> acceptedTrunks(const TrunkFrame& frame);
std::vector<DetectedTrunk> acceptedTrunks(const std::vector<TrunkDetection>& detections);

// repeat >= 1 runs the whole pipeline that many times per frame (cache cleared
// each time) and reports each stage's median time.
TrunkBatchResult runTrunkBatch(const std::vector<TrunkBatchInput>& inputs, const ParamSet& params,
                               int repeat, const TrunkEvalOptions& evalOptions,
                               const CancelToken& cancel = {});

}  // namespace orchard::trunks
