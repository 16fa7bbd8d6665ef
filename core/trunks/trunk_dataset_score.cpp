#include "trunks/trunk_dataset_score.h"

#include <string>

#include "framework/errors.h"

namespace orchard::trunks {

TrunkDatasetScore scoreTrunkDetections(const std::vector<std::vector<DetectedTrunk>>& accepted,
                                       const std::vector<std::optional<FrameTruth>>& truths,
                                       const TrunkEvalOptions& options, const std::vector<bool>& skip) {
  if (accepted.size() != truths.size())
    throw Error("dataset score: " + std::to_string(accepted.size()) + " frames of detections but " +
                std::to_string(truths.size()) + " of ground truth");
  TrunkDatasetScore out;
  out.perFrame.resize(accepted.size());
  for (std::size_t i = 0; i < accepted.size(); ++i) {
    if (!truths[i] || (i < skip.size() && skip[i])) continue;
    out.perFrame[i] = evaluateTrunks(accepted[i], *truths[i], options);
    ++out.annotatedFrames;
    if (out.total)
      out.total->accumulate(*out.perFrame[i]);
    else
      out.total = out.perFrame[i];
  }
  return out;
}

}  // namespace orchard::trunks
