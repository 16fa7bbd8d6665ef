#pragma once
// Scoring a dataset's accepted detections against its (possibly edited)
// ground truth: the part of the GUI's live dataset metrics that does not need
// the pipeline, so an annotation edit re-scores without re-running it. Qt-free.
#include <optional>
#include <vector>

#include "annotation/frame_truth.h"
#include "trunks/trunk_eval.h"

namespace orchard::trunks {

struct TrunkDatasetScore {
  std::optional<TrunkEvaluation> total;                  // over the annotated frames; none without any
  std::vector<std::optional<TrunkEvaluation>> perFrame;  // nullopt: frame not annotated
  int annotatedFrames = 0;
};

// accepted[i] are frame i's accepted detections, truths[i] its ground truth;
// the two must have the same size (else orchard::Error). Frames listed in
// `skip` (e.g. whose pipeline run failed) count as not annotated, so a broken
// frame cannot pass for one with every truth missed.
TrunkDatasetScore scoreTrunkDetections(const std::vector<std::vector<DetectedTrunk>>& accepted,
                                       const std::vector<std::optional<FrameTruth>>& truths,
                                       const TrunkEvalOptions& options = {},
                                       const std::vector<bool>& skip = {});

}  // namespace orchard::trunks
