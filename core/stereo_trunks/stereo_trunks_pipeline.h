#pragma once
// A pipeline of pipelines (issue 15): a raw stereo pair to trunk positions.
//   1 disparity  the chosen matcher over the whole (rectified) left image
//   2 points     disparity -> cloud in the left camera's body frame
//   3-8          the trunk pipeline's six stages on that cloud
// One stage cache covers the chain, so changing T_O re-runs only the last
// stage and changing the matcher re-runs from the disparity. Each part's
// outputs stay inspectable in its own frame type (stereo.disparity[0],
// trunk.polar, ...). The parameters are the stereo matchers' and the trunk
// pipeline's, described where those stages are.
#include <memory>
#include <nlohmann/json_fwd.hpp>

#include "framework/cloud.h"
#include "framework/pipeline.h"
#include "stereo/stereo_input.h"
#include "stereo/stereo_pipeline.h"
#include "trunks/trunk_pipeline.h"

namespace orchard::stereo_trunks {

struct ChainFrame {
  std::shared_ptr<const stereo::StereoInput> input;
  stereo::StereoFrame stereo;  // 1: disparity[0] (its segmentation is not run)
  std::shared_ptr<const PointCloud> cloud;  // 2: organized, one point per pixel with a disparity
  trunks::TrunkFrame trunk;    // 3-8
  StageCache cache;

  void setInput(std::shared_ptr<const stereo::StereoInput> in) {
    input = in;
    stereo.setInput(std::move(in));
    cache.inputChanged();
  }
};

using ChainPipeline = Pipeline<ChainFrame>;
const ChainPipeline& stereoTrunksPipeline();
// The index of the first trunk stage (3: sampling) in the chain.
inline constexpr int kFirstTrunkStage = 2;

// The trunk pipeline's results JSON for the chain's run, with the matcher,
// the disparity's valid pixels and the cloud's points.
nlohmann::json chainResultsJson(const ChainFrame& frame, const RunReport& report);

}  // namespace orchard::stereo_trunks
